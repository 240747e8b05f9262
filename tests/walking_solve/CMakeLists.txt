# Integration tests that solve the walking problem of the paper on the bundled lynx
# humanoid and check the plan against the issue's physical conditions. Each is a
# real Ipopt solve of one to a few minutes: labelled `slow`.
add_executable(walking_solve_tests test_first_horizon.cpp test_mpc_walk.cpp
                                   test_parallel_evaluation.cpp)
target_link_libraries(walking_solve_tests PRIVATE ocelot_core ocelot_walking GTest::gtest_main)
target_compile_definitions(walking_solve_tests PRIVATE OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCELOT_CLI="$<TARGET_FILE:ocelot_cli>")
add_dependencies(walking_solve_tests ocelot_cli ocelot_walking_hooks ocelot_walking_robot
  ocelot_walking_contacts ocelot_walking_tasks ocelot_basic ocelot_trapezoidal
  ocelot_multiple_shooting ocelot_ipopt ocelot_riccati_ipm)
gtest_discover_tests(walking_solve_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS slow TIMEOUT 900)
