# Tests of the walking metrics (plugins/walking/common), the ocelot-walking-metrics
# tool (plugins/walking/tools) and the walking_steps hook (plugins/walking/hooks).
# The hook is loaded through the core's PluginRegistry from the build's plugin
# directory, on the bundled lynx robot.
add_executable(walking_hooks_tests test_metrics.cpp test_csv_tool.cpp test_hook.cpp)
target_link_libraries(walking_hooks_tests PRIVATE ocelot_core ocelot_walking GTest::gtest_main)
target_compile_definitions(walking_hooks_tests PRIVATE
  OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCELOT_WALKING_METRICS="$<TARGET_FILE:ocelot_walking_metrics>")
add_dependencies(walking_hooks_tests ocelot_walking_metrics ocelot_walking_hooks
  ocelot_walking_robot ocelot_walking_contacts ocelot_walking_tasks ocelot_examples
  ocelot_basic ocelot_trapezoidal ocelot_multiple_shooting ocelot_ipopt)
gtest_discover_tests(walking_hooks_tests DISCOVERY_TIMEOUT 60)
