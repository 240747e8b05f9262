// Analytic derivatives of the CoM and of the centroidal momentum.
//
// Momentum. With H_O(s, nu) the momentum at the base origin in base coordinates and
// M_c = [mu_w; mu_p + c x mu_w] (the multiplier as a motion vector, mu = R^T lambda), the
// weighted momentum is phi = lambda^T h = M_c(s) . H_O(s, nu). For joints i, l with i an
// ancestor of l (or i = l), writing I_k for the composite inertia of subtree k, V_k for the
// body velocity, D_k = d H_O / d s_k and G_k = [S_k x*, I_k] M_c:
//   d^2 H_O / ds_i ds_l . M_c = -(S_i x M_c) . D_l - (S_i x V_i) . G_l,
//   d (CMM_O column b) / d s_i . M_c = T_b . G_i   (b base, or a joint above or at i),
//                                    = -(S_i x M_c) . (I_b S_b)   (b a joint below i),
// and the dependence of M_c on c(s) adds the products of first derivatives plus the CoM
// Hessian weighted by mu_w x H_O.f.
#include "ocelot/robot/centroidal_derivatives.hpp"

#include "impl.hpp"

namespace ocelot::robot {

using detail::DataImpl;
using detail::Force;
using detail::ModelImpl;
using detail::Motion;
using Eigen::Vector3d;

namespace {

const DataImpl& centroidalData(const Model& model, const Data& data) {
  detail::assertData(model, data);
  assert(data.impl().hasCentroidal() && "call computeCentroidal first");
  return data.impl();
}

const DataImpl& momentumData(const Model& model, const Data& data) {
  detail::assertData(model, data);
  assert(data.impl().hasMomentum() && "call computeMomentum first");
  return data.impl();
}

}  // namespace

void centerOfMassJacobian(const Model& model, const Data& data,
                          Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const ModelImpl& m = model.impl();
  const DataImpl& d = centroidalData(model, data);
  detail::checkShape("centerOfMassJacobian", jacobian.rows(), jacobian.cols(), 3, m.nq);
  jacobian.leftCols<3>().setIdentity();
  detail::quatJacobian(d.rho, d.com, jacobian.middleCols<4>(3));
  jacobian.rightCols(m.n).noalias() = d.R * d.com_jacobian;
}

void centerOfMassHessian(const Model& model, const Data& data,
                         const Eigen::Ref<const Eigen::VectorXd>& lambda,
                         Eigen::Ref<Eigen::MatrixXd> hessian) {
  const ModelImpl& m = model.impl();
  const DataImpl& d = centroidalData(model, data);
  detail::checkShape("centerOfMassHessian: lambda", lambda.size(), 1, 3, 1);
  detail::checkShape("centerOfMassHessian", hessian.rows(), hessian.cols(), m.nq, m.nq);
  const Vector3d lam = lambda;
  const Vector3d mu = d.R.transpose() * lam;
  hessian.setZero();
  detail::addQuatHessian(lam, d.com, hessian.block<4, 4>(3, 3));
  for (std::size_t k = 1; k < m.bodies.size(); ++k) {
    const Vector3d jac = d.com_jacobian.col(m.bodies[k].joint);
    detail::addRhoJointTerm(m, d, static_cast<int>(k), jac, lam, hessian);
    detail::addAncestorTerms(m, d, static_cast<int>(k), jac, mu, hessian);
  }
}

void centroidalMomentumJacobian(const Model& model, const Data& data,
                                Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const ModelImpl& m = model.impl();
  const DataImpl& d = momentumData(model, data);
  detail::checkShape("centroidalMomentumJacobian", jacobian.rows(), jacobian.cols(), 6,
                     m.nq + m.nv);
  jacobian.leftCols<3>().setZero();
  detail::quatJacobian(d.rho, d.h_lin, jacobian.block<3, 4>(0, 3));
  detail::quatJacobian(d.rho, d.h_ang, jacobian.block<3, 4>(3, 3));
  jacobian.block(0, 7, 3, m.n).noalias() = d.R * d.momentum_ds.topRows<3>();
  jacobian.block(3, 7, 3, m.n).noalias() = d.R * d.momentum_ds.bottomRows<3>();
  jacobian.block(0, m.nq, 3, m.nv).noalias() = d.R * d.cmm.topRows<3>();
  jacobian.block(3, m.nq, 3, m.nv).noalias() = d.R * d.cmm.bottomRows<3>();
}

void centroidalMomentumHessian(const Model& model, const Data& data,
                               const Eigen::Ref<const Eigen::VectorXd>& lambda,
                               Eigen::Ref<Eigen::MatrixXd> hessian) {
  const ModelImpl& m = model.impl();
  const DataImpl& d = momentumData(model, data);
  const int nq = m.nq, nv = m.nv, n = m.n;
  detail::checkShape("centroidalMomentumHessian: lambda", lambda.size(), 1, 6, 1);
  detail::checkShape("centroidalMomentumHessian", hessian.rows(), hessian.cols(), nq + nv, nq + nv);
  const Vector3d lam_p = lambda.head<3>(), lam_w = lambda.tail<3>();
  const Vector3d mu_w = d.R.transpose() * lam_w;
  const Motion Mc{mu_w, d.R.transpose() * lam_p + d.com.cross(mu_w)};
  const Force& H = d.momentum;
  hessian.setZero();

  // rho-rho, rho-s, rho-nu: h = blockdiag(R, R) h_B.
  detail::addQuatHessian(lam_p, d.h_lin, hessian.block<4, 4>(3, 3));
  detail::addQuatHessian(lam_w, d.h_ang, hessian.block<4, 4>(3, 3));
  auto rho_column = [&](const auto& col, int c) {
    Eigen::Vector4d g = Eigen::Vector4d::Zero();
    detail::addQuatGradient(d.rho, lam_p, col.template head<3>(), g);
    detail::addQuatGradient(d.rho, lam_w, col.template tail<3>(), g);
    hessian.block<4, 1>(3, c) = g;
    hessian.block<1, 4>(c, 3) = g.transpose();
  };
  for (int j = 0; j < n; ++j) rho_column(d.momentum_ds.col(j), 7 + j);
  for (int b = 0; b < nv; ++b) rho_column(d.cmm.col(b), nq + b);

  // s-s: products of first derivatives from M_c(c(s)), all pairs (symmetrised below).
  const int nb = static_cast<int>(m.bodies.size());
  for (int i = 1; i < nb; ++i) {
    const Vector3d e = Vector3d(d.com_jacobian.col(m.bodies[i].joint)).cross(mu_w);
    for (int l = 1; l < nb; ++l) hessian(m.qIndex(i), m.qIndex(l)) = e.dot(d.dmomentum[l].f);
  }
  for (int a = 7; a < nq; ++a)
    for (int b = a; b < nq; ++b) hessian(a, b) = hessian(b, a) = hessian(a, b) + hessian(b, a);

  const Vector3d com_multiplier = mu_w.cross(H.f);
  for (int k = 1; k < nb; ++k) {
    const detail::Body& body = m.bodies[k];
    const int ck = m.qIndex(k);
    const Motion& S = d.kin[k].S;
    const Vector3d jac_c = d.com_jacobian.col(body.joint);
    const Force G = detail::commutator(S, d.composite[k], Mc);
    const Motion W = detail::cross(S, Mc);

    // s-s tree terms for ancestors i of k (and i = k), plus the CoM Hessian term.
    for (int i = k; i > 0; i = m.bodies[i].parent) {
      const Motion& Si = d.kin[i].S;
      const double value = -detail::dot(detail::cross(Si, Mc), d.dmomentum[k]) -
                           detail::dot(detail::cross(Si, d.velocity[i]), G);
      const int ci = m.qIndex(i);
      hessian(ci, ck) += value;
      if (ci != ck) hessian(ck, ci) += value;
    }
    detail::addAncestorTerms(m, d, k, jac_c, com_multiplier, hessian);

    // s-nu: row ck, columns nq + b (mirrored after the loop).
    auto row = hessian.row(ck).segment(nq, nv);
    const Vector3d e = jac_c.cross(mu_w);
    row.noalias() = e.transpose() * d.cmm.topRows<3>();
    row.head<3>() += G.f.transpose();
    row.segment<3>(3) += G.n.transpose();
    for (int a = k; a > 0; a = m.bodies[a].parent)
      row(6 + m.bodies[a].joint) += detail::dot(d.kin[a].S, G);
    for (int a = k + 1; a < body.subtree_end; ++a)
      row(6 + m.bodies[a].joint) -= detail::dot(W, d.cmm_joint[a]);
  }
  hessian.block(nq, 7, nv, n) = hessian.block(7, nq, n, nv).transpose();
}

}  // namespace ocelot::robot
