# ocelot_add_plugin(<name> SOURCES <files...> [LIBRARIES <targets...>] [OUTPUT_DIRECTORY <dir>])
# Builds a loadable plugin module named libocelot_<name>.so and, next to it, its index
# libocelot_<name>.so.index (the classes it registers and its build id, written by
# ocelot-plugin-index after each link), so that ocelot loads the library only for configs that
# use one of its classes. In the ocelot tree the module goes into the plugin directory and is
# installed with its index; OUTPUT_DIRECTORY puts it elsewhere, not installed (test plugins).
function(ocelot_add_plugin name)
  cmake_parse_arguments(ARG "" "OUTPUT_DIRECTORY" "SOURCES;LIBRARIES" ${ARGN})
  set(target ocelot_${name})
  add_library(${target} MODULE ${ARG_SOURCES})
  if(TARGET ocelot_core)
    target_link_libraries(${target} PRIVATE ocelot_core ${ARG_LIBRARIES})
    set(indexer ocelot_plugin_index)
    add_dependencies(${target} ocelot_plugin_index)
  else()
    target_link_libraries(${target} PRIVATE ocelot::core ${ARG_LIBRARIES})
    set(indexer ocelot::plugin_index)
  endif()
  set_target_properties(${target} PROPERTIES PREFIX "lib" CXX_VISIBILITY_PRESET hidden)
  # The index names the build id, so a library rebuilt or replaced without it is not trusted.
  target_link_options(${target} PRIVATE LINKER:--build-id)
  add_custom_command(TARGET ${target} POST_BUILD
    COMMAND ${indexer} $<TARGET_FILE:${target}>
    COMMENT "Indexing the classes of plugin ${name}" VERBATIM)
  set_property(TARGET ${target} APPEND PROPERTY ADDITIONAL_CLEAN_FILES $<TARGET_FILE:${target}>.index)
  if(ARG_OUTPUT_DIRECTORY)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${ARG_OUTPUT_DIRECTORY})
  elseif(DEFINED OCELOT_BUILD_PLUGIN_DIR)
    set_target_properties(${target} PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${OCELOT_BUILD_PLUGIN_DIR})
    install(TARGETS ${target} LIBRARY DESTINATION ${OCELOT_PLUGIN_SUBDIR})
    install(FILES $<TARGET_FILE:${target}>.index DESTINATION ${OCELOT_PLUGIN_SUBDIR})
  endif()
endfunction()
