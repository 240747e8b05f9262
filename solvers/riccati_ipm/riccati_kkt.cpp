#include "riccati_kkt.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

namespace ocelot::riccati {
namespace {

using Eigen::Index;
using Eigen::Lower;
using Eigen::MatrixXd;
using Eigen::VectorXd;

// A pivot of E_k this much smaller than the largest one makes the block singular.
constexpr double kSingularPivotRatio = 1e-14;

double cube(double n) {
  return n * n * n;
}

}  // namespace

RiccatiKkt::RiccatiKkt(const StageLayout& layout) : L_(layout) {
  n_ = L_.numVariables();
  m_ = L_.numRows();
  const int nx = L_.nx, nu = L_.nu, np = L_.np, nz = L_.nz(), no = nz + np;
  const int N = L_.N;
  const bool cross = L_.cross_coupling;
  st_.resize(N + 1);
  for (int k = 0; k <= N; ++k) {
    Stage& s = st_[k];
    s.nxi = (cross && k > 0) ? nz + np : nx + np;
  }
  for (int k = 0; k <= N; ++k) {
    Stage& s = st_[k];
    const int nxi = s.nxi;
    s.H.setZero(no, no);
    s.Q.setZero(nxi, nxi);
    s.S.setZero(nu, nxi);
    s.R.setZero(nu, nu);
    s.P.setZero(nxi, nxi);
    s.L.setZero(nu, nu);
    s.Y.setZero(nu, nxi);
    s.K.setZero(nu, nxi);
    s.q.setZero(nxi);
    s.r.setZero(nu);
    s.p.setZero(nxi);
    s.k.setZero(nu);
    s.xi.setZero(nxi);
    s.v.setZero(nu);
    s.t.setZero(no);
    s.work.setZero(std::max(no, nxi + nu));
    if (cross) s.T.setZero(no, nxi + nu);
    s.HxxM.setZero(nx, nu);
    s.HuxM.setZero(nu, nu);
    s.XT.setZero(no + nu, no + nu);
    s.TMP.setZero(no + nu, no + nu);
    if (k < N) {
      const int nxi1 = st_[k + 1].nxi;
      s.lu = Eigen::PartialPivLU<MatrixXd>(nx);
      s.lu_work.setZero(nx);
      s.M.setZero(nx, nu);
      s.A.setZero(nxi1, nxi);
      s.B.setZero(nxi1, nu);
      s.b.setZero(nxi1);
      s.PA.setZero(nxi1, nxi);
      s.PB.setZero(nxi1, nu);
      s.sA.reserve(nxi1, nxi);
      s.sB.reserve(nxi1, nu);
      s.sM.reserve(nx, nu);
      s.sL.reserve(nx, nx);
      s.sU.reserve(nx, nx);
    }
  }
  for (int i = 0; i < nx; ++i) (L_.initialRowOfState(i) >= 0 ? fixed0_ : free0_).push_back(i);
  for (int i = 0; i < np; ++i) free0_.push_back(nx + i);
  P0ff_.setZero(static_cast<Index>(free0_.size()), static_cast<Index>(free0_.size()));
  P0ff_copy_ = P0ff_;
  knot_reg_.assign(N + 1, 0.0);
  last_reg_.assign(N + 1, 0.0);
  for (Stage& s : st_) s.Rhat.setZero(nu, nu);
  rhs_free_.setZero(static_cast<Index>(free0_.size()));
  own_.setZero(no, N + 1);
  grad_.setZero(no, N + 1);
  lambda_next_.setZero(nx);
  zbuf_.setZero(no);
  zbuf2_.setZero(no);
  pbuf_.setZero(std::max(np, 1));
}

// H over (x, u, p) of knot k: the Lagrangian's blocks, the diagonal and the
// path rows condensed as J' Gamma^-1 J (each row's own nonzero columns only).
void RiccatiKkt::buildStageHessian(int k) {
  const int nz = L_.nz(), np = L_.np;
  Stage& s = st_[k];
  s.H.topLeftCorner(nz, nz) = L_.hessianKnot(blocks_, k);
  if (np > 0) {
    s.H.bottomLeftCorner(np, nz) = L_.hessianParam(blocks_, k);
    s.H.topRightCorner(nz, np) = L_.hessianParam(blocks_, k).transpose();
    if (k == 0)
      s.H.bottomRightCorner(np, np) = L_.hessianParams(blocks_);
    else
      s.H.bottomRightCorner(np, np).setZero();
  }
  for (int l = 0; l < nz; ++l) s.H(l, l) += diag_[L_.variable(k, l)];
  if (k == 0)
    for (int i = 0; i < np; ++i) s.H(nz + i, nz + i) += diag_[L_.parameterVariable(i)];
  const auto J = L_.pathJacobian(blocks_, k);
  const std::vector<int>& rows = L_.pathRows(k);
  double flops = 0.0;
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const double g = gamma_[rows[r]];
    if (!(g < std::numeric_limits<double>::infinity())) continue;
    const double w = 1.0 / g;
    const std::vector<int>& cols = L_.pathRowColumns(rows[r]);
    for (int a : cols) {
      const double ja = w * J(r, a);
      for (int b : cols) s.H(b, a) += ja * J(r, b);
    }
    flops += 2.0 * cols.size() * cols.size();
  }
  s.flops += flops;
}

