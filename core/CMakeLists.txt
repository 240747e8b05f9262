configure_file(include/ocelot/version.hpp.in ${PROJECT_BINARY_DIR}/include/ocelot/version.hpp @ONLY)

add_library(ocelot_core SHARED
  src/params.cpp
  src/variables.cpp
  src/function.cpp
  src/component.cpp
  src/plugin.cpp
  src/registry.cpp
  src/config.cpp
  src/composite_dynamics.cpp
  src/derivative_check.cpp
  src/mpc.cpp
  src/output.cpp
  src/solver.cpp
)
add_library(ocelot::core ALIAS ocelot_core)
set_target_properties(ocelot_core PROPERTIES OUTPUT_NAME ocelot EXPORT_NAME core)
target_include_directories(ocelot_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ocelot_core PUBLIC Eigen3::Eigen yaml-cpp PRIVATE ${CMAKE_DL_LIBS})
target_compile_definitions(ocelot_core PRIVATE
  OCELOT_BUILD_PLUGIN_DIR="${OCELOT_BUILD_PLUGIN_DIR}"
  OCELOT_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${OCELOT_PLUGIN_SUBDIR}")

add_executable(ocelot_cli cli/main.cpp cli/commands.cpp cli/plot.cpp)
set_target_properties(ocelot_cli PROPERTIES OUTPUT_NAME ocelot)
target_link_libraries(ocelot_cli PRIVATE ocelot_core)

install(TARGETS ocelot_core EXPORT ocelotTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ocelot_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ocelot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/ocelot/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ocelot)
