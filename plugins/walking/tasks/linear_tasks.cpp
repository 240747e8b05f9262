// The tasks that are quadratic in an affine residual of the variables (paper
// Sec. III-A, B, D, E and the point-velocity regularisation of the reference
// settings): contact_centroid, com_velocity, force_regularization,
// joint_regularization, point_velocity_control.
#include <memory>

#include "ocelot/error.hpp"
#include "ocelot/visual.hpp"
#include "ocelot/walking/variables.hpp"
#include "task_component.hpp"
#include "task_functions.hpp"
#include "tasks.hpp"

namespace ocelot::walking::tasks {
namespace {

// Inputs: one 3-vector per contact point of every foot, named by `name(foot, i)`.
std::vector<FunctionInput> pointInputs(const RobotResource& robot,
                                       std::string (*name)(const std::string&, int)) {
  std::vector<FunctionInput> in;
  for (const Foot& f : robot.feet)
    for (int i = 0; i < static_cast<int>(f.points.size()); ++i) in.push_back({name(f.name, i), 3});
  return in;
}

// ---- contact_centroid ---------------------------------------------------------------

// `ocelot view` draws the reference p* (the value the run started with: a hook that moves it
// during a receding-horizon run is not replayed).
class ReferenceTrack final : public VisualTrack {
 public:
  ReferenceTrack(const std::string& instance, const std::vector<double>& reference)
      : reference_(reference) {
    description_.points.push_back(
        {instance + "_reference", "centroid reference (" + instance + ")", {0.1, 0.6, 0.25, 1}});
  }
  const VisualDescription& description() const override { return description_; }
  void frame(const double*, VisualFrame& out) const override { out.points = reference_; }

 private:
  std::vector<double> reference_;
  VisualDescription description_;
};

// 1/2 sum_a w_a (k_a t_rel + 1)^2 (p_bar_a - p*_a)^2, p_bar the mean of all contact points.
class ContactCentroid final : public TaskComponent, public Visual {
 public:
  ContactCentroid(const BuildContext& ctx, const Params& p)
      : TaskComponent(ctx, p, 100.0 * kReferenceToOurWeight) {
    requirePoints();
    weights_ = vector3(p, "weights");  // bounds: checked by the schema
    growth_ = vector3(p, "growth");
    Eigen::Vector3d reference;
    if (p.has("reference")) {
      reference = vector3(p, "reference");
    } else {
      requireStandingConfiguration();
      Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
      const auto points = standingContactPoints(*robot_);
      for (const auto& c : points) centroid += c;
      centroid /= static_cast<double>(points.size());
      reference = centroid + vector3(p, "reference_offset");
    }
    offsets_ = std::make_shared<std::vector<double>>(reference.data(), reference.data() + 3);
  }

  void bind(const VariableLayout& layout) override {
    std::vector<FunctionInput> in = pointInputs(*robot_, pointPosition);
    for (auto& i : in) i = input(layout, i.variable, 3);
    const double share = 1.0 / static_cast<double>(in.size());
    std::vector<ResidualRow> rows(3);
    for (int a = 0; a < 3; ++a) {
      for (size_t j = 0; j < in.size(); ++j)
        rows[a].terms.push_back({3 * static_cast<int>(j) + a, share});
      rows[a].weight = weights_[a];
      rows[a].growth = growth_[a];
    }
    function_ = std::make_shared<QuadraticResidual>("contact_centroid", in, rows, offsets_);
  }

  std::vector<std::string> runtimeParameterNames() const override { return {"reference"}; }
  std::vector<double> runtimeParameter(const std::string& name) const override {
    if (name != "reference") return ProblemComponent::runtimeParameter(name);
    return *offsets_;
  }
  void setRuntimeParameter(const std::string& name, const std::vector<double>& value) override {
    if (name != "reference") return ProblemComponent::setRuntimeParameter(name, value);
    checkRuntimeValue(instance_, name, value, 3);
    *offsets_ = value;
  }
  std::unique_ptr<VisualTrack> visualTrack(const std::vector<std::string>&) const override {
    return std::make_unique<ReferenceTrack>(instance_, *offsets_);
  }

