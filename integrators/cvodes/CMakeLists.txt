# SUNDIALS CVODES (Debian: libsundials-dev, 6.x); KLU for the sparse linear solver.
find_package(SUNDIALS 6 CONFIG QUIET
  HINTS /usr/lib/${CMAKE_LIBRARY_ARCHITECTURE}/cmake/sundials)
if(NOT SUNDIALS_FOUND)
  message(STATUS "ocelot: SUNDIALS not found, the 'cvodes' integrator plugin is not built")
  return()
endif()
set(ocelot_cvodes_libs SUNDIALS::cvodes_shared SUNDIALS::nvecserial_shared
  SUNDIALS::sunmatrixdense_shared SUNDIALS::sunlinsoldense_shared
  SUNDIALS::sunmatrixsparse_shared SUNDIALS::sunlinsolklu_shared)
foreach(t ${ocelot_cvodes_libs})
  if(NOT TARGET ${t})
    message(STATUS "ocelot: SUNDIALS target ${t} missing, the 'cvodes' integrator plugin is not built")
    return()
  endif()
endforeach()
ocelot_add_plugin(cvodes SOURCES cvodes.cpp LIBRARIES ocelot_integrator_common ${ocelot_cvodes_libs})
