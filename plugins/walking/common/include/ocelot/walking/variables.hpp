#pragma once
// Names of the walking problem's variables, shared by all walking plugins.
// Output columns (trajectory.csv) are documented in docs/output-formats.md.
#include <string>
#include <vector>

namespace ocelot::walking {

// Per contact point i of foot F (F = left|right, i = 0..N-1):
inline std::string pointForce(const std::string& foot, int i) {  // state, 3
  return foot + "_" + std::to_string(i) + "_f";
}
inline std::string pointPosition(const std::string& foot, int i) {  // state, 3
  return foot + "_" + std::to_string(i) + "_p";
}
inline std::string pointForceControl(const std::string& foot, int i) {  // control, 3
  return foot + "_" + std::to_string(i) + "_uf";
}
inline std::string pointVelocityControl(const std::string& foot,
                                        int i) {  // control, 3 (plane coords)
  return foot + "_" + std::to_string(i) + "_up";
}
// Columns "<name>x", "<name>y", "<name>z", e.g. left_0_fx.
inline std::vector<std::string> xyzColumns(const std::string& name) {
  return {name + "x", name + "y", name + "z"};
}

constexpr const char* kMomentum = "momentum";             // state, 6: linear, angular (at the CoM)
constexpr const char* kCom = "com";                       // state, 3
constexpr const char* kBasePosition = "base";             // state, 3
constexpr const char* kBaseQuaternion = "base_q";         // state, 4 (w, x, y, z)
constexpr const char* kJoints = "joints";                 // state, n: columns joint.<urdf name>
constexpr const char* kBaseVelocity = "base_v";           // control, 3: body-frame linear velocity
constexpr const char* kBaseQuaternionRate = "base_qdot";  // control, 4
constexpr const char* kJointVelocities = "joints_velocity";  // control, n: joint_velocity.<name>

}  // namespace ocelot::walking
