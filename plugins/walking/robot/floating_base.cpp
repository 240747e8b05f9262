// The `floating_base` dynamics (paper Sec. II-D): the base pose and the joints
// are states, the body-frame base velocity, the quaternion rate and the joint
// velocities are controls:
//   p_B' = R(rho) v_B,   rho' = u_rho,   s' = u_s.
#include <fnmatch.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "knot_function.hpp"
#include "ocelot/error.hpp"
#include "ocelot/walking/variables.hpp"
#include "quaternion.hpp"
#include "walking_robot.hpp"

namespace ocelot::walking {
namespace {

using Eigen::Map;
using Eigen::Vector3d;

constexpr double kDegree = M_PI / 180.0;

// The velocity bounds of reference-settings.md, by joint group [rad/s].
const char* kDefaultVelocityLimits =
    "{'torso_*': 0.6, '*_shoulder_*': 1.0, '*_elbow': 1.0, '*_hip_*': 2.0, '*_knee': 2.0, "
    "'*_ankle_*': 2.0}";

// p_B' = R(rho) v_B. z = [rho (4), v_B (3)].
class BaseVelocity final : public BlockFunction {
 public:
  BaseVelocity()
      : BlockFunction("base_velocity", {{kBaseQuaternion, 4}, {kBaseVelocity, 3}},
                      xyzNames("base' ")) {
    for (int r = 0; r < 3; ++r) addJacobian(r, range(0, 7));
    addHessianLower(range(0, 4));
    addHessianCross(range(4, 3), range(0, 4));
    finalizePattern();
  }
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<BlockData>(3, 7);
  }
  void evaluate(const double* z, const KnotContext&, FunctionData*, double* out) const override {
    Map<Vector3d>{out} = quat::rotate(Map<const quat::Vec4>(z), Map<const Vector3d>(z + 4));
  }

 protected:
  void fillJacobian(const double* z, const KnotContext&, BlockData& d) const override {
    const quat::Vec4 rho = Map<const quat::Vec4>(z);
    d.J.leftCols<4>() = quat::rotateJacobian(rho, Map<const Vector3d>(z + 4));
    for (int c = 0; c < 3; ++c) d.J.col(4 + c) = quat::rotate(rho, Vector3d::Unit(c));
  }
  void fillHessian(const double* z, const KnotContext&, const double* w,
                   BlockData& d) const override {
    const quat::Vec4 rho = Map<const quat::Vec4>(z);
    const Vector3d l = Map<const Vector3d>(w);
    d.H.topLeftCorner<4, 4>() = quat::rotateHessian(l, Map<const Vector3d>(z + 4));
    d.H.bottomLeftCorner<3, 4>() = quat::rotateTransposeJacobian(rho, l);
  }
};

// [rho'; s'] = [u_rho; u_s]: linear, z = [u_rho (4), u_s (n)].
class Rates final : public BlockFunction {
 public:
  explicit Rates(int n)
      : BlockFunction("rates", {{kBaseQuaternionRate, 4}, {kJointVelocities, n}}, names(n)),
        size_(4 + n) {
    for (int r = 0; r < size_; ++r) addJacobian(r, r);
    finalizePattern();
  }
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<BlockData>(size_, size_);
  }
  void evaluate(const double* z, const KnotContext&, FunctionData*, double* out) const override {
    std::copy(z, z + size_, out);
  }

 protected:
  void fillJacobian(const double*, const KnotContext&, BlockData& d) const override {
    d.J.diagonal().setOnes();
  }
  void fillHessian(const double*, const KnotContext&, const double*, BlockData&) const override {}

 private:
  static std::vector<std::string> names(int n) {
    std::vector<std::string> v = {"base_q' w", "base_q' x", "base_q' y", "base_q' z"};
    for (int j = 0; j < n; ++j) v.push_back("joints' " + std::to_string(j));
    return v;
  }
  int size_;
};

bool isPattern(const std::string& s) {
  return s.find_first_of("*?[") != std::string::npos;
}

