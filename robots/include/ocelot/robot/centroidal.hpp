// Centre of mass, centroidal momentum matrix (CMM) and centroidal momentum.
//
// Call order: computeKinematics(q) -> computeCentroidal() -> computeMomentum(nu).
//   centerOfMass, centroidalMomentumMatrix (and their derivatives) need computeCentroidal();
//   centroidalMomentum (and its derivatives) need computeMomentum().
// Checked by assertions in debug builds. No allocation.
//
// Momentum h (6) = [linear; angular], about the CoM, world orientation:
//   h = CMM(q) nu = blockdiag(R(rho), R(rho)) CMM_B(s) nu,
// with CMM_B the momentum expressed in base coordinates (exact physics for |rho| = 1).
#pragma once

#include <Eigen/Core>

#include "ocelot/robot/multibody.hpp"

namespace ocelot::robot {

/// Stage 2 (needs computeKinematics). Composite inertias, CoM and CMM in base coordinates.
void computeCentroidal(const Model& model, Data& data);

/// Stage 3 (needs computeCentroidal). Body velocities and momentum for the given nu. Throws
/// ModelError if nu has the wrong size or a non-finite entry.
void computeMomentum(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& nu);

/// World CoM: c = p_B + R(rho) c_B(s).
Eigen::Vector3d centerOfMass(const Model& model, const Data& data);

/// CMM(q) (6 x nv) so that h = CMM nu.
void centroidalMomentumMatrix(const Model& model, const Data& data,
                              Eigen::Ref<Eigen::MatrixXd> cmm);

/// h = CMM(q) nu (6) for the nu of computeMomentum.
void centroidalMomentum(const Model& model, const Data& data, Eigen::Ref<Eigen::VectorXd> h);

}  // namespace ocelot::robot
