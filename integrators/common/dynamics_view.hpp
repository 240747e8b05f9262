#pragma once
// The continuous dynamics as the integrators see them: the Jacobian of f in a
// sorted row-major pattern and its multiplier-weighted Hessian as a full
// symmetric pattern, both over the knot vector z = [x, u, p], with the maps from
// the dynamics' coordinate order to those patterns.
#include <string>
#include <vector>

#include "ocelot/dynamics.hpp"
#include "ocelot/integrator.hpp"
#include "sparse.hpp"

namespace ocelot::integrators {

class DynamicsView {
 public:
  // Validates the dynamics' patterns; `who` names the integrator in errors.
  void setup(const ContinuousDynamics& dynamics, const std::string& who);

  const ContinuousDynamics& dynamics() const { return *dynamics_; }
  int nx() const { return nx_; }
  int nu() const { return nu_; }
  int np() const { return np_; }
  int nz() const { return nx_ + nu_ + np_; }

  // f_z: nx rows, nz columns.
  const SparsePattern& jacobian() const { return jac_; }
  // sum_i w_i f_i'': nz x nz, both triangles.
  const SparsePattern& hessian() const { return hes_; }
  // Scratch size for the dynamics' coordinate-order values.
  int scratchSize() const { return scratch_size_; }

  // Values of f_z at z in the order of jacobian(); `scratch` has scratchSize().
  void evalJacobian(const double* z, const KnotContext& ctx, DynamicsData& data, double* scratch,
                    double* values) const;
  // Values of sum_i weights[i] f_i''(z) in the order of hessian().
  void evalHessian(const double* z, const KnotContext& ctx, DynamicsData& data,
                   const double* weights, double* scratch, double* values) const;

 private:
  const ContinuousDynamics* dynamics_ = nullptr;
  int nx_ = 0, nu_ = 0, np_ = 0;
  SparsePattern jac_, hes_;
  std::vector<int> jac_map_;                // coordinate entry -> storage index in jac_
  std::vector<int> hes_lower_, hes_upper_;  // coordinate entry -> (r, c) and (c, r), -1 if r == c
  int scratch_size_ = 0;
};

// Context of a stage at time t0 + c h. Stages at the end knot (c = 1 evaluated
// at x1) take the end knot's index; the others belong to the start knot.
KnotContext stageContext(const IntervalContext& ctx, double c, double h, bool at_end_knot);

// The interval layout for the dynamics.
IntervalLayout intervalLayoutOf(const DynamicsView& view);

}  // namespace ocelot::integrators