FactorStatus RiccatiKkt::factorE(int k) {
  const int nx = L_.nx, nz = L_.nz();
  Stage& s = st_[k];
  const auto Jd = L_.defectJacobian(blocks_, k);
  s.lu.compute(Jd.block(0, nz, nx, nx));
  const auto& U = s.lu.matrixLU();
  double dmax = 0.0, dmin = std::numeric_limits<double>::infinity();
  for (int i = 0; i < nx; ++i) {
    const double d = std::abs(U(i, i));
    dmax = std::max(dmax, d);
    dmin = std::min(dmin, d);
  }
  s.flops = 2.0 / 3.0 * cube(nx);
  if (!(dmin > kSingularPivotRatio * dmax) || !std::isfinite(dmax))
    return {FactorStatus::SingularDefect, k};
  s.sL.compressTriangle(U, true);
  s.sU.compressTriangle(U, false);
  return {};
}

void RiccatiKkt::solveE(int k, Eigen::Ref<MatrixXd> X) {
  Stage& s = st_[k];
  const MatrixXd& LU = s.lu.matrixLU();
  const int n = L_.nx;
  VectorXd& x = s.lu_work;
  double flops = 0.0;
  for (Index c = 0; c < X.cols(); ++c) {
    x.noalias() = s.lu.permutationP() * X.col(c);
    // Column-oriented substitutions over the factors' nonzeros only: a sparse
    // right-hand side stays sparse.
    for (int j = 0; j < n; ++j) {  // unit lower triangle
      const double xj = x(j);
      if (xj == 0.0) continue;
      for (int e = s.sL.begin(j); e < s.sL.end(j); ++e) x(s.sL.index(e)) -= s.sL.value(e) * xj;
      flops += 2.0 * (s.sL.end(j) - s.sL.begin(j));
    }
    for (int j = n - 1; j >= 0; --j) {  // upper triangle
      if (x(j) == 0.0) continue;
      x(j) /= LU(j, j);
      const double xj = x(j);
      for (int e = s.sU.begin(j); e < s.sU.end(j); ++e) x(s.sU.index(e)) -= s.sU.value(e) * xj;
      flops += 2.0 * (s.sU.end(j) - s.sU.begin(j)) + 1.0;
    }
    X.col(c) = x;
  }
  s.flops += flops;
}

