#pragma once
// What every walking task shares: one scalar Lagrange cost term, the robot
// resource, the default weight, and validated parameter helpers.
#include <Eigen/Core>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/component.hpp"
#include "ocelot/params.hpp"
#include "ocelot/plugin.hpp"
#include "ocelot/walking/resources.hpp"

namespace ocelot::walking::tasks {

// The reference settings sum the costs over the mesh points without dt; our
// quadrature weights every knot by dt = 0.1 s, so the default weights are theirs x 10.
constexpr double kReferenceToOurWeight = 10.0;

class TaskComponent : public ProblemComponent {
 public:
  // `default_weight` is used unless the config gives `weight` (which then replaces it;
  // the core applies weight, weight_growth and weight_power).
  TaskComponent(const BuildContext& ctx, Params params, double default_weight);

  std::vector<CostTerm> costs() const override;

 protected:
  // The variable `name` with its expected size (ConfigError naming this instance
  // when it is missing or of another size).
  FunctionInput input(const VariableLayout& layout, const std::string& name, int size) const;
  const robot::Model& model() const { return *robot_->model; }
  // ConfigError unless the robot has contact points.
  void requirePoints() const;
  // ConfigError unless the robot's standing configuration has nq entries.
  void requireStandingConfiguration() const;

  std::string instance_;
  Params params_;
  std::shared_ptr<const RobotResource> robot_;
  KnotFunctionPtr function_;
  double weight_ = 1.0;
};

// The factory of a task class constructed from (BuildContext, Params).
template <class T>
ComponentFactory factory() {
  return [](const BuildContext& ctx, const Params& p) { return std::make_shared<T>(ctx, p); };
}

// ---- parameters ------------------------------------------------------------------------

// A 3-vector parameter (the schema fixes the size).
Eigen::Vector3d vector3(const Params& p, const std::string& key);
// A map parameter {name: number}; every value must be finite. `check(name)` throws
// (any exception) for an unknown name; its message is appended.
std::vector<std::pair<std::string, double>> numberMap(
    const Params& p, const std::string& key, const std::function<void(const std::string&)>& check);
// Index of a joint of the robot, or a ConfigError naming `key` and listing close names.
int jointIndex(const Params& p, const std::string& key, const robot::Model& model,
               const std::string& joint);
// Index of a frame of the robot, or a ConfigError naming `key` and listing close names.
robot::FrameIndex frameIndex(const Params& p, const std::string& key, const robot::Model& model,
                             const std::string& frame);
// Runtime-parameter value check: `size` finite numbers (ConfigError naming it).
void checkRuntimeValue(const std::string& instance, const std::string& name,
                       const std::vector<double>& value, int size);

// ---- geometry --------------------------------------------------------------------------

// World positions of every contact point of every foot at the robot's standing
// configuration initial_q (of size nq: see requireStandingConfiguration), in the
// order of the feet and their points.
std::vector<Eigen::Vector3d> standingContactPoints(const RobotResource& robot);
// Rotations (9 entries each, column-major) of `frames` at initial_q.
std::vector<double> standingRotations(const RobotResource& robot,
                                      const std::vector<robot::FrameIndex>& frames);
// R = Rz(yaw) Ry(pitch) Rx(roll) (URDF convention).
Eigen::Matrix3d rotationFromRpy(double roll, double pitch, double yaw);
// omega_B = 2 G(rho) rho_dot, the body-frame angular velocity of R(rho) for |rho| = 1
// (rho = w, x, y, z): G = [-x w z -y; -y -z w x; -z y -x w] (the conjugate-product
// map vec(conj(rho) * rho_dot)). Any scalar type.
template <class T>
void bodyAngularVelocity(const T* rho, const T* rho_dot, T* omega) {
  const T &w = rho[0], &x = rho[1], &y = rho[2], &z = rho[3];
  omega[0] = 2.0 * (-x * rho_dot[0] + w * rho_dot[1] + z * rho_dot[2] - y * rho_dot[3]);
  omega[1] = 2.0 * (-y * rho_dot[0] - z * rho_dot[1] + w * rho_dot[2] + x * rho_dot[3]);
  omega[2] = 2.0 * (-z * rho_dot[0] + y * rho_dot[1] - x * rho_dot[2] + w * rho_dot[3]);
}

// ---- example configs ---------------------------------------------------------------------

// A complete small problem on lynx: robot, horizon, integrator, transcription and solver
// around `body` (variables, dynamics and costs sections).
std::string exampleConfig(const std::string& body);
// `variables:` entries of a state per contact point of lynx (4 per foot) with suffix
// `state_suffix` driven by a control with suffix `control_suffix` (single_integrator),
// e.g. ("p", "up") gives left_0_p with left_0_p' = left_0_up. Returns the variables and
// the dynamics entries.
struct ExampleVariables {
  std::string variables;
  std::string dynamics;
};
ExampleVariables examplePointVariables(const std::string& state_suffix,
                                       const std::string& control_suffix,
                                       const std::string& state_guess);
// The floating-base configuration (base, base_q, joints) of lynx as states driven by
// base_v, base_qdot and joints_velocity.
ExampleVariables exampleConfigurationVariables();

}  // namespace ocelot::walking::tasks
