#include <cmath>
#include <random>

#include "ocelot/autodiff.hpp"
#include "test_support.hpp"

using namespace ocelot;

namespace {

// A function exercising every elementary operation.
auto kFunction = [](const auto* z, const KnotContext&, auto* out) {
  using namespace ocelot::ad;
  out[0] = z[0] * sin(z[1]) + tanh(2.0 * z[2]) / (1.0 + z[0] * z[0]);
  out[1] = sech(3.0 * z[2]) * sqrt(z[3] * z[3] + 1.0) - exp(-z[1]) * log(2.0 + z[3] * z[3]);
  out[2] = pow(z[3] * z[3] + 0.5, 1.5) - cos(z[0]) * z[1] + 2.0 / (3.0 + z[2] * z[2]);
  out[3] = z[0] - 4.0;  // linear: no Hessian
};

}  // namespace

TEST(AutoDiff, JacobianAndHessianMatchFiniteDifferences) {
  const unsigned seed = 7;
  std::cout << "seed " << seed << "\n";
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0, 1);
  auto f = makeAutoDiffFunction("f", {{"a", 2}, {"b", 2}}, 4, kFunction);
  const Sparsity& J = f->jacobianSparsity();
  const Sparsity& H = f->hessianSparsity();
  KnotContext ctx;
  for (int trial = 0; trial < 5; ++trial) {
    std::vector<double> z{n(rng), n(rng), n(rng), n(rng)}, w{n(rng), n(rng), n(rng), n(rng)};
    std::vector<double> jac(J.nnz()), hes(H.nnz());
    f->jacobian(z.data(), ctx, nullptr, jac.data());
    f->hessian(z.data(), ctx, nullptr, w.data(), hes.data());
    const double h = 1e-6;
    double dense[4][4] = {};
    for (int k = 0; k < J.nnz(); ++k) dense[J.rows[k]][J.cols[k]] = jac[k];
    for (int c = 0; c < 4; ++c) {
      auto zp = z, zm = z;
      zp[c] += h;
      zm[c] -= h;
      double fp[4], fm[4];
      f->evaluate(zp.data(), ctx, nullptr, fp);
      f->evaluate(zm.data(), ctx, nullptr, fm);
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(dense[r][c], (fp[r] - fm[r]) / (2 * h), 1e-6);
    }
    // Hessian of w.f from differences of the analytic Jacobian.
    double hd[4][4] = {};
    for (int k = 0; k < H.nnz(); ++k) hd[H.rows[k]][H.cols[k]] = hd[H.cols[k]][H.rows[k]] = hes[k];
    for (int c = 0; c < 4; ++c) {
      auto zp = z, zm = z;
      zp[c] += 1e-5;
      zm[c] -= 1e-5;
      std::vector<double> jp(J.nnz()), jm(J.nnz());
      f->jacobian(zp.data(), ctx, nullptr, jp.data());
      f->jacobian(zm.data(), ctx, nullptr, jm.data());
      double g[4] = {};
      for (int k = 0; k < J.nnz(); ++k) g[J.cols[k]] += w[J.rows[k]] * (jp[k] - jm[k]) / 2e-5;
      for (int r = 0; r < 4; ++r) EXPECT_NEAR(hd[r][c], g[r], 1e-5) << r << "," << c;
    }
  }
}

TEST(AutoDiff, StructuralSparsity) {
  auto f =
      makeAutoDiffFunction("g", {{"a", 3}}, 2, [](const auto* z, const KnotContext&, auto* out) {
        out[0] = z[0] * z[1];
        out[1] = ocelot::ad::sin(z[2]) + 2.0 * z[0];
      });
  const Sparsity& J = f->jacobianSparsity();
  ASSERT_EQ(J.nnz(), 4);  // (0,0) (0,1) (1,0) (1,2)
  const Sparsity& H = f->hessianSparsity();
  ASSERT_EQ(H.nnz(), 2);  // (1,0) from z0*z1 and (2,2) from sin
  EXPECT_EQ(H.rows[0], 1);
  EXPECT_EQ(H.cols[0], 0);
  EXPECT_EQ(H.rows[1], 2);
  EXPECT_EQ(H.cols[1], 2);
}

TEST(AutoDiff, LargeInputsUseTheWideJets) {
  // 40 inputs selects the 64-wide instantiation.
  auto f = makeAutoDiffFunction("sum_sq", {{"a", 40}}, 1,
                                [](const auto* z, const KnotContext&, auto* out) {
                                  out[0] = 0.0;
                                  for (int i = 0; i < 40; ++i) out[0] += (i + 1.0) * z[i] * z[i];
                                });
  std::vector<double> z(40, 0.5), jac(f->jacobianSparsity().nnz()), hes(f->hessianSparsity().nnz());
  double w = 2.0;
  KnotContext ctx;
  f->jacobian(z.data(), ctx, nullptr, jac.data());
  f->hessian(z.data(), ctx, nullptr, &w, hes.data());
  ASSERT_EQ(jac.size(), 40u);
  ASSERT_EQ(hes.size(), 40u);  // diagonal only
  for (int i = 0; i < 40; ++i) {
    EXPECT_DOUBLE_EQ(jac[i], (i + 1.0));
    EXPECT_DOUBLE_EQ(hes[i], 2.0 * 2.0 * (i + 1.0));
  }
}

TEST(AutoDiff, TooManyInputsIsAClearError) {
  expectErrorContaining<Error>(
      [] {
        makeAutoDiffFunction("big", {{"a", 65}}, 1,
                             [](const auto* z, const KnotContext&, auto* out) { out[0] = z[0]; });
      },
      {"'big' reads 65 inputs", "at most 64"});
}