// The maps of the recursion's state across interval k (after factorE of every
// interval, since B_k reads M_{k-1}).
void RiccatiKkt::buildDynamics(int k) {
  const int nx = L_.nx, nu = L_.nu, np = L_.np, nz = L_.nz();
  Stage& s = st_[k];
  const auto Jd = L_.defectJacobian(blocks_, k);
  if (!L_.cross_coupling) {
    // y_k = -E^-1 F y_{k-1} - E^-1 (F M_{k-1} + G) u_k - E^-1 D p + E^-1 r_k.
    s.A.topLeftCorner(nx, nx) = -Jd.block(0, 0, nx, nx);
    solveE(k, s.A.topLeftCorner(nx, nx));
    if (np > 0) {
      s.A.topRightCorner(nx, np) = -Jd.block(0, 2 * nz, nx, np);
      solveE(k, s.A.topRightCorner(nx, np));
      s.A.bottomLeftCorner(np, nx).setZero();
      s.A.bottomRightCorner(np, np).setIdentity();
    }
    auto B = s.B.topRows(nx);
    B = -Jd.block(0, nx, nx, nu);
    if (k > 0) {
      const Stage& pr = st_[k - 1];
      pr.sM.leftMultiply(Jd.block(0, 0, nx, nx), s.PB.topRows(nx), false);
      B -= s.PB.topRows(nx);
      s.flops += 2.0 * nx * pr.sM.nonzeros();
    }
    solveE(k, B);
    if (np > 0) s.B.bottomRows(np).setZero();
  } else {
    // The next knot's (x, u, p) from its recursion state (x_k, u_k, p) and u_{k+1}.
    Stage& n = st_[k + 1];
    n.T.setZero();
    n.T.block(0, 0, nx, nz) = -Jd.block(0, 0, nx, nz);
    solveE(k, n.T.block(0, 0, nx, nz));
    if (np > 0) {
      n.T.block(0, nz, nx, np) = -Jd.block(0, 2 * nz, nx, np);
      solveE(k, n.T.block(0, nz, nx, np));
    }
    n.T.block(0, nz + np, nx, nu) = s.M;
    n.T.block(nx, nz + np, nu, nu).setIdentity();
    if (np > 0) n.T.block(nz, nz, np, np).setIdentity();
  }
}

// Q, S, R over (xi, v) from the knot's H, through the change of variables.
void RiccatiKkt::buildCostAndCross(int k) {
  const int nx = L_.nx, nu = L_.nu, np = L_.np, nz = L_.nz();
  Stage& s = st_[k];
  const MatrixXd& H = s.H;
  if (!L_.cross_coupling) {
    // x = y + M u with M = M_{k-1} (zero at knot 0).
    s.Q.topLeftCorner(nx, nx) = H.topLeftCorner(nx, nx);
    s.S.leftCols(nx) = H.block(nx, 0, nu, nx);
    s.R = H.block(nx, nx, nu, nu);
    if (np > 0) {
      s.Q.topRightCorner(nx, np) = H.block(0, nz, nx, np);
      s.Q.bottomLeftCorner(np, nx) = H.block(nz, 0, np, nx);
      s.Q.bottomRightCorner(np, np) = H.block(nz, nz, np, np);
      s.S.rightCols(np) = H.block(nx, nz, nu, np);
    }
    if (k > 0) {
      // R += M' Hxu + Hux M + M' Hxx M; S_y += M' Hxx; S_p += M' Hxp.
      const SparseBlock& M = st_[k - 1].sM;
      M.leftMultiply(H.topLeftCorner(nx, nx), s.HxxM, false);  // Hxx M
      s.S.leftCols(nx) += s.HxxM.transpose();
      M.leftMultiply(H.block(nx, 0, nu, nx), s.HuxM, false);  // Hux M
      s.R += s.HuxM;
      s.R += s.HuxM.transpose();
      M.transposeMultiply(s.HxxM, s.R, true, s.XT, s.TMP);  // M' Hxx M
      if (np > 0) M.transposeMultiply(H.block(0, nz, nx, np), s.S.rightCols(np), true, s.XT, s.TMP);
      s.flops += 2.0 * M.nonzeros() * (nx + 2 * nu + np);
    }
    return;
  }
  // Cross coupling: Z = T' H T + (cross with the previous knot), split into Q, S, R.
  const int nxi = s.nxi, nzv = nxi + nu;
  if (k == 0) {
    s.T.setZero();
    s.T.block(0, 0, nx, nx).setIdentity();
    s.T.block(nx, nx + np, nu, nu).setIdentity();
    if (np > 0) s.T.block(nz, nx, np, np).setIdentity();
  }
  // Column by column: work = H T(:, c), then Z(r, c) = T(:, r)' work for r >= c.
  const MatrixXd& T = s.T;
  for (int c = 0; c < nzv; ++c) {
    s.work.head(nz + np).noalias() = H * T.col(c);
    for (int r = c; r < nzv; ++r) {
      const double v = T.col(r).dot(s.work.head(nz + np));
      const bool rq = r < nxi, cq = c < nxi;
      if (rq && cq) {
        s.Q(r, c) = v;
        s.Q(c, r) = v;
      } else if (!rq && cq) {
        s.S(r - nxi, c) = v;
      } else {
        s.R(r - nxi, c - nxi) = v;
        s.R(c - nxi, r - nxi) = v;
      }
    }
  }
  s.flops += 2.0 * (nz + np) * (nz + np) * nzv + 1.0 * (nz + np) * nzv * nzv;
  if (k > 0) {
    // o_{k-1}(x, u) = xi_k[0 : nz]; the cross term (T_xu z)' Hc xi[0 : nz].
    const auto Hc = L_.hessianCross(blocks_, k - 1);
    for (int c = 0; c < nz; ++c) {
      s.work.head(nzv).noalias() = T.topRows(nz).transpose() * Hc.col(c);
      for (int r = 0; r < nzv; ++r) {
        const double v = s.work(r);
        if (r < nxi) {
          s.Q(r, c) += v;
          s.Q(c, r) += v;
        } else {
          s.S(r - nxi, c) += v;
        }
      }
    }
    s.flops += 2.0 * nz * nz * nzv;
  }
}

