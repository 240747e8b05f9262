#pragma once
// Walking surfaces of the contacts plugin: planes (flat ground, slopes) and a
// smooth (tanh) step along world x.
//
// Conventions shared by all of them (see README.md):
// - R_plane(p) = [t1 t2 n]: n is the unit upward normal of the surface below p,
//   t1 the unit projection of world x onto the tangent plane, t2 = n x t1. So on
//   flat ground R_plane is the identity and plane coordinate x is "forward".
// - h(p) is signed: positive above the surface, zero on it.
#include <memory>

#include "ocelot/walking/resources.hpp"

namespace ocelot::walking::contacts {

// The plane n . (p - o) = 0 with o = (0, 0, height). h(p) = n . (p - o) is the
// Euclidean (perpendicular) distance, linear in p; R_plane is constant.
class PlaneSurface final : public WalkingSurface {
 public:
  // Normal tilted by `inclination` [rad] from world z, rising along the horizontal
  // heading `direction` [rad, from world x]; `height` is the plane's z at x = y = 0.
  PlaneSurface(double height, double inclination, double direction);
  void height(const double* p, Scalar& h) const override;
  void frame(const double* p, Scalar* R) const override;
  bool constantFrame() const override { return true; }

  const double* normal() const { return n_; }
  double offset() const { return c_; }  // h(p) = n . p - offset

 private:
  double n_[3];
  double c_;
  double R_[9];
};

// The surface z = s(x) = base + H/2 (1 + tanh((x - x0) / w)): a step of height H
// whose riser is centred at x = x0 and rises over about +-2 w.
// h(p) = p_z - s(p_x) is measured along world z (not perpendicular to the
// surface): it is zero exactly on the surface, has the sign of the true distance,
// equals it on the flat parts and stays smooth everywhere; on the riser it
// overestimates the perpendicular distance by at most a factor sqrt(1 + s'^2).
// n(p) is the unit normal of the surface at x = p_x: (-s', 0, 1) / sqrt(1 + s'^2).
class SmoothStepSurface final : public WalkingSurface {
 public:
  SmoothStepSurface(double base_height, double step_height, double position, double width);
  void height(const double* p, Scalar& h) const override;
  void frame(const double* p, Scalar* R) const override;
  bool constantFrame() const override { return false; }

  // s(x) and its slope s'(x), for tests and documentation.
  double surfaceZ(double x) const;
  double slope(double x) const;

 private:
  double base_, H_, x0_, w_;
};

}  // namespace ocelot::walking::contacts
