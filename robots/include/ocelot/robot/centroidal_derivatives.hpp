// Exact first and multiplier-weighted second derivatives of the centroidal quantities.
// Outputs are overwritten entirely; no allocation.
#pragma once

#include <Eigen/Core>

#include "ocelot/robot/multibody.hpp"

namespace ocelot::robot {

/// d centerOfMass / dq (3 x nq). Needs computeCentroidal().
void centerOfMassJacobian(const Model& model, const Data& data,
                          Eigen::Ref<Eigen::MatrixXd> jacobian);
/// sum_i lambda_i d^2 c_i / dq^2 (lambda: 3, hessian: nq x nq). Needs computeCentroidal().
void centerOfMassHessian(const Model& model, const Data& data,
                         const Eigen::Ref<const Eigen::VectorXd>& lambda,
                         Eigen::Ref<Eigen::MatrixXd> hessian);

/// d h / d[q, nu] (6 x (nq + nv)); columns 0..nq-1 are q, then nu. Needs computeMomentum().
void centroidalMomentumJacobian(const Model& model, const Data& data,
                                Eigen::Ref<Eigen::MatrixXd> jacobian);
/// sum_i lambda_i d^2 h_i / d[q, nu]^2 ((nq + nv) x (nq + nv), symmetric; the nu-nu block is
/// zero since h is linear in nu). Needs computeMomentum().
void centroidalMomentumHessian(const Model& model, const Data& data,
                               const Eigen::Ref<const Eigen::VectorXd>& lambda,
                               Eigen::Ref<Eigen::MatrixXd> hessian);

}  // namespace ocelot::robot
