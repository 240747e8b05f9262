#pragma once
// The Newton system of the interior-point method, in the reduced form left
// after the row-local slack and elastic variables are eliminated, solved by a
// stage-wise Riccati recursion over dense blocks:
//
//   [ W + D   J_D'  J_0'  J_P' ] [dw  ]   [r_w]
//   [ J_D                      ] [dl_D] = [r_D]     defects (hard)
//   [ J_0                      ] [dl_0]   [r_0]     initial state (hard)
//   [ J_P               -Gamma ] [dl_P]   [r_P]     path rows
//
// W is the Hessian of the Lagrangian, D a diagonal (bound barrier and the
// inertia regularisation), Gamma >= 0 a diagonal over the path rows (their
// slacks' barrier, elastic variables, or the equality regularisation; +inf
// drops a row). Vectors are NLP-shaped: n variables, then m rows.
//
// Each defect of interval k reads (x_k, u_k, x_{k+1}, u_{k+1}, p); its block
// E_k = d defect / d x_{k+1} must be invertible. The path rows of each knot are
// condensed into that knot's Hessian (J' Gamma^-1 J), the state is changed to
// y_k = x_{k+1} - M_k u_{k+1} with M_k = -E_k^-1 dd/du_{k+1}, which keeps the
// recursion at nx states for the implicit trapezoidal rule, and the classical
// Riccati recursion runs backward over the knots with a Cholesky factorisation
// of each stage's reduced Hessian: it fails exactly when the KKT matrix has the
// wrong inertia, which the caller fixes by raising D. When the Hessian couples
// neighbouring knots (RK4's interpolated control), the previous knot's (x, u)
// become the recursion's state instead (nx + nu states). Parameters p are
// carried as constant states. Cost: O(N (nx + nu)^3), one pass each way.
#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <Eigen/LU>
#include <algorithm>
#include <string>
#include <vector>

#include "sparse_block.hpp"
#include "stage_layout.hpp"

namespace ocelot::riccati {

struct FactorStatus {
  enum Kind { Ok, NotPositiveDefinite, SingularDefect } kind = Ok;
  int stage = -1;  // the knot (NotPositiveDefinite) or interval (SingularDefect)
  bool ok() const { return kind == Ok; }
};

class RiccatiKkt {
 public:
  explicit RiccatiKkt(const StageLayout& layout);

  // The maps of the recursion's state across each interval, from the defect
  // Jacobians in `blocks` (the layout's storage): the LU of each E_k and the
  // change of variables. Once per Jacobian; the array must stay valid and
  // unchanged until the next linearize (factorize, solve and multiply read
  // its Hessian and Jacobian blocks). Does not allocate.
  FactorStatus linearize(const double* blocks);

  // Factorises the system for the diagonal `diag` (n) and `gamma` (m, read on
  // path rows), with the Hessian blocks of the last linearize's array (which
  // may have changed since). Both arrays must stay valid until the next
  // factorize. Does not allocate.
  FactorStatus factorize(const double* diag, const double* gamma);

  // linearize then factorize.
  FactorStatus factorize(const double* blocks, const double* diag, const double* gamma) {
    const FactorStatus f = linearize(blocks);
    return f.ok() ? factorize(diag, gamma) : f;
  }

  // sol = K^-1 rhs for the factorised K (n + m each). Does not allocate.
  void solve(const double* rhs, double* sol);

  // The states' correction with the controls and parameters held, from the
  // last linearize's defect Jacobians: dx_0 = r_0 on the fixed initial states
  // (0 on the free ones), E_k dx_{k+1} = r_k - F_k dx_k; `row_rhs` (m) holds
  // r on the initial-state and defect rows; `dw` (n) gets dx (0 elsewhere).
  // One chord step of a forward simulation. Does not allocate.
  void stateCorrection(const double* row_rhs, double* dw);

  // out = K x with Gamma replaced by `gamma` (e.g. the unregularised system for
  // iterative refinement); blocks and diag of the last factorize. No allocation.
  void multiply(const double* gamma, const double* x, double* out);

