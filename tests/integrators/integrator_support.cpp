#include "integrator_support.hpp"

#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <limits>
#include <utility>

#include "ocelot/error.hpp"
#include "ocelot/params.hpp"

namespace ocelot::test {

PluginRegistry& integratorRegistry() {
  static PluginRegistry* registry = [] {
    auto* r = new PluginRegistry();
    for (const char* name : {"euler", "rk4", "trapezoidal", "theta"})
      r->loadLibrary(std::string(OCELOT_BUILD_PLUGIN_DIR) + "/libocelot_" + name + ".so");
#ifdef OCELOT_TEST_HAVE_CVODES
    r->loadLibrary(std::string(OCELOT_BUILD_PLUGIN_DIR) + "/libocelot_cvodes.so");
#endif
    return r;
  }();
  return *registry;
}

std::vector<std::string> integratorNames() {
  std::vector<std::string> names;
  for (const PluginClass* c : integratorRegistry().classes(PluginKind::Integrator))
    names.push_back(c->name);
  return names;
}

std::shared_ptr<Integrator> makeIntegrator(const std::string& name,
                                           const std::string& params_yaml) {
  const PluginClass& cls = integratorRegistry().get(PluginKind::Integrator, name);
  const Params params = validateParams(cls.schema, YAML::Load(params_yaml), "<test>",
                                       "integrator '" + name + "'", {"plugin"});
  BuildContext ctx;
  ctx.instance_name = name;
  return cls.integrator(ctx, params);
}

Prepared prepare(const std::string& name, const ContinuousDynamics& dynamics,
                 const std::string& params_yaml) {
  Prepared p;
  p.integrator = makeIntegrator(name, params_yaml);
  p.integrator->setup(dynamics);
  p.data = p.integrator->createData();
  return p;
}

std::string accurateParams(const std::string& name) {
  return name == "cvodes" ? "{rtol: 1.0e-12, atol: 1.0e-14, max_steps: 100000}" : "{}";
}

uint64_t testSeed() {
  static const uint64_t seed = [] {
    uint64_t s = 20261214;
    if (const char* env = std::getenv("OCELOT_TEST_SEED")) s = std::strtoull(env, nullptr, 10);
    std::cout << "[ integrators ] random seed " << s << " (set OCELOT_TEST_SEED to change)\n";
    return s;
  }();
  ::testing::Test::RecordProperty("seed", std::to_string(seed));
  return seed;
}

std::vector<double> randomInterval(const IntervalLayout& L, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> v(-1.0, 1.0), h(0.05, 0.2);
  std::vector<double> w(L.size());
  for (int i = 0; i < L.h(); ++i) w[i] = v(rng);
  w[L.h()] = h(rng);
  return w;
}

IntervalContext intervalContext(double t0, double h, int knot) {
  IntervalContext c;
  c.start.knot = knot;
  c.start.num_knots = 21;
  c.start.t = t0;
  c.start.t_rel = t0;
  c.start.horizon = 2.0;
  c.end = c.start;
  c.end.knot = knot + 1;
  c.end.t = t0 + h;
  c.end.t_rel = t0 + h;
  return c;
}

Eigen::MatrixXd denseJacobian(const Integrator& integ, IntegratorData& data,
                              const std::vector<double>& w, const IntervalContext& ctx) {
  const Sparsity& s = integ.defectJacobianSparsity();
  std::vector<double> v(s.nnz());
  integ.defectJacobian(w.data(), ctx, data, v.data());
  Eigen::MatrixXd J = Eigen::MatrixXd::Zero(integ.intervalLayout().nx, w.size());
  for (int k = 0; k < s.nnz(); ++k) J(s.rows[k], s.cols[k]) += v[k];
  return J;
}

Eigen::MatrixXd denseHessian(const Integrator& integ, IntegratorData& data,
                             const std::vector<double>& w, const IntervalContext& ctx,
                             const std::vector<double>& lambda) {
  const Sparsity& s = integ.defectHessianSparsity();
  std::vector<double> v(s.nnz());
  integ.defectHessian(w.data(), ctx, data, lambda.data(), v.data());
  const int n = static_cast<int>(w.size());
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < s.nnz(); ++k) {
    EXPECT_GE(s.rows[k], s.cols[k]) << "Hessian pattern entry " << k << " above the diagonal";
    H(s.rows[k], s.cols[k]) += v[k];
    if (s.rows[k] != s.cols[k]) H(s.cols[k], s.rows[k]) += v[k];
  }
  return H;
}

