#include "knot_function.hpp"

#include <algorithm>
#include <utility>

namespace ocelot::walking {

BlockFunction::BlockFunction(std::string name, std::vector<FunctionInput> inputs,
                             std::vector<std::string> output_names)
    : name_(std::move(name)), inputs_(std::move(inputs)), output_names_(std::move(output_names)) {}

void BlockFunction::jacobian(const double* z, const KnotContext& ctx, FunctionData* data,
                             double* values) const {
  auto& d = static_cast<BlockData&>(*data);
  fillJacobian(z, ctx, d);
  for (int k = 0; k < jac_.nnz(); ++k) values[k] = d.J(jac_.rows[k], jac_.cols[k]);
}

void BlockFunction::hessian(const double* z, const KnotContext& ctx, FunctionData* data,
                            const double* weights, double* values) const {
  auto& d = static_cast<BlockData&>(*data);
  fillHessian(z, ctx, weights, d);
  for (int k = 0; k < hes_.nnz(); ++k) values[k] = d.H(hes_.rows[k], hes_.cols[k]);
}

void BlockFunction::addJacobian(int row, const std::vector<int>& cols) {
  for (int c : cols) jac_.add(row, c);
}

void BlockFunction::addHessianLower(const std::vector<int>& set) {
  for (int a : set)
    for (int b : set)
      if (a >= b) hes_.add(a, b);
}

void BlockFunction::addHessianCross(const std::vector<int>& a, const std::vector<int>& b) {
  for (int i : a)
    for (int j : b) hes_.add(std::max(i, j), std::min(i, j));
}

namespace {
void sortUnique(Sparsity& s) {
  std::vector<std::pair<int, int>> e;
  for (int k = 0; k < s.nnz(); ++k) e.emplace_back(s.rows[k], s.cols[k]);
  std::sort(e.begin(), e.end());
  e.erase(std::unique(e.begin(), e.end()), e.end());
  s = Sparsity{};
  for (const auto& [r, c] : e) s.add(r, c);
}
}  // namespace

void BlockFunction::finalizePattern() {
  sortUnique(jac_);
  sortUnique(hes_);
}

std::vector<int> range(int begin, int n) {
  std::vector<int> v(n);
  for (int i = 0; i < n; ++i) v[i] = begin + i;
  return v;
}

std::vector<int> mapColumns(const std::vector<int>& cols, int lo, int hi, int offset) {
  std::vector<int> out;
  for (int c : cols)
    if (c >= lo && c < hi) out.push_back(c - lo + offset);
  return out;
}

std::vector<std::string> xyzNames(const std::string& prefix) {
  return {prefix + "x", prefix + "y", prefix + "z"};
}

RobotStages::RobotStages(std::shared_ptr<const robot::Model> model, Stage stage)
    : q(Eigen::VectorXd::Zero(model->nq())),
      nu(Eigen::VectorXd::Zero(model->nv())),
      model_(std::move(model)),
      stage_(stage),
      data_(*model_),
      q_done_(q),
      nu_done_(nu) {
  q[3] = 1.0;
}

void RobotStages::update() {
  const bool same_q = done_ && q == q_done_;
  if (same_q && (stage_ < Momentum || nu == nu_done_)) return;
  if (!same_q) {
    done_ = false;
    robot::computeKinematics(*model_, data_, q);
    if (stage_ >= Centroidal) robot::computeCentroidal(*model_, data_);
  }
  if (stage_ >= Momentum) robot::computeMomentum(*model_, data_, nu);
  q_done_ = q;
  nu_done_ = nu;
  done_ = true;
}

}  // namespace ocelot::walking
