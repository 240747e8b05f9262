// The walking_robot plugin library: urdf_robot, floating_base and the robot-side
// constraints of the walking planner.
#include "walking_robot.hpp"

OCELOT_PLUGIN(registrar) {
  ocelot::walking::registerUrdfRobot(registrar);
  ocelot::walking::registerFloatingBase(registrar);
  ocelot::walking::registerConstraints(registrar);
}
