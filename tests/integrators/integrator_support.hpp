#pragma once
// Shared helpers of the integrator tests: the plugin registry loaded with the
// integrator modules of the build, dense views of the sparse derivatives,
// central finite differences and a Newton solve of one interval.
#include <Eigen/Dense>
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "ocelot/integrator.hpp"
#include "ocelot/registry.hpp"

namespace ocelot::test {

// The registry with libocelot_{euler,rk4,trapezoidal,cvodes}.so loaded from the
// build's plugin directory through the real loader.
PluginRegistry& integratorRegistry();
// Names of every integrator class in the registry.
std::vector<std::string> integratorNames();
// Build an integrator through its factory, parameters validated from YAML text.
std::shared_ptr<Integrator> makeIntegrator(const std::string& name,
                                           const std::string& params_yaml = "{}");
// An integrator set up on `dynamics` (which must outlive it) and its data.
struct Prepared {
  std::shared_ptr<Integrator> integrator;
  std::unique_ptr<IntegratorData> data;
};
Prepared prepare(const std::string& name, const ContinuousDynamics& dynamics,
                 const std::string& params_yaml = "{}");
// Parameters that make cvodes accurate enough for finite-difference checks.
std::string accurateParams(const std::string& name);

// Seed of the randomised tests: $OCELOT_TEST_SEED or a fixed default; printed.
uint64_t testSeed();

// w = [x0, u0, x1, u1, p, h]: states, controls, parameters uniform in [-1, 1] and
// h uniform in [0.05, 0.2].
std::vector<double> randomInterval(const IntervalLayout& L, std::mt19937_64& rng);
IntervalContext intervalContext(double t0, double h, int knot = 3);

Eigen::MatrixXd denseJacobian(const Integrator& integ, IntegratorData& data,
                              const std::vector<double>& w, const IntervalContext& ctx);
// Symmetric matrix from the lower-triangular pattern.
Eigen::MatrixXd denseHessian(const Integrator& integ, IntegratorData& data,
                             const std::vector<double>& w, const IntervalContext& ctx,
                             const std::vector<double>& lambda);
// Central differences of the defect.
Eigen::MatrixXd fdJacobian(const Integrator& integ, IntegratorData& data,
                           const std::vector<double>& w, const IntervalContext& ctx, double step);
// Central differences of the analytic gradient D(w)^T lambda.
Eigen::MatrixXd fdHessian(const Integrator& integ, IntegratorData& data,
                          const std::vector<double>& w, const IntervalContext& ctx,
                          const std::vector<double>& lambda, double step);
// Tolerance of a central difference with `step` whose function values carry a
// relative error `noise`: truncation O(step^2) plus rounding O(noise/step), with a
// safety factor for the size of the mocks' third derivatives.
double fdTolerance(double step, double noise);

// Worst |a - b| / max(1, |b|) and where.
struct Mismatch {
  double error = 0.0;
  int row = -1, col = -1;
  double analytic = 0.0, numeric = 0.0;
};
Mismatch compare(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric);
// "declared" or "outside the declared pattern", for failure messages; a Hessian
// pattern is looked up in its lower triangle.
std::string patternNote(const Sparsity& pattern, int row, int col, bool lower_triangle);

// Solve d(x0, u0, x1, u1, p, h) = 0 for x1 by Newton's method (from x1 = x0).
std::vector<double> solveInterval(const Integrator& integ, IntegratorData& data,
                                  const std::vector<double>& x0, const std::vector<double>& u0,
                                  const std::vector<double>& u1, const std::vector<double>& p,
                                  double h, const IntervalContext& ctx);

}  // namespace ocelot::test
