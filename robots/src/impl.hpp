// Internal representation of Model and Data, spatial algebra and quaternion kernels.
// Not installed; not part of the API.
#pragma once

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cassert>
#include <string>
#include <unordered_map>
#include <vector>

#include "ocelot/robot/multibody.hpp"

namespace ocelot::robot::detail {

using Eigen::Matrix3d;
using Eigen::Vector3d;

/// Rigid transform: x_parent = R x_child + p.
struct Pose {
  Matrix3d R = Matrix3d::Identity();
  Vector3d p = Vector3d::Zero();
  Pose operator*(const Pose& o) const { return {R * o.R, R * o.p + p}; }
  Pose inverse() const { return {R.transpose(), -(R.transpose() * p)}; }
};

enum class JointType { kRevolute, kPrismatic };

/// One rigid body = one controlled joint plus every link welded to it (fixed or locked joints).
/// Body frame = joint frame after the joint motion.
struct Body {
  int parent = -1;  // parent body, -1 for the base
  int joint = -1;   // index of the joint in s, -1 for the base
  JointType type = JointType::kRevolute;
  Pose placement;                     // joint frame (before motion) in the parent body frame
  Vector3d axis = Vector3d::UnitZ();  // unit axis in the joint (= body) frame
  double mass = 0.0;
  Vector3d com = Vector3d::Zero();      // CoM in the body frame
  Matrix3d inertia = Matrix3d::Zero();  // rotational inertia about the CoM, body axes
  int depth = 0;                        // 0 for the base
  int subtree_end = 0;                  // bodies [k, subtree_end) form the subtree of k (preorder)
};

struct Frame {
  std::string name;
  int body = 0;
  Pose placement;  // frame in the body frame
};

struct ModelImpl {
  std::string urdf_path;
  std::string base_link;
  std::vector<std::string> joint_names;
  std::vector<double> lower, upper, velocity;
  std::vector<Body> bodies;     // depth-first preorder; bodies[0] is the base
  std::vector<int> joint_body;  // body of joint j
  std::vector<Frame> frames;
  std::unordered_map<std::string, int> frame_index;
  std::unordered_map<std::string, int> joint_index;
  double mass = 0.0;
  int n = 0, nq = 7, nv = 6;

