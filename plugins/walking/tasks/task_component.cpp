#include "task_component.hpp"

#include <cmath>
#include <sstream>

#include "ocelot/error.hpp"
#include "ocelot/robot/model.hpp"

namespace ocelot::walking::tasks {

TaskComponent::TaskComponent(const BuildContext& ctx, Params params, double default_weight)
    : instance_(ctx.instance_name), params_(std::move(params)), weight_(default_weight) {
  if (params_.has("weight")) {
    // The core reads `weight` itself (and multiplies the term's weight by it), so the
    // term carries 1 and the config's value replaces the default.
    const YAML::Node n = params_.root()["weight"];
    double w = 0.0;
    bool ok = n.IsScalar();
    if (ok) {
      try {
        w = n.as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok || !std::isfinite(w) || w < 0.0)
      params_.fail("weight", "expected a finite number >= 0");
    weight_ = 1.0;
  }
  if (!ctx.resources) throw ConfigError("plugin '" + instance_ + "' needs the robot resource");
  robot_ = ctx.resources->get<RobotResource>("robot", instance_);
  if (!robot_->model) throw ConfigError("plugin '" + instance_ + "': the robot has no model");
}

std::vector<CostTerm> TaskComponent::costs() const {
  CostTerm t;
  t.function = function_;
  t.type = CostTerm::Type::Lagrange;
  t.weight.weight = weight_;
  return {t};
}

FunctionInput TaskComponent::input(const VariableLayout& layout, const std::string& name,
                                   int size) const {
  const VariableInfo& v = layout.get(name, instance_);
  if (v.spec.size != size)
    throw ConfigError("plugin '" + instance_ + "': variable '" + name + "' has size " +
                      std::to_string(v.spec.size) + ", expected " + std::to_string(size));
  return {name, size};
}

void TaskComponent::requirePoints() const {
  if (robot_->numPoints() == 0)
    throw ConfigError("plugin '" + instance_ + "': the robot has no contact points");
}

void TaskComponent::requireStandingConfiguration() const {
  if (robot_->initial_q.size() != model().nq())
    throw ConfigError("plugin '" + instance_ + "': the robot's standing configuration has " +
                      std::to_string(robot_->initial_q.size()) + " entries, expected " +
                      std::to_string(model().nq()));
}

Eigen::Vector3d vector3(const Params& p, const std::string& key) {
  const std::vector<double> v = p.getDoubles(key);
  if (v.size() != 3) p.fail(key, "expected 3 values, got " + std::to_string(v.size()));
  for (double x : v)
    if (!std::isfinite(x)) p.fail(key, "expected finite numbers");
  return Eigen::Vector3d(v[0], v[1], v[2]);
}

std::vector<std::pair<std::string, double>> numberMap(
    const Params& p, const std::string& key, const std::function<void(const std::string&)>& check) {
  std::vector<std::pair<std::string, double>> out;
  if (!p.has(key)) return out;
  const YAML::Node n = p.root()[key];
  if (!n.IsMap()) p.fail(key, "expected a map {name: number}");
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string name = it->first.Scalar();
    try {
      check(name);
    } catch (const std::exception& e) {
      p.fail(key, "'" + name + "': " + e.what());
    }
    double v = 0.0;
    bool ok = it->second.IsScalar();
    if (ok) {
      try {
        v = it->second.as<double>();
      } catch (const YAML::Exception&) {
        ok = false;
      }
    }
    if (!ok || !std::isfinite(v)) p.fail(key, "'" + name + "': expected a finite number");
    out.emplace_back(name, v);
  }
  return out;
}

int jointIndex(const Params& p, const std::string& key, const robot::Model& model,
               const std::string& joint) {
  try {
    return model.jointIndex(joint);
  } catch (const robot::ModelError& e) {
    p.fail(key, e.what());
  }
}

robot::FrameIndex frameIndex(const Params& p, const std::string& key, const robot::Model& model,
                             const std::string& frame) {
  try {
    return model.frameIndex(frame);
  } catch (const robot::ModelError& e) {
    p.fail(key, e.what());
  }
}

void checkRuntimeValue(const std::string& instance, const std::string& name,
                       const std::vector<double>& value, int size) {
  if (static_cast<int>(value.size()) != size)
    throw ConfigError("plugin '" + instance + "': runtime parameter '" + name + "' needs " +
                      std::to_string(size) + " values, got " + std::to_string(value.size()));
  for (double v : value)
    if (!std::isfinite(v))
      throw ConfigError("plugin '" + instance + "': runtime parameter '" + name +
                        "' must be finite");
}

std::vector<Eigen::Vector3d> standingContactPoints(const RobotResource& robot) {
  const robot::Model& m = *robot.model;
  robot::Data d(m);
  robot::computeKinematics(m, d, robot.initial_q);
  std::vector<Eigen::Vector3d> out;
  for (const Foot& f : robot.feet)
    for (const Eigen::Vector3d& c : f.points)
      out.push_back(robot::framePosition(m, d, f.frame_index, c));
  return out;
}

std::vector<double> standingRotations(const RobotResource& robot,
                                      const std::vector<robot::FrameIndex>& frames) {
  const robot::Model& m = *robot.model;
  robot::Data d(m);
  robot::computeKinematics(m, d, robot.initial_q);
  std::vector<double> out;
  for (robot::FrameIndex f : frames) {
    const Eigen::Matrix3d R = robot::frameRotation(m, d, f);
    out.insert(out.end(), R.data(), R.data() + 9);
  }
  return out;
}

Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw) {
  const double cr = std::cos(roll), sr = std::sin(roll);
  const double cp = std::cos(pitch), sp = std::sin(pitch);
  const double cy = std::cos(yaw), sy = std::sin(yaw);
  Eigen::Matrix3d rx, ry, rz;
  rx << 1, 0, 0, 0, cr, -sr, 0, sr, cr;
  ry << cp, 0, sp, 0, 1, 0, -sp, 0, cp;
  rz << cy, -sy, 0, sy, cy, 0, 0, 0, 1;
  return rz * ry * rx;
}

