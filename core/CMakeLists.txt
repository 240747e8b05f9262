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
  src/conditioning.cpp
  src/mpc.cpp
  src/output.cpp
  src/solver.cpp
  src/visual.cpp
  src/visual_record.cpp
  src/file.cpp
  src/run_files.cpp
)
add_library(ocelot::core ALIAS ocelot_core)
set_target_properties(ocelot_core PROPERTIES OUTPUT_NAME ocelot EXPORT_NAME core)
target_include_directories(ocelot_core PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<BUILD_INTERFACE:${PROJECT_BINARY_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
find_package(nlohmann_json 3.10 REQUIRED)  # summary.json (src/run_files.cpp), header-only
target_link_libraries(ocelot_core PUBLIC Eigen3::Eigen yaml-cpp
  PRIVATE ${CMAKE_DL_LIBS} nlohmann_json::nlohmann_json)
target_compile_definitions(ocelot_core PRIVATE
  OCELOT_BUILD_PLUGIN_DIR="${OCELOT_BUILD_PLUGIN_DIR}"
  OCELOT_INSTALL_PLUGIN_DIR="${CMAKE_INSTALL_PREFIX}/${OCELOT_PLUGIN_SUBDIR}")

# `ocelot view` (docs/viewer.md): the replay page (viewer/replay.html, viewer/replay.js) is
# compiled in; three.js, from the npm registry (`npm ci` in viewer/, run by
# scripts/install-deps.sh), is copied at configure time into share/ocelot/three of the build tree
# and installed into share/ocelot/three, where the CLI finds it next to its bin/ folder.
set(OCELOT_VIEWER_DIR ${PROJECT_SOURCE_DIR}/viewer)
file(READ ${OCELOT_VIEWER_DIR}/replay.html OCELOT_REPLAY_HTML)
file(READ ${OCELOT_VIEWER_DIR}/replay.js OCELOT_REPLAY_JS)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS
  ${OCELOT_VIEWER_DIR}/replay.html ${OCELOT_VIEWER_DIR}/replay.js)
configure_file(cli/view_page.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp @ONLY)
set(OCELOT_THREE_NPM ${OCELOT_VIEWER_DIR}/node_modules/three)
set(OCELOT_THREE_FILES
  ${OCELOT_THREE_NPM}/build/three.module.js
  ${OCELOT_THREE_NPM}/examples/jsm/controls/OrbitControls.js
  ${OCELOT_THREE_NPM}/LICENSE)
if(EXISTS ${OCELOT_THREE_NPM}/build/three.core.js)  # r172 and later
  list(APPEND OCELOT_THREE_FILES ${OCELOT_THREE_NPM}/build/three.core.js)
endif()
set(OCELOT_THREE_FOUND TRUE)
foreach(f ${OCELOT_THREE_FILES})
  if(NOT EXISTS ${f})
    set(OCELOT_THREE_FOUND FALSE)
  endif()
endforeach()
if(OCELOT_THREE_FOUND)
  file(STRINGS ${OCELOT_THREE_NPM}/package.json OCELOT_THREE_VERSION REGEX "\"version\"")
  message(STATUS "three.js for ocelot view: ${OCELOT_THREE_NPM} ${OCELOT_THREE_VERSION}")
  foreach(f ${OCELOT_THREE_FILES})
    get_filename_component(name ${f} NAME)
    configure_file(${f} ${PROJECT_BINARY_DIR}/share/ocelot/three/${name} COPYONLY)
  endforeach()
  install(FILES ${OCELOT_THREE_FILES} DESTINATION ${CMAKE_INSTALL_DATADIR}/ocelot/three)
else()
  message(WARNING "three.js not found in ${OCELOT_THREE_NPM}: 'ocelot view' fails until you run "
                  "'npm ci' in ${OCELOT_VIEWER_DIR} (scripts/install-deps.sh does) and cmake again")
endif()

add_executable(ocelot_cli cli/main.cpp cli/commands.cpp cli/plot.cpp cli/view.cpp
  ${CMAKE_CURRENT_BINARY_DIR}/view_page.cpp)
set_target_properties(ocelot_cli PROPERTIES OUTPUT_NAME ocelot)
target_include_directories(ocelot_cli PRIVATE cli)
target_link_libraries(ocelot_cli PRIVATE ocelot_core)
target_compile_definitions(ocelot_cli PRIVATE OCELOT_VIEWER_SOURCE_DIR="${OCELOT_VIEWER_DIR}")

# ocelot-plugin-index: run by ocelot_add_plugin after each plugin link (cmake/OcelotPlugin.cmake),
# in this tree and, exported as ocelot::plugin_index, out of it.
add_executable(ocelot_plugin_index cli/plugin_index.cpp)
set_target_properties(ocelot_plugin_index PROPERTIES OUTPUT_NAME ocelot-plugin-index
  EXPORT_NAME plugin_index)
target_link_libraries(ocelot_plugin_index PRIVATE ocelot_core)

install(TARGETS ocelot_core ocelot_plugin_index EXPORT ocelotTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS ocelot_cli RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ocelot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
install(FILES ${PROJECT_BINARY_DIR}/include/ocelot/version.hpp DESTINATION ${CMAKE_INSTALL_INCLUDEDIR}/ocelot)