FactorStatus RiccatiKkt::linearize(const double* blocks) {
  blocks_ = blocks;
  const int N = L_.N, nx = L_.nx, nu = L_.nu, nz = L_.nz();
  linearize_flops_ = 0.0;
  for (int k = 0; k < N; ++k) {
    const FactorStatus f = factorE(k);
    if (!f.ok()) return f;
    Stage& s = st_[k];
    const auto Jd = L_.defectJacobian(blocks_, k);
    s.M = -Jd.block(0, nz + nx, nx, nu);
    solveE(k, s.M);
    s.sM.compress(s.M);
  }
  for (int k = 0; k < N; ++k) buildDynamics(k);
  for (int k = 0; k < N; ++k) {
    Stage& s = st_[k];
    if (L_.cross_coupling) {
      // Case B: A, B are the columns of the next knot's own map, built at k == 0 too.
      if (k == 0) {
        s.T.setZero();
        s.T.block(0, 0, nx, nx).setIdentity();
        s.T.block(nx, nx + L_.np, nu, nu).setIdentity();
        if (L_.np > 0) s.T.block(nz, nx, L_.np, L_.np).setIdentity();
      }
      s.A = s.T.leftCols(s.nxi);
      s.B = s.T.rightCols(nu);
    }
    s.sA.compress(s.A);
    s.sB.compress(s.B);
    linearize_flops_ += s.flops;
  }
  return {};
}

