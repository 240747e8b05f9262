#pragma once
// Quaternion algebra of the floating base, with the derivatives the walking
// plugins need. rho = (w, x, y, z); R(rho) is the homogeneous quadratic form of
// the robot library (a rotation only for |rho| = 1), so every formula here is a
// plain polynomial in R^4 and its derivatives are exact for any rho.
//
// Body-frame angular velocity (the paper's Sec. II-D, left-trivialised):
//   rho' = 1/2 rho (x) (0, omega)     and     omega = 2 G(rho) rho'  (|rho| = 1),
// with G(rho) = [-x  w  z -y; -y -z  w  x; -z  y -x  w]  (3 x 4), so G(rho) G(rho)^T = |rho|^2 I.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace ocelot::walking::quat {

using Vec3 = Eigen::Vector3d;
using Vec4 = Eigen::Vector4d;
using Mat3 = Eigen::Matrix3d;
using Mat34 = Eigen::Matrix<double, 3, 4>;
using Mat4 = Eigen::Matrix4d;

inline Mat3 skew(const Vec3& v) {
  Mat3 S;
  S << 0, -v.z(), v.y(), v.z(), 0, -v.x(), -v.y(), v.x(), 0;
  return S;
}

// R(rho) v = (w^2 - |r|^2) v + 2 r (r . v) + 2 w (r x v), r = (x, y, z).
inline Vec3 rotate(const Vec4& rho, const Vec3& v) {
  const double w = rho[0];
  const Vec3 r = rho.tail<3>();
  return (w * w - r.squaredNorm()) * v + 2.0 * r.dot(v) * r + 2.0 * w * r.cross(v);
}

// d (R(rho) v) / d rho (3 x 4).
inline Mat34 rotateJacobian(const Vec4& rho, const Vec3& v) {
  const double w = rho[0];
  const Vec3 r = rho.tail<3>();
  Mat34 J;
  J.col(0) = 2.0 * w * v + 2.0 * r.cross(v);
  J.rightCols<3>() = -2.0 * v * r.transpose() + 2.0 * r.dot(v) * Mat3::Identity() +
                     2.0 * r * v.transpose() - 2.0 * w * skew(v);
  return J;
}

// d (R(rho)^T l) / d rho (3 x 4): the rho-v block of the Hessian of l^T R(rho) v.
inline Mat34 rotateTransposeJacobian(const Vec4& rho, const Vec3& l) {
  return rotateJacobian(Vec4(rho[0], -rho[1], -rho[2], -rho[3]), l) *
         Eigen::Vector4d(1, -1, -1, -1).asDiagonal();
}

// d^2 (l^T R(rho) v) / d rho^2 (4 x 4, constant in rho).
inline Mat4 rotateHessian(const Vec3& l, const Vec3& v) {
  Mat4 H;
  H(0, 0) = 2.0 * l.dot(v);
  H.block<3, 1>(1, 0) = 2.0 * v.cross(l);
  H.block<1, 3>(0, 1) = H.block<3, 1>(1, 0).transpose();
  H.block<3, 3>(1, 1) =
      -2.0 * l.dot(v) * Mat3::Identity() + 2.0 * (l * v.transpose() + v * l.transpose());
  return H;
}

// G(rho) (3 x 4), linear in rho.
inline Mat34 rateMap(const Vec4& rho) {
  const double w = rho[0], x = rho[1], y = rho[2], z = rho[3];
  Mat34 G;
  G << -x, w, z, -y, -y, -z, w, x, -z, y, -x, w;
  return G;
}

// d (G(rho) u) / d rho = -G(u) (3 x 4): G(rho) u is bilinear and antisymmetric in (rho, u).
inline Mat34 rateMapJacobian(const Vec4& u) {
  return -rateMap(u);
}

// d^2 (g^T G(rho) u) / (d u d rho) (4 x 4, rows u, columns rho; constant).
inline Mat4 rateMapCross(const Vec3& g) {
  Mat4 N;
  N << 0, -g[0], -g[1], -g[2], g[0], 0, g[2], -g[1], g[1], -g[2], 0, g[0], g[2], g[1], -g[0], 0;
  return N;
}

}  // namespace ocelot::walking::quat
