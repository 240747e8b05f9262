# Tests of `ocelot view` (core/cli/view.cpp, the recorder core/src/visual_record.cpp, the walking
# robot's visual in plugins/walking/robot/robot_visual.cpp, the page viewer/replay.*): view_tests
# (GoogleTest) runs the CLI on output folders that view_make_run writes (the real lynx problem's
# columns, a synthetic motion, recorded as `ocelot run` records it); view_browser opens the page
# in Debian's headless Chromium (viewer/ npm packages).
add_executable(view_make_run make_run.cpp)
target_link_libraries(view_make_run PRIVATE ocelot_core)

# A plugin that marks a file when loaded: view and plot must never load it (test_view.cpp).
add_library(ocelot_view_marker MODULE fixtures/marker_plugin.cpp)
target_link_libraries(ocelot_view_marker PRIVATE ocelot_core)
set_target_properties(ocelot_view_marker PROPERTIES PREFIX "lib"
  LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/marker_plugin)

add_executable(view_tests test_view.cpp)
target_link_libraries(view_tests PRIVATE ocelot_core ocelot_walking ocelot_robot GTest::gtest_main)
target_compile_definitions(view_tests PRIVATE
  OCELOT_CLI="$<TARGET_FILE:ocelot_cli>"
  OCELOT_MAKE_RUN="$<TARGET_FILE:view_make_run>"
  OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCELOT_MARKER_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/marker_plugin")
add_dependencies(view_tests ocelot_cli view_make_run ocelot_view_marker)
gtest_discover_tests(view_tests DISCOVERY_TIMEOUT 60)

# The browser test skips (exit 77) without /usr/bin/chromium or viewer/node_modules, except in CI
# (CI=true), where it fails.
find_program(OCELOT_NODE node)
if(OCELOT_NODE)
  add_test(NAME view_browser
    COMMAND ${OCELOT_NODE} ${CMAKE_CURRENT_SOURCE_DIR}/browser_test.mjs
      --cli $<TARGET_FILE:ocelot_cli> --make-run $<TARGET_FILE:view_make_run>
      --source ${PROJECT_SOURCE_DIR} --work ${CMAKE_CURRENT_BINARY_DIR}/browser)
  set_tests_properties(view_browser PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 300)
else()
  add_test(NAME view_browser COMMAND sh -c
    "echo 'view_browser: node not found (the browser test needs Node.js)'; [ \"$CI\" = true ] && exit 1; exit 77")
  set_tests_properties(view_browser PROPERTIES SKIP_RETURN_CODE 77)
endif()