 private:
  Eigen::Vector3d weights_, growth_;
  std::shared_ptr<std::vector<double>> offsets_;
};

// ---- com_velocity -------------------------------------------------------------------

// 1/2 sum_a w_a (h_lin,a - m v*_a)^2 with h_lin the linear momentum (= m x_CoM').
class ComVelocity final : public TaskComponent {
 public:
  ComVelocity(const BuildContext& ctx, const Params& p)
      : TaskComponent(ctx, p, 1.0 * kReferenceToOurWeight) {
    weights_ = vector3(p, "weights");
    offsets_ = std::make_shared<std::vector<double>>(3, 0.0);
    const Eigen::Vector3d v = vector3(p, "desired_velocity");
    velocity_.assign(v.data(), v.data() + 3);
    updateOffsets();
  }

  void bind(const VariableLayout& layout) override {
    std::vector<ResidualRow> rows(3);
    for (int a = 0; a < 3; ++a) {
      rows[a].terms = {{a, 1.0}};
      rows[a].weight = weights_[a];
    }
    function_ = std::make_shared<QuadraticResidual>(
        "com_velocity", std::vector<FunctionInput>{input(layout, kMomentum, 6)}, rows, offsets_);
  }

  std::vector<std::string> runtimeParameterNames() const override { return {"desired_velocity"}; }
  std::vector<double> runtimeParameter(const std::string& name) const override {
    if (name != "desired_velocity") return ProblemComponent::runtimeParameter(name);
    return velocity_;
  }
  void setRuntimeParameter(const std::string& name, const std::vector<double>& value) override {
    if (name != "desired_velocity") return ProblemComponent::setRuntimeParameter(name, value);
    checkRuntimeValue(instance_, name, value, 3);
    velocity_ = value;
    updateOffsets();
  }

 private:
  void updateOffsets() {
    for (int a = 0; a < 3; ++a) (*offsets_)[a] = robot_->mass() * velocity_[a];
  }
  Eigen::Vector3d weights_;
  std::vector<double> velocity_;
  std::shared_ptr<std::vector<double>> offsets_;
};

// ---- force_regularization -----------------------------------------------------------

// sum_feet sum_i 1/2 |f_i - mean_j f_j|^2 over the points of each foot.
class ForceRegularization final : public TaskComponent {
 public:
  ForceRegularization(const BuildContext& ctx, const Params& p)
      : TaskComponent(ctx, p, 0.1 * kReferenceToOurWeight) {
    requirePoints();
  }

