// Structural sparsity: which input columns each function can depend on, known from the model
// alone, so that a planner can declare sparse Jacobian/Hessian patterns up front.
// These functions allocate (call them at setup time, not per evaluation).
#pragma once

#include <vector>

#include "ocelot/robot/multibody.hpp"

namespace ocelot::robot {

struct Dependencies {
  /// Sorted input columns whose Jacobian column may be nonzero (all others are exactly zero).
  std::vector<int> jacobian;
  /// Sorted input columns that may appear in a nonzero second derivative: the weighted Hessian
  /// is zero outside hessian x hessian. Always a subset of `jacobian` (e.g. p_B is missing
  /// since everything is affine in it).
  std::vector<int> hessian;
};

/// Inputs are q (columns 0..nq-1): p_B, rho, then the joints on the chain from the base.
Dependencies framePositionDependencies(const Model& model, FrameIndex frame);
/// Inputs q: rho and the revolute joints on the chain.
Dependencies frameRotationDependencies(const Model& model, FrameIndex frame);
/// Inputs q: joints on the path between a and b (relativePosition).
Dependencies relativePositionDependencies(const Model& model, FrameIndex a, FrameIndex b);
/// Inputs q: revolute joints on the path between a and b (relativeRotation).
Dependencies relativeRotationDependencies(const Model& model, FrameIndex a, FrameIndex b);
/// Inputs q: p_B, rho and every joint that moves some mass.
Dependencies centerOfMassDependencies(const Model& model);
/// Inputs [q, nu] (nq + nv columns): rho, the joints, and every entry of nu.
Dependencies centroidalMomentumDependencies(const Model& model);

}  // namespace ocelot::robot
