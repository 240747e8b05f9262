// Forward kinematics: frame positions and rotations in the world, and relative poses.
//
// Call order: computeKinematics(model, data, q) first; every query below reads the caches it
// fills (checked by assertions in debug builds). Queries do not allocate.
#pragma once

#include <Eigen/Core>

#include "ocelot/robot/multibody.hpp"

namespace ocelot::robot {

/// Stage 1. Computes R(rho) and every body pose relative to the base. Throws ModelError if q
/// has the wrong size or contains a NaN or an infinity (naming the entry). Invalidates the
/// later stages (computeCentroidal, computeMomentum).
void computeKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q);

/// World position of a point given in the coordinates of `frame`:
/// p = p_B + R(rho) r_B(s), with r_B the point in base coordinates.
Eigen::Vector3d framePosition(const Model& model, const Data& data, FrameIndex frame,
                              const Eigen::Vector3d& point = Eigen::Vector3d::Zero());

/// World rotation of `frame`: R(rho) R_BF(s). For the flattened 9-vector used by the
/// derivative functions, entries are COLUMN-major: entries 0..2 are the frame's x axis in the
/// world, 3..5 its y axis, 6..8 its z axis.
Eigen::Matrix3d frameRotation(const Model& model, const Data& data, FrameIndex frame);

/// Position of a point of frame `a` (given in a's coordinates) expressed in frame `b`:
/// R_b^T (p_a - p_b). Computed from the relative kinematics in base coordinates, so it depends
/// on s only (not on p_B, rho); for |rho| = 1 it equals the world formula exactly.
Eigen::Vector3d relativePosition(const Model& model, const Data& data, FrameIndex a,
                                 const Eigen::Vector3d& point_in_a, FrameIndex b);

/// Rotation of frame `a` relative to frame `b`: R_b^T R_a (depends on s only; column-major
/// when flattened).
Eigen::Matrix3d relativeRotation(const Model& model, const Data& data, FrameIndex a, FrameIndex b);

}  // namespace ocelot::robot
