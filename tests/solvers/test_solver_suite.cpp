// The shared NLP test suite: every solver class in the plugin registry (loaded
// from the build's plugin directory, never a hand-written list) against small
// problems with known optima, with its default parameters.
#include <gtest/gtest.h>

#include <cctype>
#include <cmath>
#include <iostream>
#include <stdexcept>
#include <string>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "solver_fixture.hpp"

namespace ocelot::test {
namespace {

TEST(SolverRegistry, PluginDirectoryLoadsCleanly) {
  const LoadedPlugins& p = plugins();
  for (const auto& e : p.errors) ADD_FAILURE() << e;
  EXPECT_FALSE(solverNames().empty()) << "no solver plugin in " << OCELOT_BUILD_PLUGIN_DIR;
  for (const auto& name : solverNames()) {
    const PluginClass& cls = p.registry->get(PluginKind::Solver, name);
    EXPECT_FALSE(cls.description.empty()) << name;
    EXPECT_EQ(cls.description.find('\n'), std::string::npos) << name << ": one line";
  }
}

class SolverSuite : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override { solver = makeSolver(GetParam()); }
  SolveResult solve(TestNlp& nlp, const PrimalDual* start = nullptr) {
    return solver->solve(nlp, start);
  }
  std::shared_ptr<NlpSolver> solver;
};

TEST_P(SolverSuite, Hs071) {
  Hs071 nlp;
  expectOptimum(nlp, solve(nlp));
}

TEST_P(SolverSuite, ConvexQpWithEqualityAndInequality) {
  ConvexQp nlp;
  expectOptimum(nlp, solve(nlp));
}

TEST_P(SolverSuite, RosenbrockWithBounds) {
  BoundedRosenbrock nlp;
  expectOptimum(nlp, solve(nlp));
}

TEST_P(SolverSuite, TwoSidedConstraintRows) {
  TwoSidedRows nlp;
  expectOptimum(nlp, solve(nlp));
}

TEST_P(SolverSuite, InfeasibleProblemIsReported) {
  InfeasibleNlp nlp;
  const SolveResult r = solve(nlp);
  std::cout << describe(nlp.name(), r) << "\n  " << r.message << "\n";
  EXPECT_FALSE(solveSucceeded(r.status)) << r.message;
  EXPECT_FALSE(r.message.empty());
  EXPECT_TRUE(r.status == SolveStatus::Infeasible || r.status == SolveStatus::RestorationFailed ||
              r.status == SolveStatus::Failed || r.status == SolveStatus::MaxIterations)
      << solveStatusName(r.status) << ": " << r.message;
}

TEST_P(SolverSuite, NanEvaluationIsAnEvaluationError) {
  NanObjective nlp;
  const SolveResult r = solve(nlp);
  std::cout << describe(nlp.name(), r) << "\n  " << r.message << "\n";
  EXPECT_EQ(r.status, SolveStatus::EvaluationError) << r.message;
  ASSERT_FALSE(nlp.lastError().empty());
  EXPECT_NE(r.message.find(nlp.lastError()), std::string::npos)
      << "message '" << r.message << "' lacks the NLP's error '" << nlp.lastError() << "'";
}

// An exception thrown inside an NLP callback must not unwind through the
// solver library: it ends the solve with its message.
TEST_P(SolverSuite, ThrowingEvaluationIsAnEvaluationError) {
  Hs071 nlp;
  nlp.on_objective = [](int calls) {
    if (calls == 2) throw std::runtime_error("model blew up at knot 3");
  };
  const SolveResult r = solve(nlp);
  std::cout << describe("hs071 throwing", r) << "\n  " << r.message << "\n";
  EXPECT_EQ(r.status, SolveStatus::EvaluationError) << r.message;
  EXPECT_NE(r.message.find("model blew up at knot 3"), std::string::npos) << r.message;
}

TEST_P(SolverSuite, CapabilitiesMatchBehaviour) {
  const SolverCapabilities caps = solver->capabilities();
  EXPECT_TRUE(caps.equality_constraints);
  EXPECT_TRUE(caps.inequality_constraints);
  EXPECT_TRUE(caps.variable_bounds);
  Hs071 nlp;
  const SolveResult r = solve(nlp);
  EXPECT_TRUE(solveSucceeded(r.status)) << r.message;
  if (!caps.uses_exact_hessian) {
    EXPECT_EQ(nlp.hessian_calls, 0);
  }
  if (caps.max_variables >= 0) {
    EXPECT_GE(caps.max_variables, nlp.n());
  }
}

// A perturbed HS071 (sum x^2 = 40.5) started from the optimum of the original:
// with multipliers the warm start must take fewer iterations than a cold start.
TEST_P(SolverSuite, WarmStartFromNearbyOptimum) {
  Hs071 original;
  const SolveResult base = solve(original);
  ASSERT_TRUE(solveSucceeded(base.status)) << base.message;
  Hs071 perturbed(0.5);
  const SolveResult cold = solve(perturbed);
  ASSERT_TRUE(solveSucceeded(cold.status)) << cold.message;
  PrimalDual start = base.solution;
  const bool duals = solver->capabilities().warm_start_multipliers;
  if (!duals) start = PrimalDual{base.solution.x, {}, {}, {}};
  const SolveResult warm = solve(perturbed, &start);
  std::cout << describe("hs071+0.5 cold", cold) << "\n"
            << describe(duals ? "hs071+0.5 warm (primal-dual)" : "hs071+0.5 warm (primal)", warm)
            << "\n";
  ASSERT_TRUE(solveSucceeded(warm.status)) << warm.message;
  EXPECT_NEAR(warm.objective, cold.objective, 1e-5 * std::abs(cold.objective));
  if (duals) {
    EXPECT_FALSE(base.solution.lambda.empty());
    EXPECT_LT(warm.iterations, cold.iterations);
  }
}

// The example config the plugin registers, end to end: composed by the core,
// transcribed, solved. It uses other plugins (dynamics, transcription...);
// without them the test is skipped, naming what is missing.
TEST_P(SolverSuite, RegisteredExampleConfigSolves) {
  const PluginClass& cls = plugins().registry->get(PluginKind::Solver, GetParam());
  ASSERT_FALSE(cls.example_config.empty()) << GetParam() << " registers no example config";
  Config config;
  config.root = YAML::Load(cls.example_config);
  config.file = GetParam() + " example";
  config.dir = ".";
  ocelot::Setup setup;  // qualified: gtest has a Test::Setup member
  try {
    setup = buildSetup(config, *plugins().registry);
  } catch (const ConfigError& e) {
    const std::string what = e.what();
    if (what.find("unknown") != std::string::npos && what.find("plugin") != std::string::npos)
      GTEST_SKIP() << "a plugin of the example is not built: " << what;
    FAIL() << what;
  }
  bool used = false;
  for (const auto& [plugin, instance] : setup.instances) used = used || plugin == GetParam();
  EXPECT_TRUE(used) << "the example config does not use " << GetParam();
  auto nlp = setup.transcription->transcribe(setup.problem);
  const SolveResult r = setup.solver->solve(*nlp, nullptr);
  std::cout << describe(GetParam() + " example", r) << "\n";
  EXPECT_TRUE(solveSucceeded(r.status)) << solveStatusName(r.status) << ": " << r.message;
  EXPECT_LT(nlp->maxViolation(r.solution.x.data()).value, 1e-6);
}

std::string paramName(const ::testing::TestParamInfo<std::string>& info) {
  std::string s = info.param;
  for (char& c : s)
    if (!std::isalnum(static_cast<unsigned char>(c))) c = '_';
  return s;
}

INSTANTIATE_TEST_SUITE_P(AllSolvers, SolverSuite, ::testing::ValuesIn(solverNames()), paramName);
GTEST_ALLOW_UNINSTANTIATED_PARAMETERIZED_TEST(SolverSuite);

}  // namespace
}  // namespace ocelot::test
