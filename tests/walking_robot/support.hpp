// Helpers of the walking_robot tests: plugin registry, robot configs (lynx and
// iCub), problem building, and access to the functions of a built problem.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <random>
#include <regex>
#include <string>
#include <vector>

#include "ocelot/bound_function.hpp"
#include "ocelot/config.hpp"
#include "ocelot/derivative_check.hpp"
#include "ocelot/robot/model.hpp"
#include "ocelot/walking/resources.hpp"
#include "ocelot/walking/variables.hpp"
#include "test_support.hpp"  // tests/core: expectErrorContaining
#include "walking_robot.hpp"

namespace walking_test {

using namespace ocelot;
using namespace ocelot::walking;
using Problem = ocelot::Setup;

inline PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry;
    reg->loadAll();
    return reg;
  }();
  return *r;
}

inline std::string sourceDir() {
  return OCELOT_SOURCE_DIR;
}
inline std::string lynxPath() {
  return sourceDir() + "/robots/lynx/model.urdf";
}
// iCub: $OCELOT_ICUB_URDF or ../shared/robots/iCubGazeboV2_5/model.urdf (read by path only).
inline std::string icubPath() {
  if (const char* env = std::getenv("OCELOT_ICUB_URDF")) return env;
  return sourceDir() + "/../shared/robots/iCubGazeboV2_5/model.urdf";
}
inline bool haveIcub() {
  return std::ifstream(icubPath()).good();
}
#define SKIP_WITHOUT_ICUB()                                       \
  do {                                                            \
    if (!haveIcub())                                              \
      GTEST_SKIP() << "iCub model not found at " << icubPath()    \
                   << " (set OCELOT_ICUB_URDF to run this test)"; \
  } while (0)

// The 23 joints of reference-settings.md (the same names exist in lynx).
inline const char* kJointList =
    "[torso_pitch, torso_roll, torso_yaw, l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, "
    "l_elbow, r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow, l_hip_pitch, "
    "l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll, r_hip_pitch, r_hip_roll, "
    "r_hip_yaw, r_knee, r_ankle_pitch, r_ankle_roll]";

// iCub with the reference foot rectangle; `posture` is the initial_posture map (degrees).
inline std::string icubRobot(const std::string& posture, const std::string& extra = "") {
  return "robot:\n  plugin: urdf_robot\n  urdf: " + icubPath() + "\n  base_link: root_link\n" +
         "  joints: " + kJointList + "\n  initial_posture: " + posture +
         "\n  feet:\n"
         "    left: {frame: l_sole, rectangle: {x: [0.1265, -0.0635], y: [0.041, -0.049], z: "
         "-0.01}}\n"
         "    right: {frame: r_sole, rectangle: {x: [0.1265, -0.0635], y: [0.041, -0.049], z: "
         "-0.01}}\n" +
         extra;
}
// The reference posture of reference-settings.md (degrees): its soles are pitched by
// 13.7 deg with a level base.
inline const char* kIcubReferencePosture =
    "{torso_pitch: 15, l_shoulder_pitch: -7, l_shoulder_roll: 22, l_shoulder_yaw: 11, "
    "l_elbow: 30, r_shoulder_pitch: -7, r_shoulder_roll: 22, r_shoulder_yaw: 11, r_elbow: 30, "
    "l_hip_pitch: 5.082, l_hip_roll: 0.406, l_hip_yaw: -0.131, l_knee: -45.249, "
    "l_ankle_pitch: -26.454, l_ankle_roll: -0.351, r_hip_pitch: 5.082, r_hip_roll: 0.406, "
    "r_hip_yaw: -0.131, r_knee: -45.249, r_ankle_pitch: -26.454, r_ankle_roll: -0.351}";
// The same with the hip pitch raised so that the soles are flat with a level base.
inline const char* kIcubFlatPosture =
    "{torso_pitch: 15, l_shoulder_pitch: -7, l_shoulder_roll: 22, l_shoulder_yaw: 11, "
    "l_elbow: 30, r_shoulder_pitch: -7, r_shoulder_roll: 22, r_shoulder_yaw: 11, r_elbow: 30, "
    "l_hip_pitch: 18.795, l_hip_roll: 0.406, l_hip_yaw: -0.131, l_knee: -45.249, "
    "l_ankle_pitch: -26.454, l_ankle_roll: -0.351, r_hip_pitch: 18.795, r_hip_roll: 0.406, "
    "r_hip_yaw: -0.131, r_knee: -45.249, r_ankle_pitch: -26.454, r_ankle_roll: -0.351}";

