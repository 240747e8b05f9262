# The whole-body walking planner of Dafarra et al.: robot, contact
# parametrization, centroidal dynamics and tasks, all plugins.
add_subdirectory(common)
foreach(dir robot contacts tasks hooks tools)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