  void bind(const VariableLayout& layout) override {
    std::vector<FunctionInput> in = pointInputs(*robot_, pointForce);
    for (auto& i : in) i = input(layout, i.variable, 3);
    std::vector<ResidualRow> rows;
    int first = 0;  // index of the foot's first point among all points
    for (const Foot& f : robot_->feet) {
      const int n = static_cast<int>(f.points.size());
      for (int i = 0; i < n; ++i)
        for (int a = 0; a < 3; ++a) {
          ResidualRow r;
          for (int j = 0; j < n; ++j)
            r.terms.push_back({3 * (first + j) + a, (i == j ? 1.0 : 0.0) - 1.0 / n});
          rows.push_back(r);
        }
      first += n;
    }
    function_ = std::make_shared<QuadraticResidual>("force_regularization", in, rows);
  }
};

// ---- joint_regularization -----------------------------------------------------------

// The group of a joint by name, for the default gain; empty when none matches.
std::string jointGroup(const std::string& joint) {
  auto has = [&](const char* s) { return joint.find(s) != std::string::npos; };
  if (joint.rfind("torso_", 0) == 0) return "torso";
  if (has("_shoulder_") || has("_elbow")) return "arms";
  if (has("_hip_") || has("_knee") || has("_ankle_")) return "legs";
  return "";
}

// 1/2 sum_j W_j (s'_j + K_j (s_j - s*_j))^2.
class JointRegularization final : public TaskComponent {
 public:
  JointRegularization(const BuildContext& ctx, const Params& p)
      : TaskComponent(ctx, p, 0.1 * kReferenceToOurWeight) {
    const robot::Model& m = model();
    const int n = m.numJoints();
    requireStandingConfiguration();
    auto known = [&](const std::string& joint) { m.jointIndex(joint); };
    gains_.assign(n, -1.0);
    for (const auto& [joint, k] : numberMap(p, "gains", known)) {
      if (k < 0) p.fail("gains", "'" + joint + "': gains must be >= 0");
      gains_[m.jointIndex(joint)] = k;
    }
    for (int j = 0; j < n; ++j) {
      if (gains_[j] >= 0) continue;
      const std::string& joint = m.jointNames()[j];
      const std::string group = jointGroup(joint);
      if (group.empty())
        p.fail("gains",
               "joint '" + joint +
                   "' belongs to no group (torso_*, *_shoulder_*, *_elbow*, *_hip_*, *_knee*, "
                   "*_ankle_*): give its gain in 'gains'");
      gains_[j] = p.getDouble("gains_" + group);
    }
    weights_.assign(n, 1.0);
    for (const auto& [joint, w] : numberMap(p, "weights", known)) {
      if (w < 0) p.fail("weights", "'" + joint + "': weights must be >= 0");
      weights_[m.jointIndex(joint)] = w;
    }
    posture_.assign(robot_->initial_q.data() + 7, robot_->initial_q.data() + 7 + n);
    for (const auto& [joint, s] : numberMap(p, "posture", known)) posture_[m.jointIndex(joint)] = s;
  }

  void bind(const VariableLayout& layout) override {
    const int n = model().numJoints();
    std::vector<FunctionInput> in = {input(layout, kJoints, n), input(layout, kJointVelocities, n)};
    std::vector<ResidualRow> rows(n);
    auto offsets = std::make_shared<std::vector<double>>(n);
    for (int j = 0; j < n; ++j) {
      rows[j].terms = {{n + j, 1.0}, {j, gains_[j]}};
      rows[j].weight = weights_[j];
      (*offsets)[j] = gains_[j] * posture_[j];
    }
    function_ = std::make_shared<QuadraticResidual>("joint_regularization", in, rows, offsets);
  }

 private:
  std::vector<double> gains_, weights_, posture_;
};

// ---- point_velocity_control ---------------------------------------------------------

// sum_i 1/2 sum_a W_a u_p,i,a^2.
// sum 1/2 |u_i|^2_W over the points' control `Control` (u_p or u_f), per-component weights.
template <std::string (*Control)(const std::string&, int)>
class PointControlPenalty : public TaskComponent {
 public:
  PointControlPenalty(const BuildContext& ctx, const Params& p, double default_weight,
                      const char* name)
      : TaskComponent(ctx, p, default_weight), name_(name) {
    requirePoints();
    weights_ = vector3(p, "weights");
  }

  void bind(const VariableLayout& layout) override {
    std::vector<FunctionInput> in = pointInputs(*robot_, Control);
    for (auto& i : in) i = input(layout, i.variable, 3);
    std::vector<ResidualRow> rows;
    for (size_t j = 0; j < in.size(); ++j)
      for (int a = 0; a < 3; ++a) {
        ResidualRow r;
        r.terms = {{3 * static_cast<int>(j) + a, 1.0}};
        r.weight = weights_[a];
        rows.push_back(r);
      }
    function_ = std::make_shared<QuadraticResidual>(name_, in, rows);
  }

