// Exact Jacobian and Hessian of every registered integrator against central
// finite differences at seeded random points, over several mock dynamics, both
// with this file's own dense comparison (which also catches nonzeros outside
// the declared patterns) and with the core's checkIntegrator().
#include <gtest/gtest.h>

#include <functional>
#include <ostream>
#include <random>

#include "integrator_support.hpp"
#include "mock_dynamics.hpp"
#include "ocelot/derivative_check.hpp"

namespace ocelot::test {
namespace {

struct System {
  std::string name;
  std::function<std::shared_ptr<ContinuousDynamics>()> make;
};

std::vector<System> systems() {
  return {
      {"pendulum", pendulum},
      {"parametric", parametric},
      {"pendulum_blocks_3", [] { return pendulumBlocks(3); }},
      {"logistic_forced", logisticForced},
      {"chain_6x3x2", [] { return std::make_shared<ChainDynamics>(6, 3, 2); }},
      {"chain_1x0x0", [] { return std::make_shared<ChainDynamics>(1, 0, 0); }},
  };
}

void PrintTo(const System& s, std::ostream* os) {
  *os << s.name;
}

class Derivatives : public ::testing::TestWithParam<System> {};

TEST_P(Derivatives, MatchFiniteDifferencesForEveryIntegrator) {
  const System& sys = GetParam();
  const auto dyn = sys.make();
  const uint64_t seed = testSeed();
  ASSERT_FALSE(integratorNames().empty());
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE("integrator '" + name + "', dynamics '" + sys.name + "', seed " +
                 std::to_string(seed));
    auto [integ, data] = prepare(name, *dyn, accurateParams(name));
    const IntervalLayout& L = integ->intervalLayout();
    ASSERT_EQ(L.nx, dyn->layout().numStates());
    std::mt19937_64 rng(seed + std::hash<std::string>{}(name + sys.name));
    const bool adaptive = !integ->providesExactHessian();
    const double jstep = adaptive ? 1e-4 : 1e-6;
    const double jtol = fdTolerance(jstep, adaptive ? 1e-11 : 0.0);
    for (int point = 0; point < 3; ++point) {
      SCOPED_TRACE("point " + std::to_string(point));
      const std::vector<double> w = randomInterval(L, rng);
      const IntervalContext ctx = intervalContext(0.3 * point, w[L.h()]);
      const Mismatch j =
          compare(denseJacobian(*integ, *data, w, ctx), fdJacobian(*integ, *data, w, ctx, jstep));
      EXPECT_LE(j.error, jtol) << "Jacobian (" << j.row << ", " << j.col << "): analytic "
                               << j.analytic << ", finite differences " << j.numeric << ", "
                               << patternNote(integ->defectJacobianSparsity(), j.row, j.col, false);
      if (!integ->providesExactHessian()) continue;
      std::vector<double> lambda(L.nx);
      std::uniform_real_distribution<double> u(-1.0, 1.0);
      for (double& l : lambda) l = u(rng);
      const double hstep = 1e-5;
      const Mismatch h = compare(denseHessian(*integ, *data, w, ctx, lambda),
                                 fdHessian(*integ, *data, w, ctx, lambda, hstep));
      EXPECT_LE(h.error, fdTolerance(hstep, 0.0))
          << "Hessian (" << h.row << ", " << h.col << "): analytic " << h.analytic
          << ", finite differences " << h.numeric << ", "
          << patternNote(integ->defectHessianSparsity(), h.row, h.col, true);
    }
  }
}

TEST_P(Derivatives, PassTheCoreDerivativeChecker) {
  const System& sys = GetParam();
  const auto dyn = sys.make();
  const uint64_t seed = testSeed();
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE("integrator '" + name + "', dynamics '" + sys.name + "', seed " +
                 std::to_string(seed));
    auto integ = makeIntegrator(name, accurateParams(name));
    integ->setup(*dyn);
    std::mt19937_64 rng(seed);
    const std::vector<double> w0 = randomInterval(integ->intervalLayout(), rng);
    CheckOptions options;
    options.seed = seed;
    options.points = 3;
    options.sample_scale = 0.1;  // keeps h = w0.h + 0.1 N(0, 1) mostly positive
    if (!integ->providesExactHessian()) {
      options.step = 1e-4;
      options.tolerance = 1e-3;
    }
    const CheckReport report =
        checkIntegrator(*integ, name, w0, intervalContext(0.5, w0.back()), options);
    EXPECT_TRUE(report.passed) << report.summary();
    EXPECT_GT(report.functions_checked, 0);
  }
}

INSTANTIATE_TEST_SUITE_P(MockDynamics, Derivatives, ::testing::ValuesIn(systems()),
                         [](const ::testing::TestParamInfo<System>& info) {
                           return info.param.name;
                         });

// The walking problem's size, nx = 87 and nu = 78: Jacobians of every integrator
// and Hessians of the stage integrators (2 x |w| analytic Jacobians each).
void checkLarge(const System& sys) {
  const auto dyn = sys.make();
  const uint64_t seed = testSeed();
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE("integrator '" + name + "', dynamics '" + sys.name + "', seed " +
                 std::to_string(seed));
    auto [integ, data] =
        prepare(name, *dyn, name == "cvodes" ? "{rtol: 1.0e-10, atol: 1.0e-12}" : "{}");
    const IntervalLayout& L = integ->intervalLayout();
    std::mt19937_64 rng(seed);
    const std::vector<double> w = randomInterval(L, rng);
    const IntervalContext ctx = intervalContext(0.0, w[L.h()]);
    const bool adaptive = !integ->providesExactHessian();
    const double jstep = adaptive ? 1e-4 : 1e-6;
    const Mismatch j =
        compare(denseJacobian(*integ, *data, w, ctx), fdJacobian(*integ, *data, w, ctx, jstep));
    EXPECT_LE(j.error, fdTolerance(jstep, adaptive ? 1e-9 : 0.0))
        << "Jacobian (" << j.row << ", " << j.col << "): analytic " << j.analytic
        << ", finite differences " << j.numeric << ", "
        << patternNote(integ->defectJacobianSparsity(), j.row, j.col, false);
    if (adaptive) continue;
    std::vector<double> lambda(L.nx);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (double& l : lambda) l = u(rng);
    const Mismatch h = compare(denseHessian(*integ, *data, w, ctx, lambda),
                               fdHessian(*integ, *data, w, ctx, lambda, 1e-5));
    EXPECT_LE(h.error, fdTolerance(1e-5, 0.0))
        << "Hessian (" << h.row << ", " << h.col << "): analytic " << h.analytic
        << ", finite differences " << h.numeric << ", "
        << patternNote(integ->defectHessianSparsity(), h.row, h.col, true);
  }
}

TEST(DerivativesLarge, WalkingSizedSystems) {
  for (const System& sys :
       {System{"chain_87x78x2", [] { return std::make_shared<ChainDynamics>(87, 78, 2); }},
        System{"walking_like", walkingLike}})
    checkLarge(sys);
}

}  // namespace
}  // namespace ocelot::test
