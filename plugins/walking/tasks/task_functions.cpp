#include "task_functions.hpp"

#include <cstring>

#include "ocelot/walking/variables.hpp"

namespace ocelot::walking::tasks {

// ---- QuadraticResidual --------------------------------------------------------------

QuadraticResidual::QuadraticResidual(std::string name, std::vector<FunctionInput> inputs,
                                     std::vector<ResidualRow> rows,
                                     std::shared_ptr<const std::vector<double>> offsets)
    : name_(std::move(name)),
      inputs_(std::move(inputs)),
      rows_(std::move(rows)),
      offsets_(std::move(offsets)) {
  if (offsets_ && offsets_->size() != rows_.size())
    throw Error("function '" + name_ + "': " + std::to_string(offsets_->size()) + " offsets for " +
                std::to_string(rows_.size()) + " residual rows");
  int n = 0;
  for (const auto& in : inputs_) n += in.size;
  // Jacobian (one row): every column some residual reads, in order.
  std::vector<int> jac_col(n, -1);
  for (const auto& r : rows_)
    for (const auto& [c, a] : r.terms) {
      if (c < 0 || c >= n) throw Error("function '" + name_ + "': residual column out of range");
      if (a != 0.0) jac_col[c] = 0;
    }
  for (int c = 0; c < n; ++c)
    if (jac_col[c] == 0) {
      jac_col[c] = jac_.nnz();
      jac_.add(0, c);
    }
  jac_pos_.resize(rows_.size());
  for (size_t k = 0; k < rows_.size(); ++k)
    for (const auto& [c, a] : rows_[k].terms) jac_pos_[k].push_back(a != 0.0 ? jac_col[c] : -1);
  // Hessian sum_k w_k a_k a_k^T: the lower triangle of every row's outer product.
  std::map<std::pair<int, int>, int> pairs;
  for (const auto& r : rows_)
    for (const auto& [ci, ai] : r.terms)
      for (const auto& [cj, aj] : r.terms)
        if (ci >= cj && ai != 0.0 && aj != 0.0) pairs[{ci, cj}] = 0;
  for (auto& [ij, k] : pairs) {
    k = hes_.nnz();
    hes_.add(ij.first, ij.second);
  }
  for (size_t k = 0; k < rows_.size(); ++k)
    for (const auto& [ci, ai] : rows_[k].terms)
      for (const auto& [cj, aj] : rows_[k].terms)
        if (ci >= cj && ai != 0.0 && aj != 0.0)
          hes_terms_.push_back({pairs.at({ci, cj}), static_cast<int>(k), ai * aj});
}

double QuadraticResidual::residual(int k, const double* z) const {
  double r = offsets_ ? -(*offsets_)[k] : 0.0;
  for (const auto& [c, a] : rows_[k].terms) r += a * z[c];
  return r;
}

double QuadraticResidual::rowWeight(int k, const KnotContext& ctx) const {
  const ResidualRow& r = rows_[k];
  if (r.growth == 0.0) return r.weight;
  const double f = r.growth * ctx.t_rel + 1.0;
  return r.weight * f * f;
}

void QuadraticResidual::evaluate(const double* z, const KnotContext& ctx, FunctionData*,
                                 double* out) const {
  double c = 0.0;
  for (int k = 0; k < numRows(); ++k) {
    const double r = residual(k, z);
    c += 0.5 * rowWeight(k, ctx) * r * r;
  }
  out[0] = c;
}

void QuadraticResidual::jacobian(const double* z, const KnotContext& ctx, FunctionData*,
                                 double* values) const {
  std::fill(values, values + jac_.nnz(), 0.0);
  for (int k = 0; k < numRows(); ++k) {
    const double wr = rowWeight(k, ctx) * residual(k, z);
    const auto& terms = rows_[k].terms;
    for (size_t t = 0; t < terms.size(); ++t)
      if (jac_pos_[k][t] >= 0) values[jac_pos_[k][t]] += wr * terms[t].second;
  }
}

void QuadraticResidual::hessian(const double*, const KnotContext& ctx, FunctionData*,
                                const double* weights, double* values) const {
  std::fill(values, values + hes_.nnz(), 0.0);
  for (const HessianTerm& h : hes_terms_)
    values[h.nz] += weights[0] * rowWeight(h.row, ctx) * h.coeff;
}

// ---- FrameRotationKinematics --------------------------------------------------------

std::vector<FunctionInput> configurationInputs(const robot::Model& model) {
  return {{kBasePosition, 3}, {kBaseQuaternion, 4}, {kJoints, model.numJoints()}};
}

FrameRotationKinematics::FrameRotationKinematics(std::shared_ptr<const robot::Model> model,
                                                 std::vector<robot::FrameIndex> frames)
    : model_(std::move(model)), frames_(std::move(frames)) {
  for (robot::FrameIndex f : frames_) {
    const robot::Dependencies dep = robot::frameRotationDependencies(*model_, f);
    frame_jac_cols_.push_back(dep.jacobian);
    frame_hes_cols_.push_back(dep.hessian);
  }
}

void FrameRotationKinematics::buildPatterns(std::vector<int> entries,
                                            const std::vector<std::vector<bool>>& coupled,
                                            Sparsity& jac, Sparsity& hes) {
  const int nq = model_->nq();
  const int m = numFrames();
  entries_ = std::move(entries);
  std::vector<bool> used(m, false);
  for (int a : entries_) used[a / 9] = true;
  std::vector<bool> in_u(nq, false);
  for (int f = 0; f < m; ++f)
    if (used[f])
      for (int c : frame_jac_cols_[f]) in_u[c] = true;
  columns_.clear();
  column_slot_.assign(nq, -1);
  jac = Sparsity();
  for (int c = 0; c < nq; ++c)
    if (in_u[c]) {
      column_slot_[c] = static_cast<int>(columns_.size());
      columns_.push_back(c);
      jac.add(0, c);
    }
  // Lower triangle of: J_f^T H_ff' J_f' for coupled frames, and the second-order
  // term of every used frame.
  std::vector<std::vector<bool>> h(nq, std::vector<bool>(nq, false));
  auto mark = [&](const std::vector<int>& a, const std::vector<int>& b) {
    for (int i : a)
      for (int j : b) h[std::max(i, j)][std::min(i, j)] = true;
  };
  for (int f = 0; f < m; ++f) {
    if (used[f]) mark(frame_hes_cols_[f], frame_hes_cols_[f]);
    for (int g = 0; g < m; ++g)
      if (coupled[f][g]) mark(frame_jac_cols_[f], frame_jac_cols_[g]);
  }
  hes = Sparsity();
  for (int i = 0; i < nq; ++i)
    for (int j = 0; j <= i; ++j)
      if (h[i][j]) hes.add(i, j);
}

FrameRotationKinematics::Data::Data(const FrameRotationKinematics& k)
    : robot(k.model()),
      q(k.model().nq()),
      last_q(k.model().nq()),
      jacobians(k.numFrames(), Eigen::MatrixXd::Zero(9, k.model().nq())),
      hessian(Eigen::MatrixXd::Zero(k.model().nq(), k.model().nq())),
      lambda(Eigen::VectorXd::Zero(9)),
      jc(Eigen::MatrixXd::Zero(9 * k.numFrames(), static_cast<int>(k.columns().size()))),
      hc(Eigen::MatrixXd::Zero(k.entries().size(), k.entries().size())),
      tmp(Eigen::MatrixXd::Zero(k.entries().size(), static_cast<int>(k.columns().size()))),
      rotations(9 * k.numFrames(), 0.0) {}

void FrameRotationKinematics::update(const double* z, Data& d) const {
  const int nq = model_->nq();
  if (d.valid && std::memcmp(z, d.last_q.data(), sizeof(double) * nq) == 0) return;
  std::copy(z, z + nq, d.q.data());
  d.valid = false;
  robot::computeKinematics(*model_, d.robot, d.q);
  for (int f = 0; f < numFrames(); ++f) {
    const Eigen::Matrix3d R = robot::frameRotation(*model_, d.robot, frames_[f]);
    std::copy(R.data(), R.data() + 9, d.rotations.begin() + 9 * f);  // column-major
  }
  d.last_q = d.q;
  d.valid = true;
}

void FrameRotationKinematics::computeJacobians(Data& d) const {
  const int nu = static_cast<int>(columns_.size());
  for (int f = 0; f < numFrames(); ++f) {
    robot::frameRotationJacobian(*model_, d.robot, frames_[f], d.jacobians[f]);
    for (int a = 0; a < 9; ++a)
      for (int u = 0; u < nu; ++u) d.jc(9 * f + a, u) = d.jacobians[f](a, columns_[u]);
  }
}

void FrameRotationKinematics::accumulateHessian(Data& d, const double* g, double scale,
                                                const Sparsity& hes, double* values) const {
  const int ne = static_cast<int>(entries_.size());
  const int nu = static_cast<int>(columns_.size());
  // tmp = hc jc_E, then (jc_E^T tmp)(u, v) on the pattern.
  for (int l = 0; l < ne; ++l)
    for (int u = 0; u < nu; ++u) {
      double s = 0.0;
      for (int m = 0; m < ne; ++m) s += d.hc(l, m) * d.jc(entries_[m], u);
      d.tmp(l, u) = s;
    }
  for (int k = 0; k < hes.nnz(); ++k) {
    const int u = column_slot_[hes.rows[k]], v = column_slot_[hes.cols[k]];
    if (u < 0 || v < 0) continue;
    double s = 0.0;
    for (int l = 0; l < ne; ++l) s += d.jc(entries_[l], u) * d.tmp(l, v);
    values[k] += scale * s;
  }
  // Second-order kinematics: sum_f d2 vec(R_f) / dq2 weighted by scale * g_f.
  for (int f = 0; f < numFrames(); ++f) {
    bool any = false;
    for (int a = 0; a < 9; ++a) {
      d.lambda[a] = scale * g[9 * f + a];
      any = any || d.lambda[a] != 0.0;
    }
    if (!any) continue;
    robot::frameRotationHessian(*model_, d.robot, frames_[f], d.lambda, d.hessian);
    for (int k = 0; k < hes.nnz(); ++k) values[k] += d.hessian(hes.rows[k], hes.cols[k]);
  }
}

}  // namespace ocelot::walking::tasks