FactorStatus RiccatiKkt::factorize(const double* diag, const double* gamma) {
  diag_ = diag;
  gamma_ = gamma;
  factor_flops_ = 0.0;
  const int N = L_.N, nu = L_.nu;
  for (int k = 0; k <= N; ++k) {
    st_[k].flops = 0.0;
    buildStageHessian(k);
    buildCostAndCross(k);
    factor_flops_ += st_[k].flops;
  }
  // Backward Riccati recursion.
  for (int k = N; k >= 0; --k) {
    Stage& s = st_[k];
    const int nxi = s.nxi;
    s.P = s.Q;
    s.Y = s.S;
    s.L = s.R;
    if (k < N) {
      const Stage& n = st_[k + 1];
      const double n1 = n.nxi;
      if (s.sA.dense()) {
        s.PA.noalias() = n.P * s.A;
        s.P.noalias() += s.A.transpose() * s.PA;
        factor_flops_ += 2.0 * n1 * n1 * nxi + 2.0 * n1 * nxi * nxi;
      } else {
        s.sA.leftMultiply(n.P, s.PA, false);
        s.sA.transposeMultiply(s.PA, s.P, true, s.XT, s.TMP);
        factor_flops_ += 2.0 * s.sA.nonzeros() * (n1 + nxi);
      }
      if (s.sB.dense()) {
        s.PB.noalias() = n.P * s.B;
        s.Y.noalias() += s.B.transpose() * s.PA;
        s.L.noalias() += s.B.transpose() * s.PB;
        factor_flops_ += 2.0 * n1 * n1 * nu + 2.0 * nu * n1 * nxi + 2.0 * nu * nu * n1;
      } else {
        s.sB.leftMultiply(n.P, s.PB, false);
        s.sB.transposeMultiply(s.PA, s.Y, true, s.XT, s.TMP);
        s.sB.transposeMultiply(s.PB, s.L, true, s.XT, s.TMP);
        factor_flops_ += 2.0 * s.sB.nonzeros() * (n1 + nxi + nu);
      }
    }
    // The reduced Hessian R^ must be positive definite. With knot
    // regularisation, a failed Cholesky is retried with R^ + delta_k I
    // (delta_k ||u_k||^2 added to the objective): only this knot is redone.
    double& reg = knot_reg_[k];
    if (reg > 0.0) s.L.diagonal().array() += reg;
    for (;;) {
      bool ok = true;
      s.Rhat = s.L;
      {
        Eigen::LLT<Eigen::Ref<MatrixXd>> llt(s.L);
        ok = llt.info() == Eigen::Success;
        for (int i = 0; ok && i < nu; ++i) ok = std::isfinite(s.L(i, i));
      }
      factor_flops_ += cube(nu) / 3.0;
      if (ok) break;
      if (!knot_regularization_) return {FactorStatus::NotPositiveDefinite, k};
      const double next = reg == 0.0 ? std::max(first_knot_reg_, last_reg_[k]) : 8.0 * reg;
      if (!(next <= max_knot_reg_)) return {FactorStatus::NotPositiveDefinite, k};
      s.L = s.Rhat;
      s.L.diagonal().array() += next - reg;
      reg = next;
      ++knot_reg_count_;
    }
    s.L.triangularView<Eigen::StrictlyUpper>().setZero();
    s.L.triangularView<Lower>().solveInPlace(s.Y);
    s.P.noalias() -= s.Y.transpose() * s.Y;
    s.K = s.Y;
    s.L.transpose().triangularView<Eigen::Upper>().solveInPlace(s.K);
    s.K = -s.K;
    factor_flops_ += 2.0 * nu * nu * nxi + 2.0 * nxi * nxi * nu;
  }
  // Knot 0: the free initial states and the parameters are optimised over P_0.
  const Stage& s0 = st_[0];
  const int nf = static_cast<int>(free0_.size());
  for (int a = 0; a < nf; ++a)
    for (int b = 0; b < nf; ++b) P0ff_(a, b) = s0.P(free0_[a], free0_[b]);
  if (nf > 0) {
    double& reg = free_reg_;
    if (reg > 0.0) P0ff_.diagonal().array() += reg;
    for (;;) {
      P0ff_copy_ = P0ff_;
      Eigen::LLT<Eigen::Ref<MatrixXd>> llt(P0ff_);
      factor_flops_ += cube(nf) / 3.0;
      if (llt.info() == Eigen::Success) break;
      if (!knot_regularization_) return {FactorStatus::NotPositiveDefinite, 0};
      const double next = reg == 0.0 ? std::max(first_knot_reg_, last_free_reg_) : 8.0 * reg;
      if (!(next <= max_knot_reg_)) return {FactorStatus::NotPositiveDefinite, 0};
      P0ff_ = P0ff_copy_;
      P0ff_.diagonal().array() += next - reg;
      reg = next;
      ++knot_reg_count_;
    }
  }
  return {};
}

// Condensed gradient of knot k and the offsets of the recursion.
void RiccatiKkt::linearTerms(int k, const double* rhs) {
  const int nx = L_.nx, nu = L_.nu, np = L_.np, nz = L_.nz();
  Stage& s = st_[k];
  auto g = grad_.col(k);
  for (int l = 0; l < nz; ++l) g(l) = rhs[L_.variable(k, l)];
  for (int i = 0; i < np; ++i) g(nz + i) = k == 0 ? rhs[L_.parameterVariable(i)] : 0.0;
  const auto J = L_.pathJacobian(blocks_, k);
  const std::vector<int>& rows = L_.pathRows(k);
  for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
    const double gm = gamma_[rows[r]];
    if (!(gm < std::numeric_limits<double>::infinity())) continue;
    const double w = rhs[n_ + rows[r]] / gm;
    for (int a : L_.pathRowColumns(rows[r])) g(a) += w * J(r, a);
  }
  const int N = L_.N;
  if (!L_.cross_coupling) {
    s.q.head(nx) = -g.head(nx);
    if (np > 0) s.q.tail(np) = -g.tail(np);
    s.r = -g.segment(nx, nu);
    if (k > 0) {
      // r -= M' g_x
      s.work.head(nu).setZero();
      st_[k - 1].sM.transposeMultiplyAdd(g.head(nx), s.work.head(nu));
      s.r -= s.work.head(nu);
    }
    if (k < N) {
      for (int i = 0; i < nx; ++i) s.b(i) = rhs[n_ + L_.defectRow(k, i)];
      solveE(k, s.b.head(nx));
      if (np > 0) s.b.tail(np).setZero();
    }
    return;
  }
  // o = T z + t with t = (E_{k-1}^-1 r_{k-1}, 0, 0); linear term T' (H t - g) + cross.
  s.t.setZero();
  if (k > 0) {
    for (int i = 0; i < nx; ++i) s.t(i) = rhs[n_ + L_.defectRow(k - 1, i)];
    solveE(k - 1, s.t.head(nx));
  }
  zbuf_.noalias() = s.H * s.t;
  zbuf_ -= g;
  const int nxi = s.nxi, nzv = nxi + nu;
  s.work.head(nzv).noalias() = s.T.transpose() * zbuf_;
  if (k > 0) {
    const auto Hc = L_.hessianCross(blocks_, k - 1);
    s.work.head(nz).noalias() += Hc.transpose() * s.t.head(nz);
  }
  s.q = s.work.head(nxi);
  s.r = s.work.segment(nxi, nu);
  if (k < N) s.b = s.t;
}