 private:
  const char* name_;
  Eigen::Vector3d weights_;
};

class PointVelocityControl final : public PointControlPenalty<pointVelocityControl> {
 public:
  PointVelocityControl(const BuildContext& ctx, const Params& p)
      : PointControlPenalty(ctx, p, 5.0 * kReferenceToOurWeight, "point_velocity_control") {}
};

// ---- force_rate_control -------------------------------------------------------------

// With the trapezoidal rule a control enters each defect as u_k + u_k+1, so an
// alternating +a, -a sequence of force rates changes nothing else: unpenalised,
// the solver is free to leave u_f bang-bang between +-M_f, and the shifted plan
// of a receding horizon inherits the oscillation. A small penalty picks the
// smooth solution.
class ForceRateControl final : public PointControlPenalty<pointForceControl> {
 public:
  ForceRateControl(const BuildContext& ctx, const Params& p)
      : PointControlPenalty(ctx, p, 1.0e-3, "force_rate_control") {}
};

}  // namespace

void registerLinearTasks(PluginRegistrar& r) {
  const ExampleVariables positions = examplePointVariables("p", "up", "[0.05, 0.1, 0.01]");
  r.addComponent(
      PluginKind::Cost, "contact_centroid",
      "Contact-points centroid at a reference, 1/2 |p_bar - p*|^2_W (k t + 1)^2 per axis (paper "
      "III-A); default weight 1000 (reference 100 x 10, our quadrature weights knots by dt)",
      Schema()
          .withDefault("weights", ParamType::DoubleList, "[1, 1, 1]",
                       "per-axis weights W (world x, y, z)")
          .size(3)
          .nonNegative()
          .withDefault("growth", ParamType::DoubleList, "[30, 30, 1]",
                       "per-axis time factors k: axis a is weighted by (k_a t_rel + 1)^2, t_rel "
                       "the time since the start of the horizon in seconds")
          .size(3)
          .nonNegative()
          .optional("reference", ParamType::DoubleList,
                    "initial target p* [m] (world); default: the standing centroid plus "
                    "reference_offset. Runtime parameter 'reference' (3 values)")
          .size(3)
          .withDefault("reference_offset", ParamType::DoubleList, "[0.1, 0, 0]",
                       "target relative to the centroid of the contact points in the robot's "
                       "standing configuration [m], when 'reference' is not given (z = 0: on "
                       "the ground)")
          .size(3),
      factory<ContactCentroid>(),
      exampleConfig("variables:\n" + positions.variables + "dynamics:\n" + positions.dynamics +
                    "costs:\n  - {plugin: contact_centroid}\n"
                    "  - {plugin: contact_centroid, name: centroid_fixed, "
                    "reference: [0.2, 0.05, 0.0], weights: [1, 2, 0.5], growth: [3, 0, 1]}\n"));

  r.addComponent(
      PluginKind::Cost, "com_velocity",
      "CoM velocity through the linear momentum, 1/2 |h_lin - m v*|^2_W (paper III-B); default "
      "weight 10 (reference 1 x 10, our quadrature weights knots by dt)",
      Schema()
          .withDefault("desired_velocity", ParamType::DoubleList, "[0.05, 0, 0]",
                       "desired CoM velocity v* [m/s] (world). Runtime parameter "
                       "'desired_velocity' (3 values)")
          .size(3)
          .withDefault("weights", ParamType::DoubleList, "[10, 0.1, 1]",
                       "per-axis weights W (world x, y, z) on the momentum error [1/(kg m/s)^2]")
          .size(3)
          .nonNegative(),
      factory<ComVelocity>(),
      exampleConfig(
          "variables:\n"
          "  - {name: momentum, kind: state, size: 6, initial_guess: [1.0, 0.2, -0.1, 0.3, 0, 0]}\n"
          "  - {name: momentum_rate, kind: control, size: 6, initial_guess: [0, 0, 0, 0, 0, 0]}\n"
          "dynamics:\n  - {plugin: single_integrator, state: momentum, control: momentum_rate}\n"
          "costs:\n  - {plugin: com_velocity}\n"));

  const ExampleVariables forces = examplePointVariables("f", "uf", "[1.0, -2.0, 37.0]");
  r.addComponent(
      PluginKind::Cost, "force_regularization",
      "Contact forces of each foot close to their mean, sum 1/2 |f_i - mean f|^2 (paper III-D); "
      "default weight 1 (reference 0.1 x 10, our quadrature weights knots by dt)",
      Schema(), factory<ForceRegularization>(),
      exampleConfig("variables:\n" + forces.variables + "dynamics:\n" + forces.dynamics +
                    "costs:\n  - {plugin: force_regularization}\n"));

  const ExampleVariables config = exampleConfigurationVariables();
  r.addComponent(
      PluginKind::Cost, "joint_regularization",
      "Joints converge to a posture, 1/2 |s' + K_s (s - s*)|^2_W (paper III-E); default weight "
      "1 (reference 0.1 x 10, our quadrature weights knots by dt)",
      Schema()
          .withDefault("gains_torso", ParamType::Double, "0.1", "K_s of joints named torso_* [1/s]")
          .nonNegative()
          .withDefault("gains_arms", ParamType::Double, "10",
                       "K_s of joints named *_shoulder_* or *_elbow* [1/s]")
          .nonNegative()
          .withDefault("gains_legs", ParamType::Double, "1",
                       "K_s of joints named *_hip_*, *_knee* or *_ankle_* [1/s]")
          .nonNegative()
          .optional("gains", ParamType::Map,
                    "per-joint K_s overriding the group defaults {joint: gain [1/s]}; required "
                    "for joints in no group")
          .optional("weights", ParamType::Map,
                    "per-joint weights W {joint: weight}; joints not listed weigh 1")
          .optional("posture", ParamType::Map,
                    "desired joint positions s* {joint: value [rad or m]}; joints not listed "
                    "keep the robot's standing posture"),
      factory<JointRegularization>(),
      exampleConfig("variables:\n" + config.variables + "dynamics:\n" + config.dynamics +
                    "costs:\n  - {plugin: joint_regularization}\n"
                    "  - {plugin: joint_regularization, name: joints_custom, gains: {torso_yaw: "
                    "2.0}, weights: {l_knee: 3.0}, posture: {r_knee: -0.5}}\n"));

  r.addComponent(
      PluginKind::Cost, "point_velocity_control",
      "Regularises the contact-point velocity controls, sum 1/2 |u_p,i|^2_W (reference settings' "
      "point acceleration); default weight 50 (reference 5 x 10, our quadrature weights knots by "
      "dt)",
      Schema()
          .withDefault("weights", ParamType::DoubleList, "[1, 1, 5]",
                       "per-component weights W of u_p (plane coordinates: two tangents, normal)")
          .size(3)
          .nonNegative(),
      factory<PointVelocityControl>(),
      exampleConfig("variables:\n" + positions.variables + "dynamics:\n" + positions.dynamics +
                    "costs:\n  - {plugin: point_velocity_control}\n"));

  const ExampleVariables force_rates = examplePointVariables("f", "uf", "[1, -2, 40]");
  r.addComponent(
      PluginKind::Cost, "force_rate_control",
      "Regularises the contact-force rate controls, sum 1/2 |u_f,i|^2_W; removes the "
      "alternating (+a, -a) force-rate sequences the trapezoidal rule cannot see; default weight "
      "1e-3",
      Schema()
          .withDefault("weights", ParamType::DoubleList, "[1, 1, 1]",
                       "per-component weights W of u_f (world x, y, z)")
          .size(3)
          .nonNegative(),
      factory<ForceRateControl>(),
      exampleConfig("variables:\n" + force_rates.variables + "dynamics:\n" + force_rates.dynamics +
                    "costs:\n  - {plugin: force_rate_control}\n"));
}

}  // namespace ocelot::walking::tasks
