#pragma once
// The continuous dynamics xdot = f(x, u, p, t) as one function over the knot
// vector z = [x, u, p], composed by the core from every plugin's dynamics terms.
#include <memory>

#include "ocelot/function.hpp"
#include "ocelot/variables.hpp"

namespace ocelot {

class DynamicsData {
 public:
  virtual ~DynamicsData() = default;
};

class ContinuousDynamics {
 public:
  virtual ~ContinuousDynamics() = default;
  virtual const VariableLayout& layout() const = 0;
  int stateSize() const { return layout().numStates(); }
  int knotSize() const { return layout().knotSize(); }

  // Rows: states (nx); columns: knot vector (nx + nu + np).
  virtual const Sparsity& jacobianSparsity() const = 0;
  // Lower triangle over the knot vector.
  virtual const Sparsity& hessianSparsity() const = 0;

  virtual std::unique_ptr<DynamicsData> createData() const = 0;
  virtual void evaluate(const double* z, const KnotContext& ctx, DynamicsData& data,
                        double* xdot) const = 0;
  virtual void jacobian(const double* z, const KnotContext& ctx, DynamicsData& data,
                        double* values) const = 0;
  virtual void hessian(const double* z, const KnotContext& ctx, DynamicsData& data,
                       const double* weights, double* values) const = 0;
  // Which plugin and state a row of xdot belongs to, for error messages.
  virtual std::string rowName(int row) const = 0;
};

}  // namespace ocelot
