// Tests specific to the `nlopt` solver plugin: both algorithms on the
// constrained problems, the declared size limit, interruption.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "alloc_counter.hpp"
#include "solver_fixture.hpp"

namespace ocelot::test {
namespace {

class NloptAlgorithms : public ::testing::TestWithParam<std::string> {
 protected:
  void SetUp() override {
    if (!hasSolver("nlopt")) GTEST_SKIP() << "the nlopt plugin is not built";
    solver = makeSolver("nlopt", GetParam());
  }
  std::shared_ptr<NlpSolver> solver;
};

TEST_P(NloptAlgorithms, Hs071) {
  Hs071 nlp;
  expectOptimum(nlp, solver->solve(nlp, nullptr));
}

TEST_P(NloptAlgorithms, ConvexQp) {
  ConvexQp nlp;
  expectOptimum(nlp, solver->solve(nlp, nullptr));
}

TEST_P(NloptAlgorithms, TwoSidedRows) {
  TwoSidedRows nlp;
  expectOptimum(nlp, solver->solve(nlp, nullptr));
}

TEST_P(NloptAlgorithms, RosenbrockWithBounds) {
  BoundedRosenbrock nlp;
  expectOptimum(nlp, solver->solve(nlp, nullptr));
}

TEST_P(NloptAlgorithms, InfeasibleIsReported) {
  InfeasibleNlp nlp;
  const SolveResult r = solver->solve(nlp, nullptr);
  std::cout << describe("infeasible", r) << "\n  " << r.message << "\n";
  EXPECT_EQ(r.status, SolveStatus::Infeasible) << r.message;
}

TEST_P(NloptAlgorithms, RequestStopInterrupts) {
  BoundedRosenbrock nlp;
  nlp.on_objective = [&](int calls) {
    if (calls == 2) solver->requestStop();
  };
  const SolveResult r = solver->solve(nlp, nullptr);
  EXPECT_EQ(r.status, SolveStatus::Interrupted) << r.message;
  EXPECT_LE(r.iterations, 3);
}

TEST_P(NloptAlgorithms, ReportsNoMultipliersAndIgnoresHessian) {
  Hs071 nlp;
  const SolveResult r = solver->solve(nlp, nullptr);
  EXPECT_TRUE(r.solution.lambda.empty());
  EXPECT_EQ(nlp.hessian_calls, 0);
  // iterations count objective evaluations
  EXPECT_EQ(r.iterations, nlp.objective_calls);
}

std::string algorithmName(const ::testing::TestParamInfo<std::string>& info) {
  static const char* const names[] = {"slsqp", "auglag_lbfgs", "auglag_slsqp"};
  return names[info.index];
}

// Between the second and the last objective evaluation (NLopt allocates its
// work space at the start) the plugin's callbacks allocate nothing.
TEST_P(NloptAlgorithms, CallbacksDoNotAllocate) {
  Hs071 nlp;
  long second = -1, last = -1;
  nlp.on_objective = [&](int calls) {
    const long now = allocationCount();
    if (calls == 2) second = now;
    last = now;
  };
  const SolveResult r = solver->solve(nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(r.status)) << r.message;
  ASSERT_GT(nlp.objective_calls, 2);
  EXPECT_EQ(last, second) << "allocations between objective evaluations 2 and "
                          << nlp.objective_calls;
}

INSTANTIATE_TEST_SUITE_P(Nlopt, NloptAlgorithms,
                         ::testing::Values("{algorithm: slsqp}",
                                           "{algorithm: auglag, local_algorithm: lbfgs}",
                                           "{algorithm: auglag, local_algorithm: slsqp}"),
                         algorithmName);

class NloptLimits : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hasSolver("nlopt")) GTEST_SKIP() << "the nlopt plugin is not built";
  }
};

TEST_F(NloptLimits, DeclaresMaxVariablesAndRefusesLargerProblems) {
  auto solver = makeSolver("nlopt");
  const SolverCapabilities caps = solver->capabilities();
  EXPECT_EQ(caps.max_variables, 2000);
  EXPECT_FALSE(caps.uses_exact_hessian);
  EXPECT_FALSE(caps.warm_start_multipliers);
  LargeSum big(caps.max_variables + 1);
  const SolveResult r = solver->solve(big, nullptr);
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(r.message.find("dense"), std::string::npos) << r.message;
  EXPECT_EQ(big.objective_calls, 0);
  EXPECT_EQ(makeSolver("nlopt", "{max_variables: 50}")->capabilities().max_variables, 50);
}

TEST_F(NloptLimits, SolvesAtTheLimitScale) {
  auto solver = makeSolver("nlopt", "{max_variables: 200}");
  LargeSum nlp(200);
  const SolveResult r = solver->solve(nlp, nullptr);
  std::cout << describe("large_sum n=200", r) << "\n";
  EXPECT_TRUE(solveSucceeded(r.status)) << r.message;
  EXPECT_NEAR(r.objective, nlp.f_star, 1e-6);
}

}  // namespace
}  // namespace ocelot::test