Eigen::MatrixXd fdJacobian(const Integrator& integ, IntegratorData& data,
                           const std::vector<double>& w, const IntervalContext& ctx, double step) {
  const int nx = integ.intervalLayout().nx, n = static_cast<int>(w.size());
  Eigen::MatrixXd J(nx, n);
  std::vector<double> wp = w, dp(nx), dm(nx);
  for (int c = 0; c < n; ++c) {
    wp[c] = w[c] + step;
    integ.defect(wp.data(), ctx, data, dp.data());
    wp[c] = w[c] - step;
    integ.defect(wp.data(), ctx, data, dm.data());
    wp[c] = w[c];
    for (int r = 0; r < nx; ++r) J(r, c) = (dp[r] - dm[r]) / (2.0 * step);
  }
  return J;
}

Eigen::MatrixXd fdHessian(const Integrator& integ, IntegratorData& data,
                          const std::vector<double>& w, const IntervalContext& ctx,
                          const std::vector<double>& lambda, double step) {
  const int n = static_cast<int>(w.size());
  const Eigen::Map<const Eigen::VectorXd> l(lambda.data(), lambda.size());
  Eigen::MatrixXd H(n, n);
  std::vector<double> wp = w;
  for (int c = 0; c < n; ++c) {
    wp[c] = w[c] + step;
    const Eigen::VectorXd gp = denseJacobian(integ, data, wp, ctx).transpose() * l;
    wp[c] = w[c] - step;
    const Eigen::VectorXd gm = denseJacobian(integ, data, wp, ctx).transpose() * l;
    wp[c] = w[c];
    H.col(c) = (gp - gm) / (2.0 * step);
  }
  return H;
}

double fdTolerance(double step, double noise) {
  return 1e4 * (step * step + std::max(noise, std::numeric_limits<double>::epsilon()) / step);
}

Mismatch compare(const Eigen::MatrixXd& analytic, const Eigen::MatrixXd& numeric) {
  Mismatch m;
  for (int r = 0; r < analytic.rows(); ++r)
    for (int c = 0; c < analytic.cols(); ++c) {
      const double e =
          std::abs(analytic(r, c) - numeric(r, c)) / std::max(1.0, std::abs(numeric(r, c)));
      if (e > m.error || m.row < 0) {
        m.error = e;
        m.row = r;
        m.col = c;
        m.analytic = analytic(r, c);
        m.numeric = numeric(r, c);
      }
    }
  return m;
}

std::string patternNote(const Sparsity& pattern, int row, int col, bool lower_triangle) {
  if (lower_triangle && col > row) std::swap(row, col);
  for (int k = 0; k < pattern.nnz(); ++k)
    if (pattern.rows[k] == row && pattern.cols[k] == col) return "declared";
  return "outside the declared pattern";
}

std::vector<double> solveInterval(const Integrator& integ, IntegratorData& data,
                                  const std::vector<double>& x0, const std::vector<double>& u0,
                                  const std::vector<double>& u1, const std::vector<double>& p,
                                  double h, const IntervalContext& ctx) {
  const IntervalLayout& L = integ.intervalLayout();
  std::vector<double> w(L.size());
  std::copy(x0.begin(), x0.end(), w.begin() + L.x0());
  std::copy(u0.begin(), u0.end(), w.begin() + L.u0());
  std::copy(x0.begin(), x0.end(), w.begin() + L.x1());
  std::copy(u1.begin(), u1.end(), w.begin() + L.u1());
  std::copy(p.begin(), p.end(), w.begin() + L.p());
  w[L.h()] = h;
  std::vector<double> d(L.nx);
  for (int it = 0; it < 30; ++it) {
    integ.defect(w.data(), ctx, data, d.data());
    const Eigen::Map<Eigen::VectorXd> dv(d.data(), L.nx);
    if (dv.lpNorm<Eigen::Infinity>() < 1e-14) break;
    const Eigen::MatrixXd J = denseJacobian(integ, data, w, ctx).middleCols(L.x1(), L.nx);
    const Eigen::VectorXd step = J.partialPivLu().solve(dv);
    for (int r = 0; r < L.nx; ++r) w[L.x1() + r] -= step[r];
  }
  return std::vector<double>(w.begin() + L.x1(), w.begin() + L.x1() + L.nx);
}

}  // namespace ocelot::test
