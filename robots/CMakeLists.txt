# ocelot_robot: rigid-body model library (URDF loading, kinematics, centroidal quantities and
# their exact derivatives).
include(GNUInstallDirs)
find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)

add_library(ocelot_robot SHARED
  src/centroidal.cpp
  src/centroidal_derivatives.cpp
  src/kinematics.cpp
  src/kinematics_derivatives.cpp
  src/model.cpp
  src/sparsity.cpp)
add_library(ocelot::robot ALIAS ocelot_robot)
target_include_directories(ocelot_robot PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_compile_features(ocelot_robot PUBLIC cxx_std_17)
# ocelot_core for readInputFile (regular files only, a size limit).
target_link_libraries(ocelot_robot PUBLIC Eigen3::Eigen PRIVATE PkgConfig::URDFDOM ocelot_core)
# The call-order assertions (assert, on without NDEBUG) also in an optimised build, e.g. for a
# sanitizer build: -DOCELOT_ROBOT_ASSERTIONS=ON.
option(OCELOT_ROBOT_ASSERTIONS "Keep the robot library's call-order assertions in release builds" OFF)
if(OCELOT_ROBOT_ASSERTIONS)
  target_compile_options(ocelot_robot PRIVATE -UNDEBUG)
  target_compile_definitions(ocelot_robot PUBLIC OCELOT_ROBOT_ASSERTIONS)
endif()
target_compile_options(ocelot_robot PRIVATE
  $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
set_target_properties(ocelot_robot PROPERTIES POSITION_INDEPENDENT_CODE ON EXPORT_NAME robot)

install(TARGETS ocelot_robot EXPORT ocelotTargets
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(DIRECTORY include/ocelot DESTINATION ${CMAKE_INSTALL_INCLUDEDIR} FILES_MATCHING PATTERN "*.hpp")