void RiccatiKkt::solve(const double* rhs, double* sol) {
  const int N = L_.N, nx = L_.nx, nu = L_.nu, np = L_.np, nz = L_.nz();
  for (int k = 0; k <= N; ++k) linearTerms(k, rhs);
  // Backward: the affine part of the cost-to-go.
  for (int k = N; k >= 0; --k) {
    Stage& s = st_[k];
    VectorXd& rh = s.k;  // r^, then the feedforward
    rh = s.r;
    s.p = s.q;
    if (k < N) {
      const Stage& n = st_[k + 1];
      auto w = s.work.head(n.nxi);
      w = n.p;
      w.noalias() += n.P * s.b;
      s.sA.transposeMultiplyAdd(w, s.p);
      s.sB.transposeMultiplyAdd(w, rh);
    }
    s.L.triangularView<Lower>().solveInPlace(rh);
    s.p.noalias() -= s.Y.transpose() * rh;
    s.L.transpose().triangularView<Eigen::Upper>().solveInPlace(rh);
    rh = -rh;
  }
  // Knot 0's state: fixed rows from the initial-state rows, the rest optimal.
  Stage& s0 = st_[0];
  for (int i : fixed0_) s0.xi(i) = rhs[n_ + L_.initialRowOfState(i)];
  const int nf = static_cast<int>(free0_.size());
  if (nf > 0) {
    for (int a = 0; a < nf; ++a) {
      double v = -s0.p(free0_[a]);
      for (int c : fixed0_) v -= s0.P(free0_[a], c) * s0.xi(c);
      rhs_free_(a) = v;
    }
    P0ff_.triangularView<Lower>().solveInPlace(rhs_free_);
    P0ff_.transpose().triangularView<Eigen::Upper>().solveInPlace(rhs_free_);
    for (int a = 0; a < nf; ++a) s0.xi(free0_[a]) = rhs_free_(a);
  }
  // Forward.
  for (int k = 0; k <= N; ++k) {
    Stage& s = st_[k];
    s.v = s.k;
    s.v.noalias() += s.K * s.xi;
    if (k < N) {
      Stage& n = st_[k + 1];
      n.xi = s.b;
      s.sA.multiplyAdd(s.xi, n.xi);
      s.sB.multiplyAdd(s.v, n.xi);
    }
    auto o = own_.col(k);
    if (!L_.cross_coupling) {
      o.head(nx) = s.xi.head(nx);
      if (k > 0) st_[k - 1].sM.multiplyAdd(s.v, o.head(nx));
      o.segment(nx, nu) = s.v;
      if (np > 0) o.tail(np) = st_[0].xi.tail(np);
    } else {
      o = s.t;
      o.noalias() += s.T.leftCols(s.nxi) * s.xi;
      o.noalias() += s.T.rightCols(nu) * s.v;
    }
    for (int l = 0; l < nz; ++l) sol[L_.variable(k, l)] = o(l);
  }
  for (int i = 0; i < np; ++i) sol[L_.parameterVariable(i)] = own_(nz + i, 0);

  // Path multipliers: dl_j = (J_j o_k - r_j) / gamma_j; dropped rows take r_j.
  for (int k = 0; k <= N; ++k) {
    const auto J = L_.pathJacobian(blocks_, k);
    const std::vector<int>& rows = L_.pathRows(k);
    for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
      const int j = rows[r];
      const double gm = gamma_[j];
      if (!(gm < std::numeric_limits<double>::infinity())) {
        sol[n_ + j] = rhs[n_ + j];
        continue;
      }
      double v = -rhs[n_ + j];
      for (int a : L_.pathRowColumns(j)) v += J(r, a) * own_(a, k);
      sol[n_ + j] = v / gm;
    }
  }
  // Defect multipliers, backward through the stationarity of each x_{k+1} in the
  // condensed system (the path rows are inside g and H):
  //   E_k' l_k = g_x - (H dw)_x - F_{k+1}' l_{k+1}.
  const auto HoX = [&](int k, Eigen::Ref<VectorXd> out) {
    // out = (H_c dw)_{x_k}: the knot's own block, then the cross blocks.
    out.noalias() = st_[k].H.topRows(nx) * own_.col(k);
    if (L_.cross_coupling) {
      if (k > 0)
        out.noalias() += L_.hessianCross(blocks_, k - 1).topRows(nx) * own_.col(k - 1).head(nz);
      if (k < N)
        out.noalias() +=
            L_.hessianCross(blocks_, k).leftCols(nx).transpose() * own_.col(k + 1).head(nz);
    }
  };
  for (int k = N - 1; k >= 0; --k) {
    auto rhs_x = zbuf_.head(nx);
    HoX(k + 1, zbuf2_.head(nx));
    rhs_x = grad_.col(k + 1).head(nx) - zbuf2_.head(nx);
    if (k + 1 < N)
      rhs_x.noalias() -= L_.defectJacobian(blocks_, k + 1).leftCols(nx).transpose() * lambda_next_;
    lambda_next_.noalias() = st_[k].lu.transpose().solve(rhs_x);
    for (int i = 0; i < nx; ++i) sol[n_ + L_.defectRow(k, i)] = lambda_next_(i);
  }
  // Initial-state multipliers from the stationarity of x_0.
  if (!fixed0_.empty()) {
    auto r0 = zbuf_.head(nx);
    HoX(0, zbuf2_.head(nx));
    r0 = grad_.col(0).head(nx) - zbuf2_.head(nx);
    if (N > 0) {
      for (int i = 0; i < nx; ++i) lambda_next_(i) = sol[n_ + L_.defectRow(0, i)];
      r0.noalias() -= L_.defectJacobian(blocks_, 0).leftCols(nx).transpose() * lambda_next_;
    }
    for (int i : fixed0_) sol[n_ + L_.initialRowOfState(i)] = r0(i);
  }
}

