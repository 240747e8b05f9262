# Test-only plugins, kept out of the real plugin directory.
set(test_plugin_dir ${CMAKE_CURRENT_BINARY_DIR}/test_plugins)
foreach(p dup_a dup_b bad_abi undefined_symbol)
  add_library(ocelot_test_${p} MODULE fixtures/${p}.cpp)
  target_link_libraries(ocelot_test_${p} PRIVATE ocelot_core)
  set_target_properties(ocelot_test_${p} PROPERTIES PREFIX "lib" OUTPUT_NAME ocelot_test_${p}
    LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir}/${p})
  list(APPEND test_plugins ocelot_test_${p})
endforeach()
# One library per way a descriptor can be broken (fixtures/bad_descriptor.cpp).
set(bad_descriptors null_descriptor null_register null_abi_tag bad_version throwing_register)
foreach(v ${bad_descriptors})
  add_library(ocelot_test_${v} MODULE fixtures/bad_descriptor.cpp)
  target_link_libraries(ocelot_test_${v} PRIVATE ocelot_core)
  target_compile_definitions(ocelot_test_${v} PRIVATE OCELOT_BAD_DESCRIPTOR=${v})
  set_target_properties(ocelot_test_${v} PROPERTIES PREFIX "lib"
    LIBRARY_OUTPUT_DIRECTORY ${test_plugin_dir}/bad_descriptor)
  list(APPEND test_plugins ocelot_test_${v})
endforeach()
# Built as plugins are, with its index (cmake/OcelotPlugin.cmake), but not installed.
ocelot_add_plugin(test_indexed SOURCES fixtures/indexed.cpp
  OUTPUT_DIRECTORY ${test_plugin_dir}/indexed)
list(APPEND test_plugins ocelot_test_indexed)

add_executable(core_tests
  test_params.cpp
  test_config.cpp
  test_registry.cpp
  test_autodiff.cpp
  test_derivative_check.cpp
  test_all_plugins.cpp
  test_examples.cpp
  test_cli.cpp
  test_mpc.cpp
  test_conditioning.cpp
  test_file.cpp
  test_output.cpp)
find_package(nlohmann_json 3 REQUIRED)  # tests only: a strict parser of summary.json
target_link_libraries(core_tests PRIVATE ocelot_core GTest::gtest_main nlohmann_json::nlohmann_json)
target_compile_definitions(core_tests PRIVATE
  OCELOT_TEST_PLUGIN_DIR="${test_plugin_dir}"
  OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
  OCELOT_CLI="$<TARGET_FILE:ocelot_cli>")
add_dependencies(core_tests ${test_plugins} ocelot_cli)
gtest_discover_tests(core_tests DISCOVERY_TIMEOUT 60)
