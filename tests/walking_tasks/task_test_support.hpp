#pragma once
// Shared helpers of the walking-task tests: robot resources built here from the
// URDFs (independently of the robot plugin), a registry with a test robot and a
// test surface, problem YAML with every walking variable as a stand-in state or
// control, and access to one cost function of a built problem.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/config.hpp"
#include "ocelot/derivative_check.hpp"
#include "ocelot/error.hpp"
#include "ocelot/registry.hpp"
#include "ocelot/walking/resources.hpp"
#include "ocelot/walking/variables.hpp"
#include "test_support.hpp"  // tests/core: expectErrorContaining

namespace ocelot::walking::test {

std::string lynxPath();
// $OCELOT_ICUB_URDF, else ../shared/robots/iCubGazeboV2_5/model.urdf next to the source root.
std::string icubPath();
bool haveIcub();

// Robot resources, built once: lynx in its suggested walking posture, iCub in the
// reference settings' posture; the left sole flat and along world x (lynx: both
// soles, base level), lowest contact point at z = 0, sole frames centred at x = y = 0.
std::shared_ptr<RobotResource> lynxRobot();
std::shared_ptr<RobotResource> icubRobot();
// A model with one joint outside every joint group (tests/walking_tasks/data/neck.urdf).
std::shared_ptr<RobotResource> neckRobot();

// The plugin registry (loadAll) plus the test-only classes
//   robot: test_robot {model: lynx | icub | neck}
//   resource: test_surface {height, amplitude}: h(p) = p_z - height - amplitude sin(p_x) cos(p_y)
PluginRegistry& registry();

// A YAML problem around `costs` (the text of the costs: list entries, each starting
// with "  - "): robot `model`, every walking variable of that robot declared in the
// config (positions, forces, momentum, base, base_q, joints as states driven by
// single_integrator; their controls), guesses from the standing configuration.
// `extra` is appended at the top level (e.g. a resources: section).
std::string problemYaml(const std::string& model, const std::string& costs,
                        const std::string& extra = "", int intervals = 2);
Setup build(const std::string& yaml);

// The standing knot vector of a problem built by problemYaml (the initial guess of
// knot 0), with helpers to write variables into it.
struct Knot {
  const OcpProblem* problem = nullptr;
  std::vector<double> z;
  double* var(const std::string& name);
  void set(const std::string& name, std::initializer_list<double> values);
  void set(const std::string& name, const Eigen::VectorXd& values);
};
Knot standingKnot(const Setup& s);

// The single cost term of plugin instance `owner`.
const CostTerm& costOf(const Setup& s, const std::string& owner);
// Evaluations of a cost function at the knot vector z (gathering its inputs).
struct Evaluated {
  double value = 0.0;
  std::vector<double> gradient;  // dense over the local inputs
  Eigen::MatrixXd hessian;       // dense symmetric over the local inputs (weight 1)
};
std::vector<double> localInputs(const OcpProblem& p, const KnotFunction& f,
                                const std::vector<double>& z);
Evaluated evaluate(const OcpProblem& p, const KnotFunction& f, const std::vector<double>& z,
                   double t_rel = 0.0);

// Expects a minimum of `f` at z: value and every gradient entry within the tolerances
// (add context with SCOPED_TRACE).
void expectMinimum(const OcpProblem& p, const KnotFunction& f, const std::vector<double>& z,
                   double t_rel = 0.0, double value_tol = 1e-14, double gradient_tol = 1e-12);

// The derivative checker on every function of the problem, seed printed.
void expectDerivativesPass(const Setup& s, uint64_t seed, double sample_scale = 0.05);

// Mean time of jacobian + hessian of `f` at z over repeated calls [microseconds], printed
// with `label`.
double timeJacobianHessian(const std::string& label, const OcpProblem& p, const KnotFunction& f,
                           const std::vector<double>& z);

// Expects building problemYaml(model, costs, extra) to fail with a ConfigError whose
// message contains every part.
void expectBuildError(const std::string& model, const std::string& costs,
                      std::initializer_list<std::string> parts, const std::string& extra = "");

// Replaces the first occurrence of `from` (which must occur) in `s`.
void replaceOnce(std::string& s, const std::string& from, const std::string& to);

}  // namespace ocelot::walking::test
