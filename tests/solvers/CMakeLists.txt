# The solver tests: one shared NLP suite over every solver class in the plugin
# registry, plus backend-specific tests. Plugins are loaded from the build's
# plugin directory.
add_executable(test_solvers
  alloc_counter.cpp
  solver_fixture.cpp
  test_solver_suite.cpp
  test_ipopt.cpp
  test_nlopt.cpp
  test_riccati_ipm.cpp)
target_link_libraries(test_solvers PRIVATE ocelot_core GTest::gtest GTest::gtest_main)
target_compile_definitions(test_solvers PRIVATE
  OCELOT_BUILD_PLUGIN_DIR="${OCELOT_BUILD_PLUGIN_DIR}" OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# The solver plugins must be built before the tests run, and the plugins their
# example configs use (double integrator, trapezoidal, multiple shooting).
foreach(plugin ocelot_ipopt ocelot_nlopt ocelot_riccati_ipm ocelot_basic ocelot_examples ocelot_trapezoidal
               ocelot_euler ocelot_rk4 ocelot_multiple_shooting)
  if(TARGET ${plugin})
    add_dependencies(test_solvers ${plugin})
  endif()
endforeach()
# Tests are listed at ctest time: the list depends on the plugins found then.
gtest_discover_tests(test_solvers DISCOVERY_MODE PRE_TEST)

# The riccati_ipm solver's KKT recursion against dense solves (links its numerics).
if(TARGET ocelot_riccati_numerics)
  add_executable(test_riccati test_riccati_kkt.cpp)
  target_link_libraries(test_riccati PRIVATE ocelot_riccati_numerics ocelot_core GTest::gtest
                                             GTest::gtest_main)
  target_compile_definitions(test_riccati PRIVATE OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  foreach(plugin ocelot_basic ocelot_examples ocelot_trapezoidal ocelot_euler ocelot_rk4
                 ocelot_theta ocelot_multiple_shooting ocelot_ipopt)
    if(TARGET ${plugin})
      add_dependencies(test_riccati ${plugin})
    endif()
  endforeach()
  gtest_discover_tests(test_riccati DISCOVERY_MODE PRE_TEST)
endif()
