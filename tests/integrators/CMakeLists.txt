# Integrator plugin tests. The plugins are loaded through the core's
# PluginRegistry from the build's plugin directory (the real loading path).
set(integrator_plugins ocelot_euler ocelot_rk4 ocelot_trapezoidal ocelot_theta)
if(TARGET ocelot_cvodes)
  list(APPEND integrator_plugins ocelot_cvodes)
endif()

add_library(ocelot_integrator_test_support STATIC integrator_support.cpp)
target_link_libraries(ocelot_integrator_test_support PUBLIC ocelot_core GTest::gtest)
target_compile_definitions(ocelot_integrator_test_support PUBLIC
  OCELOT_BUILD_PLUGIN_DIR="$<TARGET_FILE_DIR:ocelot_euler>"
  $<$<TARGET_EXISTS:ocelot_cvodes>:OCELOT_TEST_HAVE_CVODES>)
add_dependencies(ocelot_integrator_test_support ${integrator_plugins})

add_executable(test_integrators test_derivatives.cpp test_accuracy.cpp test_structure.cpp
  test_theta.cpp)
target_link_libraries(test_integrators PRIVATE ocelot_integrator_test_support GTest::gtest_main)
gtest_discover_tests(test_integrators DISCOVERY_TIMEOUT 60)

# malloc is interposed in this binary only; exported so that the dlopen-ed
# plugins bind to it.
add_executable(test_integrators_alloc test_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/common/malloc_interposer.cpp)
target_link_libraries(test_integrators_alloc PRIVATE ocelot_integrator_test_support
  GTest::gtest_main)
set_target_properties(test_integrators_alloc PROPERTIES ENABLE_EXPORTS ON)
gtest_discover_tests(test_integrators_alloc DISCOVERY_TIMEOUT 60)

# Timing per interval at the walking problem's size (not run by ctest).
add_executable(bench_integrators bench_integrators.cpp)
target_link_libraries(bench_integrators PRIVATE ocelot_integrator_test_support)