void RiccatiKkt::stateCorrection(const double* row_rhs, double* dw) {
  const int N = L_.N, nx = L_.nx;
  std::fill(dw, dw + n_, 0.0);
  auto dx = zbuf_.head(nx);
  dx.setZero();
  for (int i : fixed0_) dx(i) = row_rhs[L_.initialRowOfState(i)];
  for (int i = 0; i < nx; ++i) dw[L_.variable(0, i)] = dx(i);
  for (int k = 0; k < N; ++k) {
    const auto Jd = L_.defectJacobian(blocks_, k);
    auto next = zbuf2_.head(nx);
    for (int i = 0; i < nx; ++i) next(i) = row_rhs[L_.defectRow(k, i)];
    next.noalias() -= Jd.leftCols(nx) * dx;
    solveE(k, next);
    dx = next;
    for (int i = 0; i < nx; ++i) dw[L_.variable(k + 1, i)] = dx(i);
  }
}

void RiccatiKkt::multiply(const double* gamma, const double* x, double* out) {
  const int N = L_.N, nx = L_.nx, np = L_.np, nz = L_.nz();
  std::fill(out, out + n_ + m_, 0.0);
  // Gather z_k (and p) of x into own_.
  for (int k = 0; k <= N; ++k) {
    for (int l = 0; l < nz; ++l) own_(l, k) = x[L_.variable(k, l)];
    for (int i = 0; i < np; ++i) own_(nz + i, k) = x[L_.parameterVariable(i)];
  }
  auto pvec = own_.col(0).tail(np);
  for (int k = 0; k <= N; ++k) {
    auto z = own_.col(k).head(nz);
    zbuf_.head(nz).noalias() = L_.hessianKnot(blocks_, k) * z;
    if (np > 0) {
      zbuf_.head(nz).noalias() += L_.hessianParam(blocks_, k).transpose() * pvec;
      pbuf_.head(np).noalias() = L_.hessianParam(blocks_, k) * z;
      for (int i = 0; i < np; ++i) out[L_.parameterVariable(i)] += pbuf_(i);
    }
    if (L_.cross_coupling) {
      if (k > 0)
        zbuf_.head(nz).noalias() += L_.hessianCross(blocks_, k - 1) * own_.col(k - 1).head(nz);
      if (k < N)
        zbuf_.head(nz).noalias() +=
            L_.hessianCross(blocks_, k).transpose() * own_.col(k + 1).head(nz);
    }
    for (int l = 0; l < nz; ++l) out[L_.variable(k, l)] += zbuf_(l);
  }
  if (np > 0) {
    pbuf_.head(np).noalias() = L_.hessianParams(blocks_) * pvec;
    for (int i = 0; i < np; ++i) out[L_.parameterVariable(i)] += pbuf_(i);
  }
  for (int v = 0; v < n_; ++v) out[v] += diag_[v] * x[v];
  // The knots' regularisation: delta_k ||u_k||^2, and on the free initial states and parameters.
  for (int k = 0; k <= N; ++k)
    if (knot_reg_[k] > 0.0)
      for (int l = nx; l < nz; ++l) out[L_.variable(k, l)] += knot_reg_[k] * x[L_.variable(k, l)];
  if (free_reg_ > 0.0)
    for (int f : free0_) {
      const int var = f < nx ? L_.variable(0, f) : L_.parameterVariable(f - nx);
      out[var] += free_reg_ * x[var];
    }
  // Defects.
  for (int k = 0; k < N; ++k) {
    const auto Jd = L_.defectJacobian(blocks_, k);
    for (int i = 0; i < nx; ++i) lambda_next_(i) = x[n_ + L_.defectRow(k, i)];
    zbuf_.head(nz).noalias() = Jd.leftCols(nz).transpose() * lambda_next_;
    zbuf2_.head(nz).noalias() = Jd.middleCols(nz, nz).transpose() * lambda_next_;
    for (int l = 0; l < nz; ++l) {
      out[L_.variable(k, l)] += zbuf_(l);
      out[L_.variable(k + 1, l)] += zbuf2_(l);
    }
    if (np > 0) {
      pbuf_.head(np).noalias() = Jd.rightCols(np).transpose() * lambda_next_;
      for (int i = 0; i < np; ++i) out[L_.parameterVariable(i)] += pbuf_(i);
    }
    lambda_next_.noalias() = Jd.leftCols(nz) * own_.col(k).head(nz);
    lambda_next_.noalias() += Jd.middleCols(nz, nz) * own_.col(k + 1).head(nz);
    if (np > 0) lambda_next_.noalias() += Jd.rightCols(np) * pvec;
    for (int i = 0; i < nx; ++i) out[n_ + L_.defectRow(k, i)] += lambda_next_(i);
  }
  // Path rows.
  for (int k = 0; k <= N; ++k) {
    const auto J = L_.pathJacobian(blocks_, k);
    const std::vector<int>& rows = L_.pathRows(k);
    for (int r = 0; r < static_cast<int>(rows.size()); ++r) {
      const int j = rows[r];
      const double lj = x[n_ + j];
      if (!(gamma[j] < std::numeric_limits<double>::infinity())) {
        out[n_ + j] = lj;
        continue;
      }
      double row = -gamma[j] * lj;
      for (int a : L_.pathRowColumns(j)) {
        const double v = J(r, a);
        row += v * own_(a, k);
        const int var = a < nz ? L_.variable(k, a) : L_.parameterVariable(a - nz);
        out[var] += v * lj;
      }
      out[n_ + j] += row;
    }
  }
  // Initial-state rows.
  for (int i : fixed0_) {
    const int j = L_.initialRowOfState(i), var = L_.variable(0, i);
    out[n_ + j] += x[var];
    out[var] += x[n_ + j];
  }
}

}  // namespace ocelot::riccati
