#pragma once
#include <vector>

#include "ocelot/bound_function.hpp"
#include "ocelot/dynamics.hpp"
#include "ocelot/problem.hpp"

namespace ocelot {

// xdot assembled from the dynamics terms of several plugins, each owning part
// of the state. Every state must get its derivative from exactly one term.
class CompositeDynamics final : public ContinuousDynamics {
 public:
  CompositeDynamics(const VariableLayout& layout, const std::vector<Owned<DynamicsTerm>>& terms);

  const VariableLayout& layout() const override { return layout_; }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }
  std::unique_ptr<DynamicsData> createData() const override;
  void evaluate(const double* z, const KnotContext& ctx, DynamicsData& data,
                double* xdot) const override;
  void jacobian(const double* z, const KnotContext& ctx, DynamicsData& data,
                double* values) const override;
  void hessian(const double* z, const KnotContext& ctx, DynamicsData& data, const double* weights,
               double* values) const override;
  std::string rowName(int row) const override;

 private:
  struct Term {
    BoundFunction bound;
    std::vector<int> rows;     // output -> state row
    int jac_offset = 0;        // first entry in the Jacobian values
    std::vector<int> hes_map;  // function Hessian entry -> composite entry
  };
  const VariableLayout& layout_;
  std::vector<Term> terms_;
  Sparsity jac_, hes_;
  std::vector<std::string> row_names_;
};

}  // namespace ocelot
