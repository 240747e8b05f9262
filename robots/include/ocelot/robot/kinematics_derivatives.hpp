// Exact (analytic) first and multiplier-weighted second derivatives of the kinematics
// functions of kinematics.hpp.
//
// Shapes: a Jacobian has one row per output and one column per entry of q (nq columns, dense;
// columns outside the structural pattern of sparsity.hpp are exactly zero). A weighted Hessian
// is sum_i lambda_i d^2 F_i / dq^2 (nq x nq, symmetric). Outputs are overwritten entirely.
// Requires computeKinematics(); no allocation.
#pragma once

#include <Eigen/Core>

#include "ocelot/robot/multibody.hpp"

namespace ocelot::robot {

/// d framePosition / dq (3 x nq).
void framePositionJacobian(const Model& model, const Data& data, FrameIndex frame,
                           const Eigen::Vector3d& point, Eigen::Ref<Eigen::MatrixXd> jacobian);
/// sum_i lambda_i d^2 framePosition_i / dq^2 (lambda: 3, hessian: nq x nq).
void framePositionHessian(const Model& model, const Data& data, FrameIndex frame,
                          const Eigen::Vector3d& point,
                          const Eigen::Ref<const Eigen::VectorXd>& lambda,
                          Eigen::Ref<Eigen::MatrixXd> hessian);

/// d vec(frameRotation) / dq (9 x nq, column-major vec).
void frameRotationJacobian(const Model& model, const Data& data, FrameIndex frame,
                           Eigen::Ref<Eigen::MatrixXd> jacobian);
/// sum_i lambda_i d^2 vec(frameRotation)_i / dq^2 (lambda: 9, column-major).
void frameRotationHessian(const Model& model, const Data& data, FrameIndex frame,
                          const Eigen::Ref<const Eigen::VectorXd>& lambda,
                          Eigen::Ref<Eigen::MatrixXd> hessian);

/// d relativePosition / dq (3 x nq; only joint columns can be nonzero).
void relativePositionJacobian(const Model& model, const Data& data, FrameIndex a,
                              const Eigen::Vector3d& point_in_a, FrameIndex b,
                              Eigen::Ref<Eigen::MatrixXd> jacobian);
void relativePositionHessian(const Model& model, const Data& data, FrameIndex a,
                             const Eigen::Vector3d& point_in_a, FrameIndex b,
                             const Eigen::Ref<const Eigen::VectorXd>& lambda,
                             Eigen::Ref<Eigen::MatrixXd> hessian);

/// d vec(relativeRotation) / dq (9 x nq, column-major vec).
void relativeRotationJacobian(const Model& model, const Data& data, FrameIndex a, FrameIndex b,
                              Eigen::Ref<Eigen::MatrixXd> jacobian);
void relativeRotationHessian(const Model& model, const Data& data, FrameIndex a, FrameIndex b,
                             const Eigen::Ref<const Eigen::VectorXd>& lambda,
                             Eigen::Ref<Eigen::MatrixXd> hessian);

}  // namespace ocelot::robot
