# Integrator plugins: each subfolder builds one loadable module. The shared
# sparse kernels and the one-step stage engine are a static library linked into
# each of them (hidden symbols, so the modules stay independent).
add_library(ocelot_integrator_common STATIC
  common/sparse.cpp
  common/dynamics_view.cpp
  common/stage_integrator.cpp)
target_link_libraries(ocelot_integrator_common PUBLIC ocelot_core)
target_include_directories(ocelot_integrator_common PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/common)
set_target_properties(ocelot_integrator_common PROPERTIES
  POSITION_INDEPENDENT_CODE ON CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)

foreach(dir euler rk4 trapezoidal theta cvodes)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
