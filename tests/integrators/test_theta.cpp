// The theta integrator: its one-step map on x' = -k x, its order, and its
// parameter's range. Derivatives, sparsity, stage times and allocations are
// covered with every other integrator (the fixtures iterate over the registry).
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <string>
#include <vector>

#include "integrator_support.hpp"
#include "mock_dynamics.hpp"
#include "ocelot/error.hpp"

namespace ocelot::test {
namespace {

std::shared_ptr<ContinuousDynamics> decay(double k) {
  return makeAdDynamics("decay", 1, 0, 0,
                        [k](const auto* z, const KnotContext&, auto* xd) { xd[0] = -k * z[0]; });
}

double step(const std::string& name, const std::string& params, double k, double h) {
  const auto dyn = decay(k);
  auto [integ, data] = prepare(name, *dyn, params);
  const std::vector<double> x0(1, 1.0), none;
  return solveInterval(*integ, *data, x0, none, none, none, h, intervalContext(0.0, h))[0];
}

std::string thetaParams(double theta) {
  return "{theta: " + std::to_string(theta) + "}";
}

// One step of k h = 20, the walking planner's force decay (K_f = 200, h = 0.1 s):
// x is multiplied by (1 - (1 - theta) k h) / (1 + theta k h). The trapezoidal rule
// (theta 1/2) flips the sign, -0.82; backward Euler (theta 1) decays, 1/21.
TEST(Theta, StiffDecayFactor) {
  const double k = 200.0, h = 0.1;
  const double trapezoidal = step("trapezoidal", "{}", k, h);
  EXPECT_NEAR(trapezoidal, -9.0 / 11.0, 1e-12);
  for (const double theta : {0.5, 0.75, 0.95, 1.0}) {
    SCOPED_TRACE(theta);
    const double x1 = step("theta", thetaParams(theta), k, h);
    EXPECT_NEAR(x1, (1 - (1 - theta) * k * h) / (1 + theta * k * h), 1e-12);
    if (theta == 0.5) {
      EXPECT_NEAR(x1, trapezoidal, 1e-14);
    }
  }
  EXPECT_NEAR(step("theta", thetaParams(1.0), k, h), 1.0 / 21.0, 1e-12);
}

// Local error against exp(-h): O(h^3) at theta 1/2 (second order), O(h^2) otherwise.
TEST(Theta, LocalErrorOrder) {
  for (const double theta : {0.5, 0.75, 1.0}) {
    SCOPED_TRACE(theta);
    const double h = 0.05;
    const double coarse = std::abs(step("theta", thetaParams(theta), 1.0, h) - std::exp(-h));
    const double fine = std::abs(step("theta", thetaParams(theta), 1.0, h / 2) - std::exp(-h / 2));
    const double expected = theta == 0.5 ? 3.0 : 2.0;
    std::cout << "[ integrators ] theta " << theta << ": local error " << coarse << " -> " << fine
              << ", order " << std::log2(coarse / fine) << " (expected " << expected << ")\n";
    EXPECT_NEAR(std::log2(coarse / fine), expected, 0.1);
  }
}

TEST(Theta, ParameterOutsideHalfToOneIsRefused) {
  EXPECT_THROW(makeIntegrator("theta", "{theta: 0.4}"), ConfigError);
  EXPECT_THROW(makeIntegrator("theta", "{theta: 1.5}"), ConfigError);
  EXPECT_NO_THROW(makeIntegrator("theta", "{theta: 1.0}"));
}

}  // namespace
}  // namespace ocelot::test
