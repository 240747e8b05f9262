cmake_minimum_required(VERSION 3.16)
project(ocelot VERSION 0.1.0 LANGUAGES CXX C)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
add_compile_options(-Wall -Wextra)

include(GNUInstallDirs)
set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
# Plugins land here in the build tree and under lib/ocelot/plugins when installed.
set(OCELOT_PLUGIN_SUBDIR ${CMAKE_INSTALL_LIBDIR}/ocelot/plugins)
set(OCELOT_BUILD_PLUGIN_DIR ${PROJECT_BINARY_DIR}/${OCELOT_PLUGIN_SUBDIR})
# Executables find lib/, plugins in lib/ocelot/plugins find lib/ two levels up.
set(CMAKE_INSTALL_RPATH "$ORIGIN/../${CMAKE_INSTALL_LIBDIR};$ORIGIN/../..;$ORIGIN")

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)

include(cmake/OcelotPlugin.cmake)

option(OCELOT_BUILD_TESTS "Build the test suite" ON)
option(OCELOT_BUILD_BENCHMARKS "Build the benchmarks" ON)

add_subdirectory(core)
foreach(dir robots integrators solvers plugins examples)
  if(EXISTS ${PROJECT_SOURCE_DIR}/${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()

if(OCELOT_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(OCELOT_BUILD_BENCHMARKS AND EXISTS ${PROJECT_SOURCE_DIR}/benchmarks/CMakeLists.txt)
  add_subdirectory(benchmarks)
endif()

# Package export so out-of-tree plugins can find_package(ocelot).
include(CMakePackageConfigHelpers)
configure_package_config_file(cmake/ocelotConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ocelotConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ocelot)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ocelotConfigVersion.cmake
  COMPATIBILITY ExactVersion)
install(FILES ${PROJECT_BINARY_DIR}/ocelotConfig.cmake ${PROJECT_BINARY_DIR}/ocelotConfigVersion.cmake
  cmake/OcelotPlugin.cmake DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ocelot)
install(EXPORT ocelotTargets NAMESPACE ocelot:: DESTINATION ${CMAKE_INSTALL_LIBDIR}/cmake/ocelot)
