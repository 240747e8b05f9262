# Tests of `ocelot plot` (core/cli/plot.cpp), run as a user would on output folders that the tests
# write themselves (summary.json with the core's own writer). The tests that draw figures are
# skipped when gnuplot is not on PATH.
add_executable(plot_tests test_plot.cpp)
target_link_libraries(plot_tests PRIVATE ocelot_core GTest::gtest_main)
target_compile_definitions(plot_tests PRIVATE OCELOT_CLI="$<TARGET_FILE:ocelot_cli>")
add_dependencies(plot_tests ocelot_cli)
gtest_discover_tests(plot_tests DISCOVERY_TIMEOUT 60)
