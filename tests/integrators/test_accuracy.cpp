// What the defects compute: convergence order on a problem with a known
// solution, stage times, control interpolation, and cvodes' accuracy.
#include <gtest/gtest.h>

#include <cmath>

#include "integrator_support.hpp"
#include "mock_dynamics.hpp"

namespace ocelot::test {
namespace {

// Integrate logisticForced over [0, 1] with n intervals, u(t) = t at the knots;
// returns the largest error against the exact solution at t = 1.
double globalError(const std::string& name, int n, const std::string& params = "{}") {
  const auto dyn = logisticForced();
  auto [integ, data] = prepare(name, *dyn, params);
  const double T = 1.0, p = 3.0, h = T / n;
  std::vector<double> x = {0.2, 1.0};
  for (int k = 0; k < n; ++k) {
    const double t0 = k * h;
    x = solveInterval(*integ, *data, x, {t0}, {t0 + h}, {p}, h, intervalContext(t0, h, k));
  }
  double exact[2];
  logisticForcedExact(T, 0.2, 1.0, p, exact);
  return std::max(std::abs(x[0] - exact[0]), std::abs(x[1] - exact[1]));
}

struct OrderCase {
  const char* name;
  double order;
  int n;  // coarse number of intervals
};

TEST(Accuracy, ConvergenceOrder) {
  for (const OrderCase& c : {OrderCase{"euler", 1.0, 20}, OrderCase{"rk4", 4.0, 10},
                             OrderCase{"trapezoidal", 2.0, 10}}) {
    SCOPED_TRACE(c.name);
    const double coarse = globalError(c.name, c.n), fine = globalError(c.name, 2 * c.n);
    const double ratio = coarse / fine;
    std::cout << "[ integrators ] " << c.name << ": error " << coarse << " (n = " << c.n << "), "
              << fine << " (n = " << 2 * c.n << "), ratio " << ratio << " (expected "
              << std::pow(2.0, c.order) << ")\n";
    EXPECT_NEAR(std::log2(ratio), c.order, 0.15);
  }
}

TEST(Accuracy, CvodesWithinItsTolerance) {
  for (const char* method : {"bdf", "adams"})
    for (const char* solver : {"dense", "sparse"}) {
      SCOPED_TRACE(std::string(method) + ", " + solver);
      const std::string params = std::string("{rtol: 1.0e-8, atol: 1.0e-10, method: ") + method +
                                 ", linear_solver: " + solver + "}";
      const double e = globalError("cvodes", 10, params);
      std::cout << "[ integrators ] cvodes " << method << "/" << solver << ": error " << e
                << " over 10 intervals with rtol 1e-8\n";
      EXPECT_LT(e, 1e-6);
    }
  const double tight = globalError("cvodes", 10, "{rtol: 1.0e-12, atol: 1.0e-14}");
  EXPECT_LT(tight, 1e-10);
}

// x' = t: stages are evaluated at t0 + c h.
TEST(Accuracy, StageTimes) {
  const auto dyn = clock();
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE(name);
    auto [integ, data] = prepare(name, *dyn, accurateParams(name));
    const double t0 = 1.7, h = 0.3;
    const std::vector<double> w = {0.5, 0.9, h};  // x0, x1, h
    double d = 0.0;
    integ->defect(w.data(), intervalContext(t0, h), *data, &d);
    const double expected =
        name == "euler" ? 0.9 - 0.5 - h * t0 : 0.9 - 0.5 - (h * t0 + 0.5 * h * h);
    EXPECT_NEAR(d, expected, 1e-10);
  }
}

// x' = u: Euler holds u0, the others integrate the linear interpolation.
TEST(Accuracy, ControlInterpolation) {
  const auto dyn = makeAdDynamics("rate", 1, 1, 0, [](const auto* z, const KnotContext&, auto* xd) {
    xd[0] = 0.0 * z[0] + z[1];
  });
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE(name);
    auto [integ, data] = prepare(name, *dyn, accurateParams(name));
    const double h = 0.25, u0 = 2.0, u1 = -1.0;
    const std::vector<double> w = {0.5, u0, 0.9, u1, h};
    double d = 0.0;
    integ->defect(w.data(), intervalContext(0.0, h), *data, &d);
    const double expected = name == "euler" ? 0.9 - 0.5 - h * u0 : 0.9 - 0.5 - h * (u0 + u1) / 2;
    EXPECT_NEAR(d, expected, 1e-10);
  }
}

// A free final time makes h a variable: negative and zero steps are valid inputs.
TEST(Accuracy, ZeroAndNegativeSteps) {
  const auto dyn = pendulum();
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE(name);
    auto [integ, data] = prepare(name, *dyn, accurateParams(name));
    std::vector<double> w = {0.3, -0.2, 0.5, 0.4, 0.1, 0.7, 0.0};
    std::vector<double> d(2);
    integ->defect(w.data(), intervalContext(0.0, 0.0), *data, d.data());
    EXPECT_NEAR(d[0], 0.4 - 0.3, 1e-12);
    EXPECT_NEAR(d[1], 0.1 + 0.2, 1e-12);
    // Forward then backward by the same step returns to the start (to the scheme's order).
    const std::vector<double> x1 =
        solveInterval(*integ, *data, {0.3, -0.2}, {0.5}, {0.5}, {}, 0.01, intervalContext(0, 0.01));
    const std::vector<double> back =
        solveInterval(*integ, *data, x1, {0.5}, {0.5}, {}, -0.01, intervalContext(0.01, -0.01));
    EXPECT_NEAR(back[0], 0.3, 1e-3);
    EXPECT_NEAR(back[1], -0.2, 1e-3);
  }
}

}  // namespace
}  // namespace ocelot::test
