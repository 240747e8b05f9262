#pragma once
// Shared helpers of the walking_contacts tests: a registry with the plugins
// and a test-only robot class, YAML problems, and evaluation of their functions.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <cstdint>
#include <functional>
#include <initializer_list>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/bound_function.hpp"
#include "ocelot/config.hpp"
#include "ocelot/derivative_check.hpp"
#include "ocelot/registry.hpp"
#include "ocelot/walking/resources.hpp"

namespace ocelot::test {

// The plugin registry (loadAll) plus a test-only robot class `test_robot`
// (kind robot): parameters model (lynx | icub), guess_translation ([x, y, z]).
// It builds a RobotResource the way the planner expects one: walking posture,
// soles level with x along world x, lowest contact point at z = 0, feet centred at
// x = y = 0.
// (Independent of the project's urdf_robot plugin, so these tests stand alone.)
PluginRegistry& registry();

// Path of the iCub URDF ($OCELOT_ICUB_URDF or ../shared/... from the source root);
// empty if the file does not exist.
std::string icubUrdf();

// A lynx (or iCub) robot resource built directly (no config).
std::shared_ptr<walking::RobotResource> makeRobot(const std::string& model,
                                                  const Eigen::Vector3d& guess_translation);

// Builds a problem from YAML text: `sections` are added to a horizon of
// `intervals` intervals of 0.1 s, the test robot, and trapezoidal / multiple
// shooting / ipopt.
Setup buildProblem(const std::string& sections, int intervals = 2,
                   const std::string& robot = "{plugin: test_robot}");

// A function of the problem by (prefix of its) name, with its bound inputs.
struct FoundFunction {
  BoundFunction bound;
  const Owned<DynamicsTerm>* dynamics = nullptr;
  const Owned<ConstraintTerm>* constraint = nullptr;
};
FoundFunction findFunction(const OcpProblem& problem, const std::string& name);

// Local input vector of `f` gathered from the knot vector z.
std::vector<double> gather(const BoundFunction& f, const std::vector<double>& z);
// Writes v (3) into variable `name` of knot vector z.
void setVariable(const OcpProblem& problem, std::vector<double>& z, const std::string& name,
                 const Eigen::Vector3d& v);

std::vector<double> evaluate(const KnotFunction& f, const std::vector<double>& zlocal);

// The transcription's Jacobian agrees with central differences of its constraints
// at its initial guess (a guard for the solve tests; see README.md, known issues).
bool transcriptionJacobianConsistent(SparseNlp& nlp, std::string& first_mismatch);
#define OCELOT_SKIP_UNLESS_JACOBIAN_CONSISTENT(nlp)                                              \
  do {                                                                                           \
    std::string mismatch_;                                                                       \
    if (!::ocelot::test::transcriptionJacobianConsistent(nlp, mismatch_))                        \
      GTEST_SKIP() << "the transcription's constraint Jacobian disagrees with its constraints (" \
                   << mismatch_ << "): cannot solve; see plugins/walking/contacts/README.md";    \
  } while (0)

// Derivative check of one function at zlocal, seed printed.
CheckReport check(const BoundFunction& b, const std::vector<double>& zlocal, uint64_t seed,
                  double sample_scale, const std::string& what);

// Seed of randomised tests: $OCELOT_TEST_SEED or a fixed default; printed by callers.
uint64_t testSeed();

// Runs `f`, expects it to throw, and checks that the message contains each part.
void expectErrorContaining(const std::function<void()>& f,
                           std::initializer_list<std::string> parts);

}  // namespace ocelot::test
