// Tests specific to the `riccati_ipm` solver plugin: its refusal of NLPs
// without stage structure, option validation, elastic rows, the agreement
// with Ipopt on convex optimal-control problems, and its reports.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "solver_fixture.hpp"

namespace ocelot::test {
namespace {

class RiccatiIpm : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hasSolver("riccati_ipm")) GTEST_SKIP() << "the riccati_ipm plugin is not built";
  }
};

std::string configError(const std::string& options) {
  try {
    makeSolver("riccati_ipm", options);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST_F(RiccatiIpm, RefusesAnNlpWithoutStageStructureNamingTheCapability) {
  auto solver = makeSolver("riccati_ipm");
  EXPECT_TRUE(solver->capabilities().needs_stage_structure);
  Hs071 nlp;
  nlp.offers_stage_structure = false;
  const SolveResult r = solver->solve(nlp, nullptr);
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(r.message.find("capability: stage_structure"), std::string::npos) << r.message;
}

TEST_F(RiccatiIpm, OptionsOfTheWrongTypeOrRangeAreRefusedNamingTheKey) {
  EXPECT_NE(configError("{tol: -1}").find("tol"), std::string::npos) << configError("{tol: -1}");
  EXPECT_NE(configError("{max_iterations: 1.5}").find("max_iterations"), std::string::npos);
  EXPECT_NE(configError("{elastic_inequalities: maybe}").find("elastic_inequalities"),
            std::string::npos);
  EXPECT_NE(configError("{max_iteration: 5}").find("did you mean 'max_iterations'"),
            std::string::npos)
      << configError("{max_iteration: 5}");
  const std::string warm = configError("{warm_start: {mu_init: abc}}");
  EXPECT_NE(warm.find("mu_init"), std::string::npos) << warm;
  EXPECT_NE(warm.find("warm_start"), std::string::npos) << warm;
  EXPECT_NE(configError("{warm_start: {threads: 2}}").find("threads"), std::string::npos);
  EXPECT_NE(configError("{warm_start: [1, 2]}").find("warm_start"), std::string::npos);
  EXPECT_EQ(configError("{tol: 1e-6, warm_start: {max_iterations: 20}, threads: 1}"), "");
}

// Elastic rows: an infeasible pair of inequalities ends in a reported
// infeasibility with the softened rows named and their violation given.
TEST_F(RiccatiIpm, InfeasibleRowsAreSoftenedAndReported) {
  auto solver = makeSolver("riccati_ipm");
  InfeasibleNlp nlp;
  const SolveResult r = solver->solve(nlp, nullptr);
  std::cout << describe("infeasible", r) << "\n  " << r.message << "\n";
  EXPECT_EQ(r.status, SolveStatus::Infeasible) << r.message;
  ASSERT_FALSE(r.softened_rows.empty());
  // x0^2 + x1^2 <= 1 and x0 + x1 >= 3 cannot both hold: sqrt(2) is the most x0 + x1 can be
  // on the disc, so the rows together are violated by at least 3 - sqrt(2) - a little.
  double total = 0.0;
  for (const SoftenedRow& row : r.softened_rows) total += row.violation;
  EXPECT_GT(total, 0.5);
  EXPECT_NE(r.message.find("softened row"), std::string::npos) << r.message;
}

// With hard rows the same problem cannot be solved: the solve fails, never succeeds.
TEST_F(RiccatiIpm, InfeasibleHardRowsAreNotASuccess) {
  auto solver = makeSolver("riccati_ipm", "{elastic_inequalities: false, max_iterations: 200}");
  InfeasibleNlp nlp;
  const SolveResult r = solver->solve(nlp, nullptr);
  std::cout << describe("infeasible, hard rows", r) << "\n  " << r.message << "\n";
  EXPECT_FALSE(solveSucceeded(r.status)) << r.message;
  EXPECT_TRUE(r.softened_rows.empty());
}

TEST_F(RiccatiIpm, ReportsItsLinearAlgebra) {
  auto solver = makeSolver("riccati_ipm");
  Hs071 nlp;
  const SolveResult r = solver->solve(nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(r.status)) << r.message;
  EXPECT_GT(r.linear_solver_flops, 0.0);
  EXPECT_GE(r.linear_solver_time_s, 0.0);
  EXPECT_GE(r.eval_time_s, 0.0);
}

// On convex optimal-control problems the optimum is unique: both solvers find it.
PluginRegistry& exampleRegistry() {
  return *plugins().registry;
}

struct OcpRun {
  SolveResult result;
  std::unique_ptr<TranscribedNlp> nlp;
  ocelot::Setup setup;
};

OcpRun solveExample(const std::string& file, const std::string& solver,
                    const std::vector<std::string>& sets) {
  OcpRun run;
  Config config = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/" + file);
  config.root["solver"].remove("options");
  applyOverride(config, "solver.plugin=" + solver);
  for (const auto& s : sets) {
    if (s[0] == '+') {  // "+section=ENTRY" appends an entry to a list section
      const auto eq = s.find('=');
      config.root[s.substr(1, eq - 1)].push_back(YAML::Load(s.substr(eq + 1)));
    } else {
      applyOverride(config, s);
    }
  }
  run.setup = buildSetup(config, exampleRegistry());
  run.nlp = run.setup.transcription->transcribe(run.setup.problem);
  run.result = run.setup.solver->solve(*run.nlp, nullptr);
  return run;
}

TEST_F(RiccatiIpm, MatchesIpoptOnConvexOptimalControlProblems) {
  if (!hasSolver("ipopt")) GTEST_SKIP() << "no ipopt plugin";
  for (const char* integrator : {"trapezoidal", "euler", "rk4"}) {
    SCOPED_TRACE(integrator);
    // Active bounds on the control and an active path inequality on the speed.
    const std::vector<std::string> problem = {
        std::string("integrator.plugin=") + integrator, "horizon.intervals=40",
        "bounds={acceleration: {lower: [-5.5], upper: [5.5]}}",
        "+constraints={plugin: "
        "variable_range, name: speed_limit, variable: velocity, lower: [-10], upper: [1.45]}"};
    std::vector<std::string> sets = problem, ipopt_sets = problem;
    sets.push_back("solver.tol=1e-12");
    ipopt_sets.push_back("solver.options={tol: 1.0e-12}");
    OcpRun ric = solveExample("double_integrator.yaml", "riccati_ipm", sets);
    OcpRun ref = solveExample("double_integrator.yaml", "ipopt", ipopt_sets);
    ASSERT_TRUE(solveSucceeded(ric.result.status)) << ric.result.message;
    ASSERT_TRUE(solveSucceeded(ref.result.status)) << ref.result.message;
    ASSERT_GT(ric.result.iterations, 3) << "the bounds should make it more than one step";
    std::cout << integrator << ": riccati_ipm " << ric.result.iterations << " iterations, f "
              << ric.result.objective << "; ipopt " << ref.result.iterations << ", f "
              << ref.result.objective << "\n";
    EXPECT_NEAR(ric.result.objective, ref.result.objective, 1e-6);
    ASSERT_EQ(ric.result.solution.x.size(), ref.result.solution.x.size());
    double dx = 0.0;
    for (size_t i = 0; i < ref.result.solution.x.size(); ++i)
      dx = std::max(dx, std::abs(ric.result.solution.x[i] - ref.result.solution.x[i]));
    EXPECT_LT(dx, 1e-6);
  }
}

}  // namespace
}  // namespace ocelot::test