std::string exampleConfig(const std::string& body) {
  // lynx in its suggested walking posture (robots/lynx/README.md), the joints of the
  // reference settings' order.
  return "horizon: {intervals: 3, dt: 0.1}\n"
         "robot:\n"
         "  plugin: urdf_robot\n"
         "  urdf: $DATA/robots/lynx/model.urdf\n"
         "  joints: [torso_pitch, torso_roll, torso_yaw, l_shoulder_pitch, l_shoulder_roll,\n"
         "           l_shoulder_yaw, l_elbow, r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw,\n"
         "           r_elbow, l_hip_pitch, l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch,\n"
         "           l_ankle_roll, r_hip_pitch, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch,\n"
         "           r_ankle_roll]\n"
         "  angle_unit: rad\n"
         "  initial_posture: {torso_pitch: 0.1, l_shoulder_roll: 0.2, r_shoulder_roll: 0.2,\n"
         "                    l_elbow: 0.5, r_elbow: 0.5, l_hip_pitch: 0.3, r_hip_pitch: 0.3,\n"
         "                    l_knee: -0.6, r_knee: -0.6, l_ankle_pitch: 0.3, r_ankle_pitch: 0.3}\n"
         "  feet:\n"
         "    left: {frame: l_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04]}}\n"
         "    right: {frame: r_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04]}}\n" +
         body +
         "integrator: {plugin: trapezoidal}\n"
         "transcription: {plugin: multiple_shooting}\n"
         "solver: {plugin: ipopt}\n";
}

ExampleVariables examplePointVariables(const std::string& state_suffix,
                                       const std::string& control_suffix,
                                       const std::string& state_guess) {
  ExampleVariables v;
  for (const char* foot : {"left", "right"})
    for (int i = 0; i < 4; ++i) {
      const std::string base = std::string(foot) + "_" + std::to_string(i) + "_";
      v.variables += "  - {name: " + base + state_suffix +
                     ", kind: state, size: 3, initial_guess: " + state_guess + "}\n";
      v.variables += "  - {name: " + base + control_suffix +
                     ", kind: control, size: 3, initial_guess: [0.1, -0.2, 0.05]}\n";
      v.dynamics += "  - {plugin: single_integrator, name: " + base + state_suffix +
                    "_dynamics, state: " + base + state_suffix + ", control: " + base +
                    control_suffix + "}\n";
    }
  return v;
}

ExampleVariables exampleConfigurationVariables() {
  ExampleVariables v;
  // The suggested walking posture of robots/lynx/README.md, slightly perturbed.
  const std::string joints =
      "[0.12, 0.01, -0.02, 0.0, 0.2, 0.0, 0.5, 0.0, 0.2, 0.0, 0.5, 0.3, 0.0, 0.0, -0.6, 0.3, "
      "0.0, 0.3, 0.0, 0.0, -0.6, 0.3, 0.0]";
  std::string joint_rates = "[";
  for (int j = 0; j < 23; ++j)
    joint_rates += (j ? ", " : "") + std::to_string(0.01 * (j % 7) - 0.03);
  joint_rates += "]";
  v.variables =
      "  - {name: base, kind: state, size: 3, initial_guess: [0.0, 0.0, 0.51]}\n"
      "  - {name: base_q, kind: state, size: 4, initial_guess: [0.999, 0.01, 0.02, 0.03]}\n"
      "  - {name: joints, kind: state, size: 23, initial_guess: " +
      joints +
      "}\n"
      "  - {name: base_v, kind: control, size: 3, initial_guess: [0.05, 0.0, 0.0]}\n"
      "  - {name: base_qdot, kind: control, size: 4, initial_guess: [0.0, 0.01, -0.02, 0.03]}\n"
      "  - {name: joints_velocity, kind: control, size: 23, initial_guess: " +
      joint_rates + "}\n";
  v.dynamics =
      "  - {plugin: single_integrator, name: base_dynamics, state: base, control: base_v}\n"
      "  - {plugin: single_integrator, name: base_q_dynamics, state: base_q, control: "
      "base_qdot}\n"
      "  - {plugin: single_integrator, name: joints_dynamics, state: joints, control: "
      "joints_velocity}\n";
  return v;
}

}  // namespace ocelot::walking::tasks
