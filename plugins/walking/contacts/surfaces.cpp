#include "surfaces.hpp"

#include <cmath>

#include "ocelot/autodiff.hpp"

namespace ocelot::walking::contacts {

namespace {

// R_plane = [t1 t2 n] (R[3 * row + col]) from the unit normal n: t1 is world x
// projected on the tangent plane and normalised, t2 = n x t1. Defined whenever n
// is not horizontal along x (|n_x| < 1), which walkable surfaces satisfy.
template <class T>
void frameFromNormal(const T* n, T* R) {
  using ad::sqrt;
  using std::sqrt;
  const T s = sqrt(1.0 - n[0] * n[0]);
  const T t1[3] = {(1.0 - n[0] * n[0]) / s, -(n[0] * n[1]) / s, -(n[0] * n[2]) / s};
  const T t2[3] = {n[1] * t1[2] - n[2] * t1[1], n[2] * t1[0] - n[0] * t1[2],
                   n[0] * t1[1] - n[1] * t1[0]};
  for (int i = 0; i < 3; ++i) {
    R[3 * i + 0] = t1[i];
    R[3 * i + 1] = t2[i];
    R[3 * i + 2] = n[i];
  }
}

void constant(WalkingSurface::Scalar& s, double value) {
  s = WalkingSurface::Scalar();
  s.value = value;
}

}  // namespace

PlaneSurface::PlaneSurface(double height, double inclination, double direction) {
  const double si = std::sin(inclination), co = std::cos(inclination);
  n_[0] = -si * std::cos(direction);
  n_[1] = -si * std::sin(direction);
  n_[2] = co;
  c_ = co * height;
  frameFromNormal(n_, R_);
}

void PlaneSurface::height(const double* p, Scalar& h) const {
  constant(h, n_[0] * p[0] + n_[1] * p[1] + n_[2] * p[2] - c_);
  for (int i = 0; i < 3; ++i) h.grad[i] = n_[i];
}

void PlaneSurface::frame(const double*, Scalar* R) const {
  for (int i = 0; i < 9; ++i) constant(R[i], R_[i]);
}

SmoothStepSurface::SmoothStepSurface(double base_height, double step_height, double position,
                                     double width)
    : base_(base_height), H_(step_height), x0_(position), w_(width) {}

double SmoothStepSurface::surfaceZ(double x) const {
  return base_ + 0.5 * H_ * (1.0 + std::tanh((x - x0_) / w_));
}

double SmoothStepSurface::slope(double x) const {
  const double c = std::cosh((x - x0_) / w_);
  return 0.5 * H_ / (w_ * c * c);
}

namespace {
// Everything about the step depends on x only: one-variable jets carry the first
// and second derivatives in p_x.
using XJet = ad::Jet2<1>;

void fromXJet(const XJet& j, WalkingSurface::Scalar& s) {
  constant(s, j.v);
  s.grad[0] = j.grad(0);
  s.hess[0] = j.hess(0, 0);
}
}  // namespace

// The derivatives are written with sech^2 rather than 1 - tanh^2: far from the
// riser tanh^2 rounds to 1 and 1 - tanh^2 would lose every significant digit.
void SmoothStepSurface::height(const double* p, Scalar& h) const {
  const double u = (p[0] - x0_) / w_, sech = 1.0 / std::cosh(u);
  constant(h, p[2] - surfaceZ(p[0]));
  h.grad[0] = -slope(p[0]);
  h.grad[2] = 1.0;
  h.hess[0] = H_ / (w_ * w_) * sech * sech * std::tanh(u);  // -s''
}

void SmoothStepSurface::frame(const double* p, Scalar* R) const {
  const XJet x = XJet::variable(p[0], 0, 1);
  const XJet sech = ad::sech((x - x0_) / w_);
  const XJet slope = (0.5 * H_ / w_) * sech * sech;
  const XJet inv_norm = 1.0 / ad::sqrt(1.0 + slope * slope);
  const XJet n[3] = {-slope * inv_norm, XJet(0.0), inv_norm};
  XJet Rj[9];
  frameFromNormal(n, Rj);
  for (int i = 0; i < 9; ++i) fromXJet(Rj[i], R[i]);
}

}  // namespace ocelot::walking::contacts