  int qIndex(int body) const { return 7 + bodies[body].joint; }
  /// True if body a is an ancestor of body b or a == b.
  bool isAncestorOrSelf(int a, int b) const { return a <= b && b < bodies[a].subtree_end; }
};

// ---------------------------------------------------------------- spatial algebra
// Motion vectors (twists) and force vectors (momenta) are expressed in base coordinates at the
// base origin O. Pairing Motion . Force = w.n + v.f.

struct Motion {
  Vector3d w = Vector3d::Zero();  // angular
  Vector3d v = Vector3d::Zero();  // linear velocity of the point at O
};

struct Force {
  Vector3d n = Vector3d::Zero();  // moment about O
  Vector3d f = Vector3d::Zero();  // force / linear momentum
};

inline Motion cross(const Motion& s, const Motion& m) {
  return {s.w.cross(m.w), s.w.cross(m.v) + s.v.cross(m.w)};
}
inline Force crossForce(const Motion& s, const Force& f) {
  return {s.w.cross(f.n) + s.v.cross(f.f), s.w.cross(f.f)};
}
inline double dot(const Motion& m, const Force& f) {
  return m.w.dot(f.n) + m.v.dot(f.f);
}
inline Motion operator+(const Motion& a, const Motion& b) {
  return {a.w + b.w, a.v + b.v};
}
inline Motion operator*(const Motion& a, double s) {
  return {a.w * s, a.v * s};
}
inline Force operator+(const Force& a, const Force& b) {
  return {a.n + b.n, a.f + b.f};
}
inline Force operator-(const Force& a, const Force& b) {
  return {a.n - b.n, a.f - b.f};
}

/// Spatial inertia at O: mass, first moment h = m c, rotational inertia about O.
struct Inertia {
  double m = 0.0;
  Vector3d h = Vector3d::Zero();
  Matrix3d I = Matrix3d::Zero();
  Force operator*(const Motion& v) const {
    return {I * v.w + h.cross(v.v), m * v.v - h.cross(v.w)};
  }
  Inertia& operator+=(const Inertia& o) {
    m += o.m;
    h += o.h;
    I += o.I;
    return *this;
  }
};

/// [S x*, I] mu = S x* (I mu) - I (S x mu): derivative of I mu when I moves with the twist S.
inline Force commutator(const Motion& s, const Inertia& inertia, const Motion& mu) {
  return crossForce(s, inertia * mu) - inertia * cross(s, mu);
}

/// Velocity (base coordinates) of a point (is_point) or direction attached to a body moved by
/// the unit twist s.
inline Vector3d twistAction(const Motion& s, const Vector3d& v, bool is_point) {
  Vector3d r = s.w.cross(v);
  if (is_point) r += s.v;
  return r;
}

inline Matrix3d skew(const Vector3d& v) {
  Matrix3d m;
  m << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return m;
}

// ---------------------------------------------------------------- quaternion kernels
// rho = (w, x, y, z), u = (x, y, z). Homogeneous quadratic rotation:
//   R(rho) v = (w^2 - u.u) v + 2 (u.v) u + 2 w (u x v).

struct Quat {
  double w = 1.0;
  Vector3d u = Vector3d::Zero();
};

inline Matrix3d quatToMatrix(const Quat& q) {
  const double w = q.w, x = q.u.x(), y = q.u.y(), z = q.u.z();
  Matrix3d r;
  r << w * w + x * x - y * y - z * z, 2 * (x * y - w * z), 2 * (x * z + w * y),  //
      2 * (x * y + w * z), w * w - x * x + y * y - z * z, 2 * (y * z - w * x),   //
      2 * (x * z - w * y), 2 * (y * z + w * x), w * w - x * x - y * y + z * z;
  return r;
}

/// d (R(rho) v) / d rho, written into a 3 x 4 block.
template <class Block>
void quatJacobian(const Quat& q, const Vector3d& v, Block&& jac) {
  jac.col(0) = 2.0 * (q.w * v + q.u.cross(v));
  jac.template rightCols<3>() = 2.0 * (q.u * v.transpose() - v * q.u.transpose() +
                                       q.u.dot(v) * Matrix3d::Identity() - q.w * skew(v));
}

/// Adds d (lambda^T R(rho) v) / d rho to a 4-vector.
template <class Vec>
void addQuatGradient(const Quat& q, const Vector3d& lambda, const Vector3d& v, Vec&& grad) {
  const double lv = lambda.dot(v);
  const Vector3d vxl = v.cross(lambda);
  grad(0) += 2.0 * (q.w * lv + q.u.dot(vxl));
  grad.template tail<3>() +=
      2.0 * (-lv * q.u + q.u.dot(lambda) * v + q.u.dot(v) * lambda + q.w * vxl);
}

/// Adds d^2 (lambda^T R(rho) v) / d rho^2 (constant in rho) to a 4 x 4 block.
template <class Block>
void addQuatHessian(const Vector3d& lambda, const Vector3d& v, Block&& hess) {
  const double lv = lambda.dot(v);
  const Vector3d vxl = v.cross(lambda);
  hess(0, 0) += 2.0 * lv;
  hess.template block<3, 1>(1, 0) += 2.0 * vxl;
  hess.template block<1, 3>(0, 1) += 2.0 * vxl.transpose();
  hess.template block<3, 3>(1, 1) +=
      2.0 * (v * lambda.transpose() + lambda * v.transpose() - lv * Matrix3d::Identity());
}

// ---------------------------------------------------------------- data
struct BodyKinematics {
  Matrix3d R = Matrix3d::Identity();  // body orientation in base coordinates
  Vector3d t = Vector3d::Zero();      // body origin in base coordinates
  Motion S;                           // unit twist of the body's joint (base coords, at O)
};

struct DataImpl {
  const ModelImpl* model = nullptr;

  // Stage bookkeeping (debug checks of the call order).
  unsigned long kinematics_id = 0;  // incremented by computeKinematics
  unsigned long centroidal_of = 0;  // kinematics_id used by the last computeCentroidal
  unsigned long momentum_of = 0;    // kinematics_id used by the last computeMomentum

  // Stage 1: kinematics.
  Vector3d p_base = Vector3d::Zero();
  Quat rho;
  Matrix3d R = Matrix3d::Identity();  // R(rho)
  std::vector<BodyKinematics> kin;
  Eigen::VectorXd s;

