#pragma once
// Small rotation algebra over any scalar type (double or the AD types), for the
// orientation tasks.
#include <cmath>

#include "ocelot/autodiff.hpp"

namespace ocelot::walking::tasks {

// Shepperd's method: the unit quaternion (w, x, y, z) of a rotation matrix m
// (m[i][j] = row i, column j), with w >= 0. The branch is the largest of
// (trace, m00, m11, m22), which keeps the square root away from zero; all four
// agree for an exact rotation, so the value is continuous there (and smooth
// except where w = 0, a rotation by pi, where the positive-real-part rule flips).
template <class T>
void rotationToQuaternion(const T (&m)[3][3], T* q) {
  using std::sqrt;
  const T trace = m[0][0] + m[1][1] + m[2][2];
  const double t = ad::value(trace), a = ad::value(m[0][0]), b = ad::value(m[1][1]),
               c = ad::value(m[2][2]);
  T w, x, y, z;
  if (t >= a && t >= b && t >= c) {
    w = 0.5 * sqrt(1.0 + trace);
    const T k = 0.25 / w;
    x = (m[2][1] - m[1][2]) * k;
    y = (m[0][2] - m[2][0]) * k;
    z = (m[1][0] - m[0][1]) * k;
  } else if (a >= b && a >= c) {
    x = 0.5 * sqrt(1.0 + m[0][0] - m[1][1] - m[2][2]);
    const T k = 0.25 / x;
    w = (m[2][1] - m[1][2]) * k;
    y = (m[0][1] + m[1][0]) * k;
    z = (m[0][2] + m[2][0]) * k;
  } else if (b >= c) {
    y = 0.5 * sqrt(1.0 - m[0][0] + m[1][1] - m[2][2]);
    const T k = 0.25 / y;
    w = (m[0][2] - m[2][0]) * k;
    x = (m[0][1] + m[1][0]) * k;
    z = (m[1][2] + m[2][1]) * k;
  } else {
    z = 0.5 * sqrt(1.0 - m[0][0] - m[1][1] + m[2][2]);
    const T k = 0.25 / z;
    w = (m[1][0] - m[0][1]) * k;
    x = (m[0][2] + m[2][0]) * k;
    y = (m[1][2] + m[2][1]) * k;
  }
  if (ad::value(w) < 0.0) {
    w = -w;
    x = -x;
    y = -y;
    z = -z;
  }
  q[0] = w;
  q[1] = x;
  q[2] = y;
  q[3] = z;
}

// The paper's orientation error (Sec. III-C): 1/2 |quat(R*^T R) - (1, 0, 0, 0)|^2,
// with R (a frame's rotation, 9 entries column-major) and R* (column-major) given.
// For an exact rotation it equals 1 - w = 1 - cos(angle / 2).
template <class T>
T quaternionError(const T* R, const double* Rs) {
  T m[3][3];
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j)
      m[i][j] = Rs[3 * i] * R[3 * j] + Rs[3 * i + 1] * R[3 * j + 1] + Rs[3 * i + 2] * R[3 * j + 2];
  T q[4];
  rotationToQuaternion(m, q);
  return 0.5 * (ad::square(q[0] - 1.0) + ad::square(q[1]) + ad::square(q[2]) + ad::square(q[3]));
}

}  // namespace ocelot::walking::tasks
