#pragma once
// Where every variable, row and derivative nonzero of a stage-structured NLP
// lands in the dense per-knot blocks the Riccati recursion works on. Built once
// per NLP structure from SparseNlp::stageStructure() and the sparsity patterns,
// which it checks against the structure (naming the first entry that couples
// what the structure says is apart).
//
// Per knot k (N + 1 knots) with z_k = [x_k, u_k] (nz = nx + nu) and the
// global parameters p (np):
//   hessian_knot(k)     nz x nz   Hessian of the Lagrangian over z_k (full, symmetric)
//   hessian_cross(k)    nz x nz   over (z_{k+1}, z_k), k < N (only when `cross_coupling`)
//   hessian_param(k)    np x nz   over (p, z_k)
//   hessian_params()    np x np
//   defect_jacobian(k)  nx x (2 nz + np), columns [z_k | z_{k+1} | p], k < N
//   path_jacobian(k)    m_k x (nz + np), columns [z_k | p], for the m_k path rows of knot k
// All blocks live in one column-major array; `scatterJacobian`/`scatterHessian`
// add the NLP's coordinate values into it through maps computed once.
#include <Eigen/Core>
#include <string>
#include <vector>

#include "ocelot/nlp.hpp"

namespace ocelot::riccati {

enum class RowKind : unsigned char { Initial, Defect, Path };

class StageLayout {
 public:
  // Throws ocelot::Error when the NLP has no stage structure or its patterns
  // do not respect it.
  explicit StageLayout(const SparseNlp& nlp);

  int N = 0;  // intervals
  int nx = 0, nu = 0, np = 0;
  int nz() const { return nx + nu; }
  int numKnots() const { return N + 1; }
  int numVariables() const { return num_variables_; }
  int numRows() const { return num_rows_; }
  // The Hessian has entries between neighbouring knots (e.g. RK4 with a
  // control interpolated over the interval).
  bool cross_coupling = false;

  // Variables: NLP index of knot k's local index l (0..nz-1) and of parameter i.
  int variable(int k, int l) const { return knot_vars_[k * nz() + l]; }
  int parameterVariable(int i) const { return parameters_[i]; }
  // For NLP variable v: its knot (or -1 for a parameter) and local index.
  int variableKnot(int v) const { return var_knot_[v]; }
  int variableLocal(int v) const { return var_local_[v]; }

  // Rows.
  RowKind rowKind(int j) const { return row_kind_[j]; }
  int rowStage(int j) const { return row_stage_[j]; }  // interval or knot
  int rowLocal(int j) const { return row_local_[j]; }
  int defectRow(int k, int i) const { return defect_first_row_[k] + i; }
  const std::vector<int>& pathRows(int k) const { return path_rows_[k]; }
  int numPathRows(int k) const { return static_cast<int>(path_rows_[k].size()); }
  // Initial-state rows: for each state of knot 0, its row or -1 when free.
  int initialRowOfState(int i) const { return initial_row_of_state_[i]; }

  // Block storage.
  int numBlockValues() const { return num_values_; }
  using Map = Eigen::Map<Eigen::MatrixXd>;
  using ConstMap = Eigen::Map<const Eigen::MatrixXd>;
  Map hessianKnot(double* v, int k) const { return {v + hk_[k], nz(), nz()}; }
  Map hessianCross(double* v, int k) const { return {v + hc_[k], nz(), nz()}; }
  Map hessianParam(double* v, int k) const { return {v + hp_[k], np, nz()}; }
  Map hessianParams(double* v) const { return {v + hpp_, np, np}; }
  Map defectJacobian(double* v, int k) const { return {v + jd_[k], nx, 2 * nz() + np}; }
  Map pathJacobian(double* v, int k) const { return {v + jp_[k], numPathRows(k), nz() + np}; }
  ConstMap hessianKnot(const double* v, int k) const { return {v + hk_[k], nz(), nz()}; }
  ConstMap hessianCross(const double* v, int k) const { return {v + hc_[k], nz(), nz()}; }
  ConstMap hessianParam(const double* v, int k) const { return {v + hp_[k], np, nz()}; }
  ConstMap hessianParams(const double* v) const { return {v + hpp_, np, np}; }
  ConstMap defectJacobian(const double* v, int k) const { return {v + jd_[k], nx, 2 * nz() + np}; }
  ConstMap pathJacobian(const double* v, int k) const {
    return {v + jp_[k], numPathRows(k), nz() + np};
  }

  // Sparse view of a path row's Jacobian: its nonzero columns within [z_k | p].
  const std::vector<int>& pathRowColumns(int j) const { return path_row_cols_[j]; }

  // Zero the Jacobian (resp. Hessian) blocks, then add the NLP's values.
  void scatterJacobian(const double* jac_values, double* blocks) const;
  void scatterHessian(const double* hess_values, double* blocks) const;
  void zeroHessian(double* blocks) const;

 private:
  int num_variables_ = 0, num_rows_ = 0, num_values_ = 0;
  std::vector<int> knot_vars_, parameters_;
  std::vector<int> var_knot_, var_local_;
  std::vector<RowKind> row_kind_;
  std::vector<int> row_stage_, row_local_, defect_first_row_;
  std::vector<std::vector<int>> path_rows_;
  std::vector<std::vector<int>> path_row_cols_;  // by NLP row (empty for other rows)
  std::vector<int> initial_row_of_state_;
  std::vector<int> hk_, hc_, hp_, jd_, jp_;
  int hpp_ = 0;
  int jac_begin_ = 0, jac_end_ = 0, hess_begin_ = 0, hess_end_ = 0;
  std::vector<int> jac_target_;                 // -1: initial-state row (value 1, not stored)
  std::vector<int> hess_target_, hess_mirror_;  // mirror -1 on the diagonal
};

}  // namespace ocelot::riccati
