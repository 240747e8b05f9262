// Example problems of the walking_robot plugins (run by tests/core/test_all_plugins.cpp).
#include <sstream>

#include "ocelot/walking/variables.hpp"
#include "walking_robot.hpp"

namespace ocelot::walking {
namespace {

// lynx in the walking posture of robots/lynx/README.md (23 joints, 4 corners per sole).
const char* kRobot = R"(robot:
  plugin: urdf_robot
  urdf: $DATA/robots/lynx/model.urdf
  joints: [torso_pitch, torso_roll, torso_yaw,
           l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow,
           r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow,
           l_hip_pitch, l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll,
           r_hip_pitch, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch, r_ankle_roll]
  angle_unit: rad
  initial_posture: {torso_pitch: 0.1, l_shoulder_roll: 0.2, r_shoulder_roll: 0.2,
                    l_elbow: 0.5, r_elbow: 0.5, l_hip_pitch: 0.3, r_hip_pitch: 0.3,
                    l_knee: -0.6, r_knee: -0.6, l_ankle_pitch: 0.3, r_ankle_pitch: 0.3}
  feet:
    left: {frame: l_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}
    right: {frame: r_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}
  guess_translation: [0.05, 0, 0]
)";

// A state with xdot = <name>_rate standing in for a variable of another plugin.
void standIn(std::ostringstream& vars, std::ostringstream& dyn, const std::string& name, int size) {
  vars << "  - {name: " << name << ", kind: state, size: " << size << "}\n"
       << "  - {name: " << name << "_rate, kind: control, size: " << size << "}\n";
  dyn << "  - {plugin: single_integrator, name: " << name << "_integrator, state: " << name
      << ", control: " << name << "_rate}\n";
}

}  // namespace

const char* lynxRobotConfig() {
  return kRobot;
}

std::vector<std::string> pointPositionNames(int per_foot) {
  std::vector<std::string> names;
  for (const char* foot : {"left", "right"})
    for (int i = 0; i < per_foot; ++i) names.push_back(pointPosition(foot, i));
  return names;
}

std::string problemConfig(const std::string& robot, const std::string& section,
                          const std::vector<std::string>& standins) {
  std::ostringstream vars, dyn;
  for (const auto& s : standins) standIn(vars, dyn, s, s == kMomentum ? 6 : 3);
  std::ostringstream out;
  out << "horizon: {intervals: 3, dt: 0.1}\n" << robot;
  if (!vars.str().empty()) out << "variables:\n" << vars.str();
  out << "dynamics:\n  - {plugin: floating_base}\n" << dyn.str();
  if (!section.empty()) out << section << "\n";
  out << "integrator: {plugin: trapezoidal}\n"
         "transcription: {plugin: multiple_shooting}\n"
         "solver: {plugin: ipopt}\n";
  return out.str();
}

std::string exampleConfig(const std::string& section, const std::vector<std::string>& standins) {
  return problemConfig(kRobot, section, standins);
}

}  // namespace ocelot::walking
