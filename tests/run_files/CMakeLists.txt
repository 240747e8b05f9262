# The core's readers of trajectory.csv and summary.json (core/src/run_files.cpp), against the
# core's own writers and hand-written damaged files.
add_executable(run_files_tests test_run_files.cpp)
target_link_libraries(run_files_tests PRIVATE ocelot_core GTest::gtest_main)
gtest_discover_tests(run_files_tests DISCOVERY_TIMEOUT 60)
