# Tests of the walking_robot plugins (urdf_robot, floating_base, robot constraints).
# The iCub model is read from $OCELOT_ICUB_URDF or ../shared/robots/iCubGazeboV2_5/model.urdf
# relative to the source root (never copied here); its tests skip when it is absent.
set(walking_robot_dir ${PROJECT_SOURCE_DIR}/plugins/walking/robot)
function(ocelot_walking_robot_test name)
  # examples.cpp provides the problem builders the plugins' example configs use.
  add_executable(${name} ${ARGN} ${walking_robot_dir}/examples.cpp)
  target_link_libraries(${name} PRIVATE ocelot_core ocelot_walking ocelot_robot GTest::gtest_main)
  target_include_directories(${name} PRIVATE ${walking_robot_dir} ${PROJECT_SOURCE_DIR}/tests/core)
  target_compile_definitions(${name} PRIVATE OCELOT_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  # The plugins the test configs load.
  foreach(plugin walking_robot examples basic trapezoidal multiple_shooting ipopt)
    if(TARGET ocelot_${plugin})
      add_dependencies(${name} ocelot_${plugin})
    endif()
  endforeach()
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60)
endfunction()

ocelot_walking_robot_test(walking_robot_tests
  test_urdf_robot.cpp test_floating_base.cpp test_constraints.cpp)
# Own executable: it interposes malloc to count allocations; exported so that the dlopen-ed
# plugins resolve malloc to it.
ocelot_walking_robot_test(walking_robot_allocation_tests test_allocation.cpp ${PROJECT_SOURCE_DIR}/tests/common/malloc_interposer.cpp)
set_target_properties(walking_robot_allocation_tests PROPERTIES ENABLE_EXPORTS ON)
