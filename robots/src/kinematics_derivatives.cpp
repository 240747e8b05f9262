// Analytic derivatives of frame positions/rotations and relative poses.
//
// A point or direction v attached to body k, in base coordinates, moves with joint j (an
// ancestor of k) as dv/ds_j = J_j(v) = w_j x v (+ S_j.v for a point) and, for i an ancestor of
// j (or j itself), d J_j / d s_i = w_i x J_j. World quantities are y = [p_B] + R(rho) v, with
// R quadratic in rho.
#include "ocelot/robot/kinematics_derivatives.hpp"

#include "impl.hpp"

namespace ocelot::robot {

using detail::DataImpl;
using detail::JointType;
using detail::ModelImpl;
using detail::Pose;
using detail::twistAction;
using Eigen::Matrix3d;
using Eigen::Vector3d;

namespace {

/// Common preamble: checks the call order, the frames and the shapes (output rows x nq, or
/// nq x nq for a Hessian with its lambda), and zeroes the output. Allocates only to report an
/// error.
const DataImpl& prepare(const Model& model, const Data& data, FrameIndex a, FrameIndex b,
                        const char* what, Eigen::Ref<Eigen::MatrixXd> out, Eigen::Index rows,
                        const Eigen::Ref<const Eigen::VectorXd>* lambda = nullptr,
                        Eigen::Index lambda_size = 0) {
  detail::assertData(model, data);
  assert(data.impl().hasKinematics() && "call computeKinematics first");
  const ModelImpl& m = model.impl();
  detail::checkFrame(m, a);
  detail::checkFrame(m, b);
  detail::checkShape(what, out.rows(), out.cols(), rows, m.nq);
  if (lambda && lambda->size() != lambda_size)
    detail::checkShape((std::string(what) + ": lambda").c_str(), lambda->size(), 1, lambda_size, 1);
  out.setZero();
  return data.impl();
}

// ----------------------------------------------------------------- world vector kernels
/// Jacobian of y = [is_point] p_B + R(rho) v into the 3 x nq block `jac` (already zero).
template <class Block>
void worldVectorJacobian(const ModelImpl& m, const DataImpl& d, int body, const Vector3d& v,
                         bool is_point, Block&& jac) {
  if (is_point) jac.template leftCols<3>().setIdentity();
  detail::quatJacobian(d.rho, v, jac.template middleCols<4>(3));
  for (int k = body; k > 0; k = m.bodies[k].parent)
    jac.col(m.qIndex(k)) = d.R * twistAction(d.kin[k].S, v, is_point);
}

/// Adds lambda^T d^2 y / dq^2 for y = [is_point] p_B + R(rho) v.
void addWorldVectorHessian(const ModelImpl& m, const DataImpl& d, int body, const Vector3d& v,
                           bool is_point, const Vector3d& lambda,
                           Eigen::Ref<Eigen::MatrixXd> hess) {
  detail::addQuatHessian(lambda, v, hess.block<4, 4>(3, 3));
  const Vector3d mu = d.R.transpose() * lambda;
  for (int j = body; j > 0; j = m.bodies[j].parent) {
    const Vector3d jac_j = twistAction(d.kin[j].S, v, is_point);
    detail::addRhoJointTerm(m, d, j, jac_j, lambda, hess);
    detail::addAncestorTerms(m, d, j, jac_j, mu, hess);
  }
}

// -------------------------------------------------------------- relative vector kernels
// y = R_F^T (v - [is_point] r_F) with v attached to body A and frame F on body F. Along the
// path A -> common ancestor <- F, joints on A's side act with sign +1 and those on F's side
// with sign -1: dy/ds_j = sigma_j R_F^T J_j(v).

int commonAncestor(const ModelImpl& m, int a, int f) {
  while (a != f) {
    if (m.bodies[a].depth >= m.bodies[f].depth)
      a = m.bodies[a].parent;
    else
      f = m.bodies[f].parent;
  }
  return a;
}

template <class Block>
void relativeVectorJacobian(const ModelImpl& m, const DataImpl& d, int body_a, const Vector3d& v,
                            bool is_point, int body_f, const Matrix3d& R_f, Block&& jac) {
  const int c = commonAncestor(m, body_a, body_f);
  for (int k = body_a; k != c; k = m.bodies[k].parent)
    jac.col(m.qIndex(k)) = R_f.transpose() * twistAction(d.kin[k].S, v, is_point);
  for (int k = body_f; k != c; k = m.bodies[k].parent)
    jac.col(m.qIndex(k)) = -(R_f.transpose() * twistAction(d.kin[k].S, v, is_point));
}

/// In the tree re-rooted at F the path is one chain F ... c ... A; for i before j on it
/// (or i = j): d^2 y / ds_i ds_j = sigma_i sigma_j R_F^T (w_i x J_j(v)).
void addRelativeVectorHessian(const ModelImpl& m, const DataImpl& d, int body_a, const Vector3d& v,
                              bool is_point, int body_f, const Matrix3d& R_f,
                              const Vector3d& lambda, Eigen::Ref<Eigen::MatrixXd> hess) {
  const int c = commonAncestor(m, body_a, body_f);
  const Vector3d mu = R_f * lambda;
  auto add = [&](int i, int j, double sign, const Vector3d& jxmu) {
    if (m.bodies[i].type != JointType::kRevolute) return;
    const double value = sign * d.kin[i].S.w.dot(jxmu);
    const int ci = m.qIndex(i), cj = m.qIndex(j);
    hess(ci, cj) += value;
    if (ci != cj) hess(cj, ci) += value;
  };
  for (int j = body_a; j != c; j = m.bodies[j].parent) {  // j on A's side (sigma_j = +1)
    const Vector3d jxmu = twistAction(d.kin[j].S, v, is_point).cross(mu);
    for (int i = j; i != c; i = m.bodies[i].parent) add(i, j, 1.0, jxmu);
    for (int i = body_f; i != c; i = m.bodies[i].parent) add(i, j, -1.0, jxmu);
  }
  for (int j = body_f; j != c; j = m.bodies[j].parent) {  // j on F's side (sigma_j = -1)
    const Vector3d jxmu = twistAction(d.kin[j].S, v, is_point).cross(mu);
    for (int i = body_f;; i = m.bodies[i].parent) {  // F's side, from F up to j
      add(i, j, 1.0, jxmu);
      if (i == j) break;
    }
  }
}

}  // namespace

// ------------------------------------------------------------------------ frame position
void framePositionJacobian(const Model& model, const Data& data, FrameIndex frame,
                           const Vector3d& point, Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const DataImpl& d = prepare(model, data, frame, frame, "framePositionJacobian", jacobian, 3);
  const ModelImpl& m = model.impl();
  const Pose f = detail::framePoseInBase(m, d, frame);
  worldVectorJacobian(m, d, m.frames[frame].body, f.R * point + f.p, true, jacobian);
}

void framePositionHessian(const Model& model, const Data& data, FrameIndex frame,
                          const Vector3d& point, const Eigen::Ref<const Eigen::VectorXd>& lambda,
                          Eigen::Ref<Eigen::MatrixXd> hessian) {
  const DataImpl& d =
      prepare(model, data, frame, frame, "framePositionHessian", hessian, model.nq(), &lambda, 3);
  const ModelImpl& m = model.impl();
  const Pose f = detail::framePoseInBase(m, d, frame);
  addWorldVectorHessian(m, d, m.frames[frame].body, f.R * point + f.p, true, lambda, hessian);
}

// ------------------------------------------------------------------------ frame rotation
void frameRotationJacobian(const Model& model, const Data& data, FrameIndex frame,
                           Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const DataImpl& d = prepare(model, data, frame, frame, "frameRotationJacobian", jacobian, 9);
  const ModelImpl& m = model.impl();
  const Matrix3d R = detail::framePoseInBase(m, d, frame).R;
  for (int c = 0; c < 3; ++c)
    worldVectorJacobian(m, d, m.frames[frame].body, R.col(c), false, jacobian.middleRows<3>(3 * c));
}

void frameRotationHessian(const Model& model, const Data& data, FrameIndex frame,
                          const Eigen::Ref<const Eigen::VectorXd>& lambda,
                          Eigen::Ref<Eigen::MatrixXd> hessian) {
  const DataImpl& d =
      prepare(model, data, frame, frame, "frameRotationHessian", hessian, model.nq(), &lambda, 9);
  const ModelImpl& m = model.impl();
  const Matrix3d R = detail::framePoseInBase(m, d, frame).R;
  for (int c = 0; c < 3; ++c)
    addWorldVectorHessian(m, d, m.frames[frame].body, R.col(c), false, lambda.segment<3>(3 * c),
                          hessian);
}

// --------------------------------------------------------------------- relative position
void relativePositionJacobian(const Model& model, const Data& data, FrameIndex a,
                              const Vector3d& point_in_a, FrameIndex b,
                              Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const DataImpl& d = prepare(model, data, a, b, "relativePositionJacobian", jacobian, 3);
  const ModelImpl& m = model.impl();
  const Pose fa = detail::framePoseInBase(m, d, a);
  relativeVectorJacobian(m, d, m.frames[a].body, fa.R * point_in_a + fa.p, true, m.frames[b].body,
                         detail::framePoseInBase(m, d, b).R, jacobian);
}

void relativePositionHessian(const Model& model, const Data& data, FrameIndex a,
                             const Vector3d& point_in_a, FrameIndex b,
                             const Eigen::Ref<const Eigen::VectorXd>& lambda,
                             Eigen::Ref<Eigen::MatrixXd> hessian) {
  const DataImpl& d =
      prepare(model, data, a, b, "relativePositionHessian", hessian, model.nq(), &lambda, 3);
  const ModelImpl& m = model.impl();
  const Pose fa = detail::framePoseInBase(m, d, a);
  addRelativeVectorHessian(m, d, m.frames[a].body, fa.R * point_in_a + fa.p, true, m.frames[b].body,
                           detail::framePoseInBase(m, d, b).R, lambda, hessian);
}

// --------------------------------------------------------------------- relative rotation
void relativeRotationJacobian(const Model& model, const Data& data, FrameIndex a, FrameIndex b,
                              Eigen::Ref<Eigen::MatrixXd> jacobian) {
  const DataImpl& d = prepare(model, data, a, b, "relativeRotationJacobian", jacobian, 9);
  const ModelImpl& m = model.impl();
  const Matrix3d Ra = detail::framePoseInBase(m, d, a).R;
  const Matrix3d Rb = detail::framePoseInBase(m, d, b).R;
  for (int c = 0; c < 3; ++c)
    relativeVectorJacobian(m, d, m.frames[a].body, Ra.col(c), false, m.frames[b].body, Rb,
                           jacobian.middleRows<3>(3 * c));
}

void relativeRotationHessian(const Model& model, const Data& data, FrameIndex a, FrameIndex b,
                             const Eigen::Ref<const Eigen::VectorXd>& lambda,
                             Eigen::Ref<Eigen::MatrixXd> hessian) {
  const DataImpl& d =
      prepare(model, data, a, b, "relativeRotationHessian", hessian, model.nq(), &lambda, 9);
  const ModelImpl& m = model.impl();
  const Matrix3d Ra = detail::framePoseInBase(m, d, a).R;
  const Matrix3d Rb = detail::framePoseInBase(m, d, b).R;
  for (int c = 0; c < 3; ++c)
    addRelativeVectorHessian(m, d, m.frames[a].body, Ra.col(c), false, m.frames[b].body, Rb,
                             lambda.segment<3>(3 * c), hessian);
}

}  // namespace ocelot::robot
