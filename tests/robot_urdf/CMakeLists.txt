# Checks of the bundled lynx humanoid URDF (robots/lynx/model.urdf), using
# urdfdom directly so the check is independent of ocelot's own kinematics.
find_package(PkgConfig REQUIRED)
pkg_check_modules(URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
if(NOT TARGET GTest::gtest_main)
  find_package(GTest REQUIRED)
endif()
include(GoogleTest)

add_executable(test_lynx_urdf test_lynx_urdf.cpp)
target_compile_features(test_lynx_urdf PRIVATE cxx_std_17)
target_compile_definitions(test_lynx_urdf
  PRIVATE LYNX_URDF_PATH="${PROJECT_SOURCE_DIR}/robots/lynx/model.urdf")
target_link_libraries(test_lynx_urdf PRIVATE PkgConfig::URDFDOM GTest::gtest_main)
gtest_discover_tests(test_lynx_urdf)
