pkg_check_modules(IPOPT IMPORTED_TARGET ipopt)
if(NOT IPOPT_FOUND)
  message(STATUS "ocelot: Ipopt not found (pkg-config ipopt): the ipopt solver plugin is skipped")
  return()
endif()
# MUMPS's C header (libmumps-headers-dev, which Debian's coinor-libipopt-dev
# pulls in): the plugin keeps MUMPS's analysis between solves.
find_path(OCELOT_IPOPT_DMUMPS_INCLUDE dmumps_c.h)
if(NOT OCELOT_IPOPT_DMUMPS_INCLUDE)
  message(FATAL_ERROR "ocelot: Ipopt is installed but MUMPS's dmumps_c.h is not "
                      "(Debian: apt install libmumps-headers-dev)")
endif()
ocelot_add_plugin(ipopt SOURCES ipopt_solver.cpp mumps_analysis_reuse.cpp
                  LIBRARIES PkgConfig::IPOPT ${CMAKE_DL_LIBS})
target_include_directories(ocelot_ipopt PRIVATE ${PROJECT_SOURCE_DIR}/solvers
                                               ${OCELOT_IPOPT_DMUMPS_INCLUDE})
