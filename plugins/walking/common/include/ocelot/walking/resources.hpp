#pragma once
// Resources shared by the walking plugins: the robot (model, feet, standing
// configuration) and the walking surface. Variable names: see variables.hpp.
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/autodiff.hpp"
#include "ocelot/component.hpp"
#include "ocelot/robot/model.hpp"

namespace ocelot::walking {

constexpr double kGravity = 9.81;

struct Foot {
  std::string name;   // "left" or "right"
  std::string frame;  // the sole frame, e.g. l_sole; defines the foot's forward (x) axis
  int frame_index = -1;
  std::vector<Eigen::Vector3d> points;  // contact points in the sole frame (coplanar)
};

// The robot resource, built by the `urdf_robot` plugin (config key `robot`).
class RobotResource : public Resource {
 public:
  ~RobotResource() override;

  std::shared_ptr<const robot::Model> model;
  std::string urdf_path;
  std::vector<Foot> feet;
  // Standing configuration q = [p_B, rho, s]: the configured posture, rotated
  // about z so that the soles' x axes point along world x, and translated so
  // that the lowest contact point is at height 0 and the feet centre at x = y = 0.
  Eigen::VectorXd initial_q;
  // Added to positions in the initial guess at knots >= 1 (the paper's "whole
  // robot translated to the target").
  Eigen::Vector3d guess_translation = Eigen::Vector3d::Zero();

  double mass() const { return model->mass(); }
  double weight() const { return model->mass() * kGravity; }
  int numPoints() const;
  // Index into feet; throws ConfigError naming `requester` when absent.
  const Foot& foot(const std::string& name, const std::string& requester) const;
};

// A walking surface: the height h(p) of a point above it, and the plane frame
// R_plane(p) = [t1 t2 n] (columns: two tangents and the normal), each entry
// with first and second derivatives in p.
class WalkingSurface : public Resource {
 public:
  struct Scalar {
    double value = 0.0;
    double grad[3] = {0, 0, 0};
    double hess[9] = {0, 0, 0, 0, 0, 0, 0, 0, 0};  // row-major
  };
  ~WalkingSurface() override;
  virtual void height(const double* p, Scalar& h) const = 0;
  // R[3 * row + col] of R_plane.
  virtual void frame(const double* p, Scalar* R) const = 0;
  // True when R_plane does not depend on p (flat or planar surfaces).
  virtual bool constantFrame() const = 0;
};

// h(p) and R_plane(p) for any AD scalar type, through ad::external.
template <class T>
T surfaceHeight(const WalkingSurface& s, const T* p) {
  const double pv[3] = {ad::value(p[0]), ad::value(p[1]), ad::value(p[2])};
  WalkingSurface::Scalar h;
  s.height(pv, h);
  return ad::external(p, 3, h.value, h.grad, h.hess);
}
template <class T>
void surfaceFrame(const WalkingSurface& s, const T* p, T* R) {
  const double pv[3] = {ad::value(p[0]), ad::value(p[1]), ad::value(p[2])};
  WalkingSurface::Scalar e[9];
  s.frame(pv, e);
  for (int i = 0; i < 9; ++i) R[i] = ad::external(p, 3, e[i].value, e[i].grad, e[i].hess);
}

}  // namespace ocelot::walking
