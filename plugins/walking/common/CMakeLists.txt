# Types shared by the walking plugins (they cross .so boundaries, so they live
# in one shared library with their key functions).
add_library(ocelot_walking SHARED src/resources.cpp src/metrics.cpp)
target_include_directories(ocelot_walking PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ocelot_walking PUBLIC ocelot_core ocelot_robot)
install(TARGETS ocelot_walking EXPORT ocelotTargets LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})
install(DIRECTORY include/ocelot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
