// Stage 2 (composite inertias, CoM, CMM) and stage 3 (momentum), with their values.
//
// Everything is computed in base coordinates at the base origin O, where a composite inertia
// is a plain sum over its subtree; the world quantities are blockdiag(R, R) times those.
#include "ocelot/robot/centroidal.hpp"

#include "impl.hpp"

namespace ocelot::robot {

using detail::DataImpl;
using detail::Force;
using detail::Inertia;
using detail::ModelImpl;
using detail::Motion;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

/// Column [f; n - c x f] of the momentum at the CoM for a momentum F at O.
template <class Col>
void shiftToCom(const Force& F, const Vector3d& c, Col&& col) {
  col.template head<3>() = F.f;
  col.template tail<3>() = F.n - c.cross(F.f);
}

}  // namespace

void computeCentroidal(const Model& model, Data& data) {
  detail::assertData(model, data);
  const ModelImpl& m = model.impl();
  DataImpl& d = data.impl();
  assert(d.hasKinematics() && "call computeKinematics before computeCentroidal");
  const int nb = static_cast<int>(m.bodies.size());
  for (int k = 0; k < nb; ++k) {
    const detail::Body& b = m.bodies[k];
    const detail::BodyKinematics& kin = d.kin[k];
    const Vector3d c = kin.R * b.com + kin.t;
    Inertia& in = d.inertia[k];
    in.m = b.mass;
    in.h = b.mass * c;
    in.I = kin.R * b.inertia * kin.R.transpose() +
           b.mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
    d.composite[k] = in;
  }
  for (int k = nb - 1; k > 0; --k) d.composite[m.bodies[k].parent] += d.composite[k];
  const Inertia& total = d.composite[0];
  d.com = total.h / total.m;
  for (int k = 1; k < nb; ++k) {
    const Motion& S = d.kin[k].S;
    const Inertia& sub = d.composite[k];
    d.com_jacobian.col(m.bodies[k].joint) = (sub.m * S.v + S.w.cross(sub.h)) / total.m;
    d.cmm_joint[k] = sub * S;
    shiftToCom(d.cmm_joint[k], d.com, d.cmm.col(6 + m.bodies[k].joint));
  }
  for (int b = 0; b < 6; ++b) {  // base columns: v_B (translation), omega_B (rotation about O)
    Motion T;
    (b < 3 ? T.v : T.w)[b % 3] = 1.0;
    shiftToCom(total * T, d.com, d.cmm.col(b));
  }
  d.centroidal_of = d.kinematics_id;
}

void computeMomentum(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& nu) {
  detail::assertData(model, data);
  const ModelImpl& m = model.impl();
  DataImpl& d = data.impl();
  assert(d.hasCentroidal() && "call computeCentroidal before computeMomentum");
  detail::checkShape("computeMomentum: nu", nu.size(), 1, m.nv, 1);
  detail::checkFinite("nu", nu, m, 6);
  const int nb = static_cast<int>(m.bodies.size());
  d.velocity[0].v = nu.head<3>();
  d.velocity[0].w = nu.segment<3>(3);
  for (int k = 1; k < nb; ++k)
    d.velocity[k] = d.velocity[m.bodies[k].parent] + d.kin[k].S * nu[6 + m.bodies[k].joint];
  for (int k = 0; k < nb; ++k) d.subtree_momentum[k] = d.inertia[k] * d.velocity[k];
  for (int k = nb - 1; k > 0; --k)
    d.subtree_momentum[m.bodies[k].parent] =
        d.subtree_momentum[m.bodies[k].parent] + d.subtree_momentum[k];
  const Force& H = d.subtree_momentum[0];
  d.momentum = H;
  d.h_lin = H.f;
  d.h_ang = H.n - d.com.cross(H.f);
  // d H_O / d s_k = S_k x* H_sub,k - I_k^C (S_k x V_k): moving joint k carries its subtree
  // (inertias and relative velocities) rigidly, while V_k itself does not change.
  for (int k = 1; k < nb; ++k) {
    const Motion& S = d.kin[k].S;
    Force& D = d.dmomentum[k];
    D = detail::crossForce(S, d.subtree_momentum[k]) -
        d.composite[k] * detail::cross(S, d.velocity[k]);
    const int j = m.bodies[k].joint;
    const Vector3d dc = d.com_jacobian.col(j);
    d.momentum_ds.col(j).head<3>() = D.f;
    d.momentum_ds.col(j).tail<3>() = D.n - dc.cross(H.f) - d.com.cross(D.f);
  }
  d.momentum_of = d.kinematics_id;
}

Vector3d centerOfMass(const Model& model, const Data& data) {
  detail::assertData(model, data);
  const DataImpl& d = data.impl();
  assert(d.hasCentroidal() && "call computeCentroidal first");
  return d.p_base + d.R * d.com;
}

void centroidalMomentumMatrix(const Model& model, const Data& data,
                              Eigen::Ref<Eigen::MatrixXd> cmm) {
  detail::assertData(model, data);
  const DataImpl& d = data.impl();
  assert(d.hasCentroidal() && "call computeCentroidal first");
  detail::checkShape("centroidalMomentumMatrix", cmm.rows(), cmm.cols(), 6, model.nv());
  cmm.topRows<3>().noalias() = d.R * d.cmm.topRows<3>();
  cmm.bottomRows<3>().noalias() = d.R * d.cmm.bottomRows<3>();
}

void centroidalMomentum(const Model& model, const Data& data, Eigen::Ref<Eigen::VectorXd> h) {
  detail::assertData(model, data);
  const DataImpl& d = data.impl();
  assert(d.hasMomentum() && "call computeMomentum first");
  detail::checkShape("centroidalMomentum", h.size(), 1, 6, 1);
  h.head<3>() = d.R * d.h_lin;
  h.tail<3>() = d.R * d.h_ang;
}

}  // namespace ocelot::robot
