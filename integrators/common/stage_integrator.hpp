#pragma once
// One engine for every one-step scheme whose stages are explicit in w:
//
//   d(w) = x1 - x0 - h sum_j b_j k_j,       k_j = f(y_j, t0 + c_j h),
//   y_j  = [xb_j + h sum_{l<j} a_jl k_l,  (1 - c_j) u0 + c_j u1,  p],
//
// with the stage base xb_j either x0 or x1. Explicit Runge-Kutta methods use
// xb = x0 (Euler: one stage at c = 0, so u0 is held; RK4: the classic tableau with
// the control linearly interpolated); the implicit trapezoidal rule is the two
// stages y_1 = z0 and y_2 = z1 with b = (1/2, 1/2) and no coupling.
//
// Derivatives are exact and sparse. With Y_j = dy_j/dw (stage inputs are affine
// in w and in the products h k_l) and K_j = f_z(y_j) Y_j:
//   Jacobian  D = E_x1 - E_x0 - sum_j b_j (h K_j + k_j e_h^T),
//   Hessian   sum_j Y_j^T (mu_j . f''(y_j)) Y_j + e_h r^T + r e_h^T,
// where the second-order adjoint runs backward: sigma_j = -b_j lambda +
// sum_{i>j} a_ij f_x(y_i)^T mu_i, mu_j = h sigma_j, and r = sum_j K_j^T sigma_j
// is the contribution of the bilinear products h k_j.
//
// Every pattern is fixed in setup() from boolean products of f's patterns; the
// evaluation calls only touch the workspaces allocated in createData().
//
// The dynamics interface has no df/dt: derivatives w.r.t. h treat the stage times
// t0 + c_j h as constants (exact for autonomous f).
#include <memory>
#include <string>
#include <vector>

#include "dynamics_view.hpp"
#include "ocelot/integrator.hpp"
#include "sparse.hpp"

namespace ocelot::integrators {

struct StageScheme {
  std::string name;                    // plugin name, for messages
  std::vector<double> c;               // stage time fractions (and control interpolation)
  std::vector<bool> from_x1;           // stage state base: x1 instead of x0
  std::vector<std::vector<double>> a;  // a[j][l] for l < j (missing entries are zero)
  std::vector<double> b;               // weights

  int stages() const { return static_cast<int>(c.size()); }
  double coupling(int j, int l) const;
  // Throws ocelot::Error when the sizes disagree or a[j][l] is given for l >= j.
  void validate() const;
};

// The theta method, d = x1 - x0 - h ((1 - theta) f(z0) + theta f(z1)): two
// uncoupled stages at the knots (theta 1/2 is the trapezoidal rule).
StageScheme thetaScheme(std::string name, double theta);

class StageIntegrator final : public Integrator {
 public:
  explicit StageIntegrator(StageScheme scheme);

  void setup(const ContinuousDynamics& dynamics) override;
  bool providesExactHessian() const override { return true; }
  const Sparsity& defectJacobianSparsity() const override { return jac_sparsity_; }
  const Sparsity& defectHessianSparsity() const override { return hes_sparsity_; }

  std::unique_ptr<IntegratorData> createData() const override;
  void defect(const double* w, const IntervalContext& ctx, IntegratorData& data,
              double* d) const override;
  void defectJacobian(const double* w, const IntervalContext& ctx, IntegratorData& data,
                      double* values) const override;
  void defectHessian(const double* w, const IntervalContext& ctx, IntegratorData& data,
                     const double* weights, double* values) const override;

  const StageScheme& scheme() const { return scheme_; }

 private:
  class Data;
  // Fixed patterns of one stage.
  struct Stage {
    SparsePattern y;         // dy/dw: nz x nw
    std::vector<double> y0;  // its constant part (identities, control interpolation, p)
    std::vector<int> y_h;    // storage index of (x row r, h) in y, or -1
    struct Coupling {
      int from = 0;             // earlier stage l
      double a = 0.0;           // a_jl
      std::vector<int> k_to_y;  // storage index in y of each entry of K_l
    };
    std::vector<Coupling> couplings;
    SparsePattern k;          // K = f_z Y: nx x nw
    std::vector<int> k_to_d;  // storage index in D of each entry of K
    SparsePattern yt;         // Y^T (nw x nz) with the storage index in y of each entry
    std::vector<int> yt_src;
    SparsePattern t;            // T = (mu . f'') Y: nz x nw
    SparsePattern r;            // lower(Y^T T)
    std::vector<int> r_to_hes;  // storage index in the defect Hessian of each entry of r
  };

  void checkSetup(const char* call) const;
  Data& dataOf(IntegratorData& data) const;
  // Stage inputs, values and (with derivatives) f_z, Y and K of every stage.
  void forward(const double* w, const IntervalContext& ctx, Data& data, bool derivatives) const;

  StageScheme scheme_;
  DynamicsView view_;
  bool ready_ = false;
  std::vector<Stage> stages_;
  SparsePattern d_;            // defect Jacobian pattern
  std::vector<double> d0_;     // its constant part (E_x1 - E_x0)
  std::vector<int> d_h_;       // storage index of (r, h) in D
  SparsePattern hes_;          // defect Hessian pattern (lower triangle)
  std::vector<int> hes_hrow_;  // storage index of (h, col) in hes_, -1 when absent
  Sparsity jac_sparsity_, hes_sparsity_;
};

}  // namespace ocelot::integrators
