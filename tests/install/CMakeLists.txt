# Installs the toolkit into a temporary prefix, builds the out-of-tree example
# plugin against it with find_package(ocelot), and loads it by name.
add_test(NAME install.out_of_tree_plugin
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/out_of_tree.sh ${PROJECT_BINARY_DIR}
          ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/work)
set_tests_properties(install.out_of_tree_plugin PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)
