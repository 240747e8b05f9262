# The robot side of the walking planner: the urdf_robot resource, the floating_base
# dynamics and the robot constraints (CoM, momentum, contact kinematics, unit
# quaternion, feet lateral distance, CoM height).
find_package(PkgConfig REQUIRED)
pkg_check_modules(OCELOT_WALKING_ROBOT_URDFDOM REQUIRED IMPORTED_TARGET urdfdom)
ocelot_add_plugin(walking_robot
  SOURCES plugin.cpp urdf_robot.cpp floating_base.cpp constraints.cpp knot_function.cpp
          config_util.cpp examples.cpp robot_visual.cpp
  LIBRARIES ocelot_walking ocelot_robot PkgConfig::OCELOT_WALKING_ROBOT_URDFDOM)
# A missing symbol should fail the link, not the plugin load.
target_link_options(ocelot_walking_robot PRIVATE -Wl,--no-undefined)
