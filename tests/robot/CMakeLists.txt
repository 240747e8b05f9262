# Tests of ocelot_robot. The iCub model is read from $OCELOT_ICUB_URDF or from
# ../shared/robots/iCubGazeboV2_5/model.urdf relative to the source root (never copied here).
find_package(GTest REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(OCELOT_ROBOT_TEST_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
include(GoogleTest)

get_filename_component(OCELOT_ROBOT_SOURCE_ROOT "${CMAKE_CURRENT_SOURCE_DIR}/../.." ABSOLUTE)

function(ocelot_robot_test name)
  add_executable(${name} ${ARGN})
  target_link_libraries(${name} PRIVATE ocelot_robot GTest::gmock GTest::gtest_main
                                        PkgConfig::OCELOT_ROBOT_TEST_URDFDOM)
  target_compile_definitions(${name} PRIVATE
    OCELOT_SOURCE_DIR="${OCELOT_ROBOT_SOURCE_ROOT}"
    OCELOT_ROBOT_TEST_DATA="${CMAKE_CURRENT_SOURCE_DIR}/data")
  target_compile_options(${name} PRIVATE $<$<CXX_COMPILER_ID:GNU,Clang>:-Wall -Wextra>)
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

ocelot_robot_test(ocelot_robot_tests test_derivatives.cpp test_errors.cpp test_reference.cpp)
# Own executable: it replaces the global operator new to count allocations.
ocelot_robot_test(ocelot_robot_allocation_tests test_allocation.cpp)