  // Stage 2: centroidal (base coordinates).
  std::vector<Inertia> inertia;    // each body's own inertia at O
  std::vector<Inertia> composite;  // subtree inertia at O
  Vector3d com = Vector3d::Zero();
  Eigen::MatrixXd com_jacobian;  // 3 x n: d c_B / d s
  std::vector<Force> cmm_joint;  // per body: composite * S (momentum at O per unit sdot)
  Eigen::MatrixXd cmm;           // 6 x nv, at the CoM, base coordinates, [linear; angular]

  // Stage 3: momentum.
  std::vector<Motion> velocity;  // body spatial velocity (base coords, at O)
  std::vector<Force> subtree_momentum;
  std::vector<Force> dmomentum;                                 // d H_O / d s_k per body k (at O)
  Force momentum;                                               // H_O
  Vector3d h_lin = Vector3d::Zero(), h_ang = Vector3d::Zero();  // at the CoM, base coords
  Eigen::MatrixXd momentum_ds;  // 6 x n: d h_B / d s (at the CoM, base coords)

  bool hasKinematics() const { return kinematics_id != 0; }
  bool hasCentroidal() const { return hasKinematics() && centroidal_of == kinematics_id; }
  bool hasMomentum() const { return hasCentroidal() && momentum_of == kinematics_id; }
};

// ---------------------------------------------------------------- helpers shared by sources
/// Throws ModelError "<what>: expected R x C, got r x c" unless m has the given shape.
void checkShape(const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                Eigen::Index want_cols);
void checkFrame(const ModelImpl& model, FrameIndex frame);
/// Throws ModelError naming the first non-finite entry of x (q: joint_offset 7, nu: 6).
void checkFinite(const char* vector_name, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const ModelImpl& m, int joint_offset);
/// "; close matches: 'a', 'b'" (or "; no close match") for an unknown name.
std::string closeMatches(const std::string& name, const std::vector<std::string>& candidates);

inline void assertData(const Model& model, const Data& data) {
  (void)model;
  (void)data;
  assert(data.impl().model == &model.impl() && "Data was created for another Model");
}

/// Frame origin in base coordinates and frame orientation in base coordinates.
inline Pose framePoseInBase(const ModelImpl& model, const DataImpl& data, FrameIndex frame) {
  const Frame& f = model.frames[frame];
  const BodyKinematics& k = data.kin[f.body];
  return {k.R * f.placement.R, k.R * f.placement.p + k.t};
}

/// Second-derivative terms of y = R(rho) y_B(s) whose s_j column is R(rho) J_j, where J_j (base
/// coordinates) is attached to body j, i.e. moved rigidly by the joints of its ancestors:
/// adds d^2(lambda^T y)/d rho d s_j to both off-diagonal blocks.
inline void addRhoJointTerm(const ModelImpl& m, const DataImpl& d, int body_j,
                            const Vector3d& jac_j, const Vector3d& lambda,
                            Eigen::Ref<Eigen::MatrixXd> hess) {
  Eigen::Vector4d g = Eigen::Vector4d::Zero();
  addQuatGradient(d.rho, lambda, jac_j, g);
  const int c = m.qIndex(body_j);
  hess.block<4, 1>(3, c) += g;
  hess.block<1, 4>(c, 3) += g.transpose();
}

/// Adds sign * mu . (w_i x J_j) to H(s_i, s_j) and H(s_j, s_i) for every revolute ancestor i of
/// body j (including j itself): d J_j / d s_i = w_i x J_j for an attached vector.
inline void addAncestorTerms(const ModelImpl& m, const DataImpl& d, int body_j,
                             const Vector3d& jac_j, const Vector3d& mu,
                             Eigen::Ref<Eigen::MatrixXd> hess) {
  const Vector3d jxmu = jac_j.cross(mu);  // mu . (w x J) = w . (J x mu)
  const int cj = m.qIndex(body_j);
  for (int i = body_j; i > 0; i = m.bodies[i].parent) {
    if (m.bodies[i].type != JointType::kRevolute) continue;
    const double value = d.kin[i].S.w.dot(jxmu);
    const int ci = m.qIndex(i);
    hess(ci, cj) += value;
    if (ci != cj) hess(cj, ci) += value;
  }
}

}  // namespace ocelot::robot::detail