// Joint velocity bounds: exact names win over patterns; patterns that match a joint
// must agree; unmatched joints get default_velocity_limit; never above the URDF.
std::vector<double> velocityLimits(const Params& p, const robot::Model& model) {
  const std::string key = "velocity_limits";
  const YAML::Node node = p.node(key);
  const bool is_default = YAML::Dump(node) == YAML::Dump(YAML::Load(kDefaultVelocityLimits));
  const int n = model.numJoints();
  std::vector<double> limit(n, p.getDouble("default_velocity_limit"));
  std::vector<std::string> source(n);  // the pattern that set a joint ("" if none)
  std::vector<bool> exact(n, false);
  std::vector<std::pair<std::string, double>> patterns;
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string name = it->first.Scalar();
    const double v = finiteNumber(p, key, it->second, "'" + name + "'");
    if (!(v > 0)) p.fail(key, "'" + name + "': the bound must be positive, got " + formatNumber(v));
    if (isPattern(name)) {
      patterns.emplace_back(name, v);
      continue;
    }
    const int j = controlledJoint(p, key, model, name);
    limit[j] = v;
    exact[j] = true;
  }
  for (const auto& [pattern, v] : patterns) {
    bool matched = false;
    for (int j = 0; j < n; ++j) {
      if (fnmatch(pattern.c_str(), model.jointNames()[j].c_str(), 0) != 0) continue;
      matched = true;
      if (exact[j]) continue;
      if (!source[j].empty() && limit[j] != v)
        p.fail(key, "joint '" + model.jointNames()[j] + "' matches both '" + source[j] + "' (" +
                        formatNumber(limit[j]) + ") and '" + pattern + "' (" + formatNumber(v) +
                        "); give the joint its own entry");
      limit[j] = v;
      source[j] = pattern;
    }
    if (!matched && !is_default)
      p.fail(key, "pattern '" + pattern + "' matches no controlled joint");
  }
  for (int j = 0; j < n; ++j) limit[j] = std::min(limit[j], model.jointVelocityLimits()[j]);
  return limit;
}

class FloatingBase final : public ProblemComponent {
 public:
  FloatingBase(const BuildContext& ctx, const Params& p)
      : robot_(robotResource(ctx)), instance_(ctx.instance_name) {
    const robot::Model& model = *robot_->model;
    const int n = model.numJoints();
    lower_ = model.jointLowerLimits();
    upper_ = model.jointUpperLimits();
    const std::vector<bool> prismatic = prismaticJoints(robot_->urdf_path, model.jointNames());
    const YAML::Node limits = p.node("position_limits");
    for (auto it = limits.begin(); it != limits.end(); ++it) {
      const std::string name = it->first.Scalar();
      const int j = controlledJoint(p, "position_limits", model, name);
      const YAML::Node v = it->second;
      if (!v.IsSequence() || v.size() != 2)
        p.fail("position_limits", "joint '" + name + "': expected [lower, upper]");
      const double k = prismatic[j] ? 1.0 : kDegree;
      const double lo = finiteNumber(p, "position_limits", v[0], "joint '" + name + "'");
      const double hi = finiteNumber(p, "position_limits", v[1], "joint '" + name + "'");
      if (!(lo < hi))
        p.fail("position_limits", "joint '" + name + "': lower " + formatNumber(lo) +
                                      " must be below upper " + formatNumber(hi));
      lower_[j] = lo * k;
      upper_[j] = hi * k;
    }
    for (int j = 0; j < n; ++j) {
      const double s = robot_->initial_q[7 + j];
      if (s < lower_[j] || s > upper_[j]) {
        const double k = prismatic[j] ? 1.0 : kDegree;
        const std::string u = prismatic[j] ? " m" : " deg";
        p.fail("position_limits", "the standing posture has joint '" + model.jointNames()[j] +
                                      "' = " + formatNumber(s / k) + u + ", outside its limits [" +
                                      formatNumber(lower_[j] / k) + ", " +
                                      formatNumber(upper_[j] / k) + "]" + u);
      }
    }
    velocity_ = velocityLimits(p, model);
  }