  // Knot regularisation: when a knot's reduced Hessian is not positive
  // definite, delta_k I is added to it (delta_k ||u_k||^2 to the objective;
  // for knot 0's free states and parameters, to theirs), from `first` and
  // growing by 8 up to `max`; only that knot is factorised again. Off:
  // factorize reports NotPositiveDefinite instead (the caller regularises).
  void setKnotRegularization(bool on, double first, double max) {
    knot_regularization_ = on;
    first_knot_reg_ = first;
    max_knot_reg_ = max;
  }
  // A new Newton system: each knot is first tried unregularised, and a knot
  // that needs it starts from its last regularisation times `decrease`.
  void newKnotRegularization(double decrease) {
    for (size_t k = 0; k < knot_reg_.size(); ++k) {
      last_reg_[k] = knot_reg_[k] * decrease;
      knot_reg_[k] = 0.0;
    }
    last_free_reg_ = free_reg_ * decrease;
    free_reg_ = 0.0;
  }
  double maxKnotRegularization() const {
    double m = free_reg_;
    for (double r : knot_reg_) m = std::max(m, r);
    return m;
  }
  int knotRegularizations() const { return knot_reg_count_; }
  double knotRegularization(int k) const { return knot_reg_[k]; }
  double freeStateRegularization() const { return free_reg_; }

  // Floating-point operations of the last linearize and of the last factorize.
  double linearizeFlops() const { return linearize_flops_; }
  double factorFlops() const { return factor_flops_; }

 private:
  struct Stage {
    int nxi = 0;                              // recursion state size at this knot
    Eigen::MatrixXd H;                        // condensed Hessian over (x, u, p) of the knot
    Eigen::PartialPivLU<Eigen::MatrixXd> lu;  // of E_k (k < N)
    Eigen::MatrixXd M;                        // nx x nu: -E_k^-1 d defect_k / d u_{k+1}
    Eigen::MatrixXd T;                        // cross coupling: (x_k, u_k, p) from (xi_k, v_k)
    Eigen::MatrixXd A, B;                     // xi_{k+1} = A xi_k + B v_k + b_k
    Eigen::MatrixXd Q, S, R;                  // stage cost over (xi, v)
    Eigen::MatrixXd P;                        // cost-to-go Hessian at xi_k
    Eigen::MatrixXd L;                        // Cholesky factor of the reduced Hessian R^
    Eigen::MatrixXd Rhat;                     // R^ before its factorisation (regularised retry)
    Eigen::MatrixXd Y;                        // L^-1 S^
    Eigen::MatrixXd K;                        // feedback gain
    Eigen::MatrixXd PA, PB;                   // work
    Eigen::MatrixXd HxxM, HuxM;               // work of the change of variables
    Eigen::MatrixXd XT, TMP;                  // work of the sparse transposed products
    SparseBlock sA, sB, sM;                   // nonzeros of A, B and M
    SparseBlock sL, sU;                       // of the LU factors of E_k
    Eigen::VectorXd b, q, r, p, k, xi, v, t, work, lu_work;
    double flops = 0.0;
  };

  void buildStageHessian(int k);
  FactorStatus factorE(int k);
  void buildDynamics(int k);
  void buildCostAndCross(int k);
  // X = E_k^-1 X in place, skipping the zeros of each column (sparse results).
  void solveE(int k, Eigen::Ref<Eigen::MatrixXd> X);
  void linearTerms(int k, const double* rhs);

  const StageLayout& L_;
  int n_ = 0, m_ = 0;
  const double* blocks_ = nullptr;
  const double* diag_ = nullptr;
  const double* gamma_ = nullptr;
  std::vector<Stage> st_;
  Eigen::MatrixXd P0ff_;  // free part of P_0 (free initial states, parameters)
  std::vector<int> free0_, fixed0_;
  Eigen::VectorXd rhs_free_;
  // Per knot (x, u, p) solution and condensed gradient; per-knot products.
  Eigen::MatrixXd own_;   // (nz + np) x (N + 1)
  Eigen::MatrixXd grad_;  // (nz + np) x (N + 1)
  Eigen::VectorXd lambda_next_, zbuf_, zbuf2_, pbuf_;
  double factor_flops_ = 0.0, linearize_flops_ = 0.0;
  bool knot_regularization_ = false;
  double first_knot_reg_ = 1e-4, max_knot_reg_ = 1e40, free_reg_ = 0.0;
  std::vector<double> knot_reg_, last_reg_;
  double last_free_reg_ = 0.0;
  int knot_reg_count_ = 0;
  Eigen::MatrixXd P0ff_copy_;
};

}  // namespace ocelot::riccati
