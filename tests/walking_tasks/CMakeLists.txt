# Tests of the walking tasks (plugins/walking/tasks). The plugins are loaded
# through the core's PluginRegistry from the build's plugin directory; the robot
# resource is built by the tests themselves (test_robot), independently of the
# robot plugin. The iCub model is read from $OCELOT_ICUB_URDF or
# ../shared/robots/iCubGazeboV2_5/model.urdf next to the source root (skipped if absent).
add_library(ocelot_walking_tasks_test_support STATIC task_test_support.cpp)
target_link_libraries(ocelot_walking_tasks_test_support
  PUBLIC ocelot_core ocelot_walking ocelot_robot GTest::gtest)
target_include_directories(ocelot_walking_tasks_test_support
  PUBLIC ${PROJECT_SOURCE_DIR}/plugins/walking/tasks ${PROJECT_SOURCE_DIR}/tests/core)
target_compile_definitions(ocelot_walking_tasks_test_support PUBLIC
  OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCELOT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
# The test problems use single_integrator, trapezoidal, multiple_shooting and ipopt.
add_dependencies(ocelot_walking_tasks_test_support ocelot_walking_tasks ocelot_examples
  ocelot_trapezoidal ocelot_multiple_shooting ocelot_ipopt)

add_executable(walking_tasks_tests test_linear_tasks.cpp test_rotation_tasks.cpp
  test_motion_tasks.cpp test_timing.cpp)
target_link_libraries(walking_tasks_tests PRIVATE ocelot_walking_tasks_test_support
  GTest::gtest_main)
gtest_discover_tests(walking_tasks_tests DISCOVERY_TIMEOUT 60)

# malloc is interposed in this binary only; exported so that the dlopen-ed plugins
# bind to it.
add_executable(walking_tasks_alloc_tests test_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/common/malloc_interposer.cpp)
target_link_libraries(walking_tasks_alloc_tests PRIVATE ocelot_walking_tasks_test_support
  GTest::gtest_main)
set_target_properties(walking_tasks_alloc_tests PROPERTIES ENABLE_EXPORTS ON)
gtest_discover_tests(walking_tasks_alloc_tests DISCOVERY_TIMEOUT 60)
