#pragma once
// Internal declarations of the walking_contacts plugin library.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/component.hpp"
#include "ocelot/function.hpp"
#include "ocelot/params.hpp"
#include "ocelot/walking/resources.hpp"

namespace ocelot::walking::contacts {

// One contact point of the robot resource, with the names of its variables.
struct PointRef {
  std::string foot;                                              // foot name ("left")
  int index = 0;                                                 // point index within the foot
  std::string label;                                             // "left_0", used in output names
  std::string force, position, force_control, velocity_control;  // variable names
};

// Every contact point of every foot, in the order of robot.feet and foot.points.
std::vector<PointRef> contactPoints(const RobotResource& robot);

// The robot resource of a walking plugin (ConfigError naming the instance if absent).
std::shared_ptr<const RobotResource> robotOf(const BuildContext& ctx);

// World positions of all contact points (order of contactPoints) and the CoM at
// robot.initial_q, by forward kinematics with a Data of its own. Errors of the
// model (bad frame, wrong size of initial_q) become ConfigErrors naming `requester`.
struct InitialKinematics {
  std::vector<Eigen::Vector3d> points;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
};
InitialKinematics initialKinematics(const RobotResource& robot, const std::string& requester);

// Wraps a function so that createData() also evaluates it once (values,
// Jacobian, Hessian) at z0: the automatic-differentiation adapter sizes its
// per-thread scratch on its first call, and this moves that one-time
// allocation into createData(), so that evaluations never allocate.
KnotFunctionPtr prewarmed(KnotFunctionPtr f, std::vector<double> z0);

std::shared_ptr<ProblemComponent> makeContactPoints(const BuildContext& ctx, const Params& p);
std::shared_ptr<ProblemComponent> makeCentroidalMomentum(const BuildContext& ctx, const Params& p);

}  // namespace ocelot::walking::contacts
