# Command-line tools of the walking planner: ocelot-walking-metrics (measures a
# trajectory.csv and checks it against limits; see docs/walking.md).
add_executable(ocelot_walking_metrics walking_metrics.cpp)
# In the build's bin/ (CMAKE_RUNTIME_OUTPUT_DIRECTORY) next to `ocelot`.
set_target_properties(ocelot_walking_metrics PROPERTIES OUTPUT_NAME ocelot-walking-metrics
  RUNTIME_OUTPUT_DIRECTORY ${CMAKE_RUNTIME_OUTPUT_DIRECTORY})
target_link_libraries(ocelot_walking_metrics PRIVATE ocelot_walking)
install(TARGETS ocelot_walking_metrics RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