  void declareVariables(VariableLayout& layout) override {
    const robot::Model& model = *robot_->model;
    const int n = model.numJoints();
    std::vector<std::string> joints, rates;
    for (const auto& name : model.jointNames()) {
      joints.push_back("joint." + name);
      rates.push_back("joint_velocity." + name);
    }
    auto declare = [&](const char* name, VariableKind kind, int size, VariableShape shape,
                       std::vector<std::string> columns, std::vector<double> lower,
                       std::vector<double> upper, const std::string& doc) {
      VariableSpec v;
      v.name = name;
      v.kind = kind;
      v.size = size;
      v.shape = shape;
      v.columns = std::move(columns);
      v.lower = std::move(lower);
      v.upper = std::move(upper);
      v.owner = instance_;
      v.doc = doc;
      layout.declare(v);
    };
    std::vector<double> vlo(n), vhi = velocity_;
    for (int j = 0; j < n; ++j) vlo[j] = -velocity_[j];
    declare(kBasePosition, VariableKind::State, 3, VariableShape::Vector3,
            {"base_x", "base_y", "base_z"}, {}, {}, "base position p_B in the world [m]");
    declare(kBaseQuaternion, VariableKind::State, 4, VariableShape::Quaternion,
            {"base_qw", "base_qx", "base_qy", "base_qz"}, {}, {},
            "base quaternion rho (w, x, y, z), normalised by a constraint, not the dynamics");
    declare(kJoints, VariableKind::State, n, VariableShape::Generic, joints, lower_, upper_,
            "joint positions s [rad or m], within the URDF (or position_limits) limits");
    declare(kBaseVelocity, VariableKind::Control, 3, VariableShape::Vector3,
            {"base_v_x", "base_v_y", "base_v_z"}, {}, {},
            "base linear velocity in body coordinates v_B [m/s]");
    declare(kBaseQuaternionRate, VariableKind::Control, 4, VariableShape::Quaternion,
            {"base_qdot_w", "base_qdot_x", "base_qdot_y", "base_qdot_z"}, {}, {},
            "base quaternion rate u_rho [1/s]");
    declare(kJointVelocities, VariableKind::Control, n, VariableShape::Generic, rates, vlo, vhi,
            "joint velocities u_s [rad/s or m/s]");
  }

  void bind(const VariableLayout&) override {
    base_ = std::make_shared<BaseVelocity>();
    rates_ = std::make_shared<Rates>(robot_->model->numJoints());
  }
  std::vector<DynamicsTerm> dynamics() const override {
    return {{base_, {kBasePosition}}, {rates_, {kBaseQuaternion, kJoints}}};
  }

  void initialGuess(const VariableLayout& layout, const KnotContext& ctx,
                    double* z) const override {
    writeConfiguration(layout, z, ctx.knot >= 1);
    for (const char* v : {kBaseVelocity, kBaseQuaternionRate, kJointVelocities}) {
      const VariableInfo& info = layout.get(v, instance_);
      std::fill(z + info.offset, z + info.offset + info.spec.size, 0.0);
    }
  }
  void initialState(const VariableLayout& layout, double* x0,
                    std::vector<bool>& fixed) const override {
    writeConfiguration(layout, x0, false);
    for (const char* v : {kBasePosition, kBaseQuaternion, kJoints}) {
      const VariableInfo& info = layout.get(v, instance_);
      std::fill(fixed.begin() + info.offset, fixed.begin() + info.offset + info.spec.size, true);
    }
  }

 private:
  void writeConfiguration(const VariableLayout& layout, double* z, bool translated) const {
    const Eigen::VectorXd& q = robot_->initial_q;
    const int n = robot_->model->numJoints();
    Map<Vector3d>(z + layout.get(kBasePosition, instance_).offset) =
        q.head<3>() + (translated ? robot_->guess_translation : Vector3d::Zero());
    Map<quat::Vec4>(z + layout.get(kBaseQuaternion, instance_).offset) = q.segment<4>(3);
    Map<Eigen::VectorXd>(z + layout.get(kJoints, instance_).offset, n) = q.tail(n);
  }

  std::shared_ptr<const RobotResource> robot_;
  std::string instance_;
  std::vector<double> lower_, upper_, velocity_;
  KnotFunctionPtr base_, rates_;
};

}  // namespace

void registerFloatingBase(PluginRegistrar& registrar) {
  registrar.addComponent(
      PluginKind::Dynamics, "floating_base",
      "Floating-base kinematics: base' = R(base_q) base_v, base_q' = base_qdot, joints' = "
      "joints_velocity",
      Schema()
          .withDefault("position_limits", ParamType::Map, "{}",
                       "joint -> [lower, upper] replacing its URDF position limits [deg; m for "
                       "prismatic joints], e.g. {l_shoulder_roll: [10, 160]}")
          .withDefault("velocity_limits", ParamType::Map, kDefaultVelocityLimits,
                       "joint name or glob pattern (*, ?, [..]) -> symmetric bound on its "
                       "velocity [rad/s; m/s for prismatic joints]; a name wins over patterns, "
                       "matching patterns must agree, and no bound exceeds the URDF velocity "
                       "limit. The default is reference-settings.md (legs 2, torso 0.6, arms 1); "
                       "its patterns may match nothing, a configured pattern must match a joint")
          .withDefault("default_velocity_limit", ParamType::Double, "1.0",
                       "velocity bound of the joints that velocity_limits does not mention "
                       "[rad/s; m/s for prismatic joints]")
          .positive(),
      [](const BuildContext& ctx, const Params& p) {
        return std::make_shared<FloatingBase>(ctx, p);
      },
      exampleConfig("", {}));
}

}  // namespace ocelot::walking
