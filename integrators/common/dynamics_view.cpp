#include "dynamics_view.hpp"

#include <algorithm>
#include <utility>

#include "ocelot/error.hpp"

namespace ocelot::integrators {

namespace {
void checkEntry(const std::string& who, const char* what, int k, int r, int c, int rows, int cols) {
  if (r < 0 || r >= rows || c < 0 || c >= cols)
    throw Error("integrator '" + who + "': the dynamics' " + what + " pattern entry " +
                std::to_string(k) + " is (" + std::to_string(r) + ", " + std::to_string(c) +
                "); expected row in [0, " + std::to_string(rows) + ") and column in [0, " +
                std::to_string(cols) + ") over z = [x, u, p]");
}
}  // namespace

void DynamicsView::setup(const ContinuousDynamics& dynamics, const std::string& who) {
  dynamics_ = &dynamics;
  const VariableLayout& layout = dynamics.layout();
  nx_ = layout.numStates();
  nu_ = layout.numControls();
  np_ = layout.numParameters();
  if (nx_ <= 0) throw Error("integrator '" + who + "': the dynamics have no states");
  const int n = nz();

  const Sparsity& js = dynamics.jacobianSparsity();
  if (js.rows.size() != js.cols.size())
    throw Error("integrator '" + who + "': the dynamics' Jacobian pattern has " +
                std::to_string(js.rows.size()) + " rows but " + std::to_string(js.cols.size()) +
                " columns");
  std::vector<Entry> entries;
  for (int k = 0; k < js.nnz(); ++k) {
    checkEntry(who, "Jacobian", k, js.rows[k], js.cols[k], nx_, n);
    entries.emplace_back(js.rows[k], js.cols[k], 1.0);
  }
  jac_ = patternFromEntries(nx_, n, entries);
  jac_map_.resize(js.nnz());
  for (int k = 0; k < js.nnz(); ++k) jac_map_[k] = findEntry(jac_, js.rows[k], js.cols[k]);

  const Sparsity& hs = dynamics.hessianSparsity();
  if (hs.rows.size() != hs.cols.size())
    throw Error("integrator '" + who + "': the dynamics' Hessian pattern has " +
                std::to_string(hs.rows.size()) + " rows but " + std::to_string(hs.cols.size()) +
                " columns");
  entries.clear();
  for (int k = 0; k < hs.nnz(); ++k) {
    checkEntry(who, "Hessian", k, hs.rows[k], hs.cols[k], n, n);
    entries.emplace_back(hs.rows[k], hs.cols[k], 1.0);
    entries.emplace_back(hs.cols[k], hs.rows[k], 1.0);
  }
  hes_ = patternFromEntries(n, n, entries);
  hes_lower_.resize(hs.nnz());
  hes_upper_.resize(hs.nnz());
  for (int k = 0; k < hs.nnz(); ++k) {
    const int r = hs.rows[k], c = hs.cols[k];
    hes_lower_[k] = findEntry(hes_, r, c);
    hes_upper_[k] = r == c ? -1 : findEntry(hes_, c, r);
  }
  scratch_size_ = std::max(js.nnz(), hs.nnz());
}

void DynamicsView::evalJacobian(const double* z, const KnotContext& ctx, DynamicsData& data,
                                double* scratch, double* values) const {
  dynamics_->jacobian(z, ctx, data, scratch);
  std::fill(values, values + jac_.nonZeros(), 0.0);
  const int n = static_cast<int>(jac_map_.size());
  for (int k = 0; k < n; ++k) values[jac_map_[k]] += scratch[k];
}

void DynamicsView::evalHessian(const double* z, const KnotContext& ctx, DynamicsData& data,
                               const double* weights, double* scratch, double* values) const {
  dynamics_->hessian(z, ctx, data, weights, scratch);
  std::fill(values, values + hes_.nonZeros(), 0.0);
  const int n = static_cast<int>(hes_lower_.size());
  for (int k = 0; k < n; ++k) {
    values[hes_lower_[k]] += scratch[k];
    if (hes_upper_[k] >= 0) values[hes_upper_[k]] += scratch[k];
  }
}

KnotContext stageContext(const IntervalContext& ctx, double c, double h, bool at_end_knot) {
  KnotContext k = at_end_knot ? ctx.end : ctx.start;
  k.t = ctx.start.t + c * h;
  k.t_rel = ctx.start.t_rel + c * h;
  return k;
}

IntervalLayout intervalLayoutOf(const DynamicsView& view) {
  IntervalLayout l;
  l.nx = view.nx();
  l.nu = view.nu();
  l.np = view.np();
  return l;
}

}  // namespace ocelot::integrators