inline std::string expand(std::string text) {
  return std::regex_replace(text, std::regex("\\$DATA"), sourceDir());
}

inline Problem build(const std::string& text, const std::string& dir = "") {
  Config c = parseConfig(expand(text), "test.yaml", dir.empty() ? sourceDir() : dir);
  return buildSetup(c, registry());
}

// Every constraint of the walking problem, with the stand-in variables it needs.
inline const char* kAllConstraints =
    "constraints:\n"
    "  - {plugin: com_consistency}\n"
    "  - {plugin: momentum_consistency}\n"
    "  - {plugin: contact_kinematics}\n"
    "  - {plugin: unit_quaternion}\n"
    "  - {plugin: feet_lateral_distance}\n"
    "  - {plugin: feet_sagittal_distance}\n"
    "  - {plugin: com_height_bound}";
inline std::vector<std::string> allStandIns(int per_foot = 4) {
  std::vector<std::string> v = {kCom, kMomentum};
  for (const auto& p : pointPositionNames(per_foot)) v.push_back(p);
  return v;
}
inline Problem buildAll(const std::string& robot) {
  return build(problemConfig(robot, kAllConstraints, allStandIns()));
}

inline std::shared_ptr<RobotResource> robotOf(const Problem& s) {
  return s.resources.get<RobotResource>("robot", "test");
}

// A function of the problem (constraint or dynamics term) with its bound inputs.
struct Fn {
  KnotFunctionPtr f;
  BoundFunction bound;
  const ConstraintTerm* term = nullptr;  // null for dynamics
  std::vector<double> local(const std::vector<double>& z_knot) const {
    std::vector<double> z(bound.inputSize());
    bound.gather(z_knot.data(), z.data());
    return z;
  }
  std::vector<double> eval(const std::vector<double>& z_knot) const {
    auto data = f->createData();
    std::vector<double> out(f->outputSize());
    f->evaluate(local(z_knot).data(), KnotContext{}, data.get(), out.data());
    return out;
  }
};

inline Fn constraintNamed(const Problem& s, const std::string& function_name) {
  for (const auto& c : s.problem->constraints)
    if (c.term.function->name() == function_name) {
      Fn fn{c.term.function, BoundFunction::bind(c.term.function, s.problem->layout, c.owner),
            &c.term};
      return fn;
    }
  ADD_FAILURE() << "no constraint function named '" << function_name << "'";
  return {};
}

inline std::vector<Fn> allFunctions(const Problem& s) {
  std::vector<Fn> out;
  for (const auto& c : s.problem->constraints)
    out.push_back({c.term.function,
                   BoundFunction::bind(c.term.function, s.problem->layout, c.owner), &c.term});
  for (const auto& d : s.problem->dynamics_terms)
    if (d.plugin == "floating_base")
      out.push_back(
          {d.term.function, BoundFunction::bind(d.term.function, s.problem->layout, d.owner)});
  return out;
}

// Writes `v` into variable `name` of the knot vector.
inline void set(const Problem& s, std::vector<double>& z, const std::string& name,
                const Eigen::VectorXd& v) {
  const VariableInfo& info = s.problem->layout.get(name);
  ASSERT_EQ(info.spec.size, v.size()) << name;
  for (int i = 0; i < v.size(); ++i) z[info.offset + i] = v[i];
}
inline Eigen::VectorXd get(const Problem& s, const std::vector<double>& z,
                           const std::string& name) {
  const VariableInfo& info = s.problem->layout.get(name);
  return Eigen::Map<const Eigen::VectorXd>(z.data() + info.offset, info.spec.size);
}

// Seeded generator; the seed is $OCELOT_TEST_SEED or the default, and is printed.
inline unsigned testSeed(unsigned fallback = 20261214u) {
  unsigned seed = fallback;
  if (const char* env = std::getenv("OCELOT_TEST_SEED"))
    seed = static_cast<unsigned>(std::stoul(env));
  std::printf("[ seed     ] %u (set OCELOT_TEST_SEED to reproduce)\n", seed);
  return seed;
}

}  // namespace walking_test
