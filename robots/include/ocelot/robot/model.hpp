// ocelot::robot — rigid-body model library for the walking planner.
//
// The one header to include. Typical use per knot (one Data per thread):
//
//   auto model = ocelot::robot::loadModel(options);          // once
//   ocelot::robot::Data data(*model);                         // once per thread
//   computeKinematics(*model, data, q);                       // stage 1
//   computeCentroidal(*model, data);                          // stage 2 (CoM, CMM)
//   computeMomentum(*model, data, nu);                        // stage 3 (h = CMM nu)
//   framePosition / framePositionJacobian / framePositionHessian(...)   // any order
//   centerOfMass..., centroidalMomentum..., relativePosition...
//
// See multibody.hpp for the conventions of q and nu.
#pragma once

#include "ocelot/robot/centroidal.hpp"
#include "ocelot/robot/centroidal_derivatives.hpp"
#include "ocelot/robot/kinematics.hpp"
#include "ocelot/robot/kinematics_derivatives.hpp"
#include "ocelot/robot/multibody.hpp"
#include "ocelot/robot/sparsity.hpp"
