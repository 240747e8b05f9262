#pragma once
// An integrator discretises the dynamics over one interval as a defect
// d(w) = 0 over the interval vector w = [x0, u0, x1, u1, p, h]:
// states and controls at both ends, static parameters, and the step h.
#include <memory>
#include <string>

#include "ocelot/dynamics.hpp"
#include "ocelot/function.hpp"

namespace ocelot {

struct IntervalLayout {
  int nx = 0, nu = 0, np = 0;
  int x0() const { return 0; }
  int u0() const { return nx; }
  int x1() const { return nx + nu; }
  int u1() const { return 2 * nx + nu; }
  int p() const { return 2 * nx + 2 * nu; }
  int h() const { return 2 * nx + 2 * nu + np; }
  int size() const { return 2 * nx + 2 * nu + np + 1; }
};

struct IntervalContext {
  KnotContext start;  // context of the knot at the start of the interval
  KnotContext end;
};

class IntegratorData {
 public:
  virtual ~IntegratorData() = default;
};

class Integrator {
 public:
  virtual ~Integrator() = default;

  // Called once with the composed dynamics; the integrator keeps the reference.
  virtual void setup(const ContinuousDynamics& dynamics) = 0;
  // False for integrators whose second derivatives are not available (the core
  // then refuses exact-Hessian solvers with an explanation).
  virtual bool providesExactHessian() const = 0;

  // Patterns over w: Jacobian (nx rows) and lower-triangular Hessian.
  virtual const Sparsity& defectJacobianSparsity() const = 0;
  virtual const Sparsity& defectHessianSparsity() const = 0;

  virtual std::unique_ptr<IntegratorData> createData() const = 0;
  virtual void defect(const double* w, const IntervalContext& ctx, IntegratorData& data,
                      double* d) const = 0;
  virtual void defectJacobian(const double* w, const IntervalContext& ctx, IntegratorData& data,
                              double* values) const = 0;
  virtual void defectHessian(const double* w, const IntervalContext& ctx, IntegratorData& data,
                             const double* weights, double* values) const = 0;

  const IntervalLayout& intervalLayout() const { return interval_; }

 protected:
  IntervalLayout interval_;
};

}  // namespace ocelot
