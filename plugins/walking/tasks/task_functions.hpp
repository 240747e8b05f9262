#pragma once
// The three knot-function shapes every walking task is built from (chain rule
// written once, Crocoddyl's residual -> activation idea):
//
//   QuadraticResidual   1/2 sum_k w_k(t) (a_k . z - b_k)^2 with constant sparse a_k:
//                       contact_centroid, com_velocity, force_regularization,
//                       joint_regularization, point_velocity_control.
//   BlockSum<N, F>      sum_b f(z_b) over small blocks of inputs, each block
//                       differentiated by AD: swing_height, base_angular_velocity.
//   FrameRotationCost   c(R_1(q), ..., R_M(q)) of frame rotations from the robot
//                       library, c by AD and the kinematics by hand (chain rule):
//                       frame_orientation, foot_yaw.
//
// All of them declare exact sparsity patterns at construction and do not
// allocate after createData().
#include <Eigen/Core>
#include <algorithm>
#include <array>
#include <bitset>
#include <map>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ocelot/autodiff.hpp"
#include "ocelot/error.hpp"
#include "ocelot/function.hpp"
#include "ocelot/robot/model.hpp"

namespace ocelot::walking::tasks {

// Position of entry (row, col) of a lower-triangular pattern, or -1.
class HessianIndex {
 public:
  explicit HessianIndex(const Sparsity& s) {
    for (int k = 0; k < s.nnz(); ++k) index_[{s.rows[k], s.cols[k]}] = k;
  }
  int operator()(int i, int j) const {
    if (j > i) std::swap(i, j);
    auto it = index_.find({i, j});
    return it == index_.end() ? -1 : it->second;
  }

 private:
  std::map<std::pair<int, int>, int> index_;
};

// ---- QuadraticResidual --------------------------------------------------------------

struct ResidualRow {
  std::vector<std::pair<int, double>> terms;  // (local input column, coefficient a_kj)
  double weight = 1.0;                        // w_k
  double growth = 0.0;                        // w_k(t) = w_k (growth t_rel + 1)^2, t_rel in s
};

// c(z) = 1/2 sum_k w_k(t_rel) (a_k . z - b_k)^2. The offsets b (one per row) are
// shared with the owning component, which may change them between solves
// (runtime parameters); null means b = 0.
class QuadraticResidual final : public KnotFunction {
 public:
  QuadraticResidual(std::string name, std::vector<FunctionInput> inputs,
                    std::vector<ResidualRow> rows,
                    std::shared_ptr<const std::vector<double>> offsets = nullptr);

  std::string name() const override { return name_; }
  std::vector<FunctionInput> inputs() const override { return inputs_; }
  int outputSize() const override { return 1; }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }
  void evaluate(const double* z, const KnotContext& ctx, FunctionData*, double* out) const override;
  void jacobian(const double* z, const KnotContext& ctx, FunctionData*,
                double* values) const override;
  void hessian(const double* z, const KnotContext& ctx, FunctionData*, const double* weights,
               double* values) const override;

  // Residual k at z and its weight at ctx (for tests and reports).
  double residual(int k, const double* z) const;
  double rowWeight(int k, const KnotContext& ctx) const;
  int numRows() const { return static_cast<int>(rows_.size()); }

 private:
  struct HessianTerm {
    int nz;
    int row;
    double coeff;  // a_ki a_kj
  };
  std::string name_;
  std::vector<FunctionInput> inputs_;
  std::vector<ResidualRow> rows_;
  std::shared_ptr<const std::vector<double>> offsets_;
  std::vector<std::vector<int>> jac_pos_;  // per row, per term: index in jac_
  std::vector<HessianTerm> hes_terms_;
  Sparsity jac_, hes_;
};

// ---- BlockSum -----------------------------------------------------------------------

// c(z) = sum_b f(b, z[blocks[b][0]], ..., z[blocks[b][nb-1]], ctx), with
// `f(int block, const T* zb, const KnotContext&) -> T` a generic callable over the
// AD scalar types and blocks of at most N inputs. The pattern is the union of the
// blocks' structural patterns (detected with ad::Pattern at seeded points).
template <int N, class F>
class BlockSum final : public KnotFunction {
 public:
  BlockSum(std::string name, std::vector<FunctionInput> inputs,
           std::vector<std::vector<int>> blocks, F f)
      : name_(std::move(name)), inputs_(std::move(inputs)), blocks_(std::move(blocks)), f_(f) {
    for (const auto& b : blocks_)
      if (b.empty() || static_cast<int>(b.size()) > N)
        throw Error("function '" + name_ + "': a block has " + std::to_string(b.size()) +
                    " inputs, the supported range is 1.." + std::to_string(N));
    detectSparsity();
  }

  std::string name() const override { return name_; }
  std::vector<FunctionInput> inputs() const override { return inputs_; }
  int outputSize() const override { return 1; }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }

  void evaluate(const double* z, const KnotContext& ctx, FunctionData*,
                double* out) const override {
    double zb[N];
    out[0] = 0.0;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      gather(z, b, zb);
      out[0] += f_(static_cast<int>(b), static_cast<const double*>(zb), ctx);
    }
  }
  void jacobian(const double* z, const KnotContext& ctx, FunctionData*,
                double* values) const override {
    std::fill(values, values + jac_.nnz(), 0.0);
    ad::Jet1<N> zb[N];
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const int nb = static_cast<int>(blocks_[b].size());
      for (int l = 0; l < nb; ++l) zb[l] = ad::Jet1<N>::variable(z[blocks_[b][l]], l, nb);
      const ad::Jet1<N> r = f_(static_cast<int>(b), static_cast<const ad::Jet1<N>*>(zb), ctx);
      for (int l = 0; l < nb; ++l)
        if (jac_pos_[b][l] >= 0) values[jac_pos_[b][l]] += r.grad(l);
    }
  }
  void hessian(const double* z, const KnotContext& ctx, FunctionData*, const double* weights,
               double* values) const override {
    std::fill(values, values + hes_.nnz(), 0.0);
    if (weights[0] == 0.0) return;
    ad::Jet2<N> zb[N];
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const int nb = static_cast<int>(blocks_[b].size());
      for (int l = 0; l < nb; ++l) zb[l] = ad::Jet2<N>::variable(z[blocks_[b][l]], l, nb);
      const ad::Jet2<N> r = f_(static_cast<int>(b), static_cast<const ad::Jet2<N>*>(zb), ctx);
      for (int l = 0, k = 0; l < nb; ++l)
        for (int m = 0; m <= l; ++m, ++k)
          if (hes_pos_[b][k] >= 0) values[hes_pos_[b][k]] += weights[0] * r.hess(l, m);
    }
  }

 private:
  void gather(const double* z, size_t b, double* zb) const {
    for (size_t l = 0; l < blocks_[b].size(); ++l) zb[l] = z[blocks_[b][l]];
  }
  void detectSparsity() {
    int n = 0;
    for (const auto& in : inputs_) n += in.size;
    std::vector<bool> jac(n, false);
    std::vector<std::vector<std::bitset<N>>> local(blocks_.size());
    std::vector<std::bitset<N>> local_dep(blocks_.size());
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> dist(0.1, 0.9);
    KnotContext ctx;
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const int nb = static_cast<int>(blocks_[b].size());
      local[b].assign(nb, {});
      for (int trial = 0; trial < 3; ++trial) {
        ad::Pattern<N> zb[N];
        for (int l = 0; l < nb; ++l) zb[l] = ad::Pattern<N>::variable(dist(rng), l, nb);
        const ad::Pattern<N> r =
            f_(static_cast<int>(b), static_cast<const ad::Pattern<N>*>(zb), ctx);
        local_dep[b] |= r.dep;
        for (int l = 0; l < nb; ++l) local[b][l] |= r.hess[l];
      }
      for (int l = 0; l < nb; ++l)
        if (local_dep[b][l]) jac[blocks_[b][l]] = true;
    }
    std::vector<int> jac_col(n, -1);
    for (int c = 0; c < n; ++c)
      if (jac[c]) {
        jac_col[c] = jac_.nnz();
        jac_.add(0, c);
      }
    // Hessian: global pairs, sorted for a deterministic pattern.
    std::map<std::pair<int, int>, int> pairs;
    for (size_t b = 0; b < blocks_.size(); ++b)
      for (size_t l = 0; l < blocks_[b].size(); ++l)
        for (size_t m = 0; m <= l; ++m)
          if (local[b][l][m]) {
            int i = blocks_[b][l], j = blocks_[b][m];
            if (j > i) std::swap(i, j);
            pairs[{i, j}] = 0;
          }
    for (auto& [ij, k] : pairs) {
      k = hes_.nnz();
      hes_.add(ij.first, ij.second);
    }
    jac_pos_.resize(blocks_.size());
    hes_pos_.resize(blocks_.size());
    for (size_t b = 0; b < blocks_.size(); ++b) {
      const int nb = static_cast<int>(blocks_[b].size());
      for (int l = 0; l < nb; ++l)
        jac_pos_[b].push_back(local_dep[b][l] ? jac_col[blocks_[b][l]] : -1);
      for (int l = 0; l < nb; ++l)
        for (int m = 0; m <= l; ++m) {
          int i = blocks_[b][l], j = blocks_[b][m];
          if (j > i) std::swap(i, j);
          hes_pos_[b].push_back(local[b][l][m] ? pairs.at({i, j}) : -1);
        }
    }
  }

  std::string name_;
  std::vector<FunctionInput> inputs_;
  std::vector<std::vector<int>> blocks_;
  F f_;
  std::vector<std::vector<int>> jac_pos_, hes_pos_;
  Sparsity jac_, hes_;
};

template <int N, class F>
KnotFunctionPtr makeBlockSum(std::string name, std::vector<FunctionInput> inputs,
                             std::vector<std::vector<int>> blocks, F f) {
  return std::make_shared<BlockSum<N, F>>(std::move(name), std::move(inputs), std::move(blocks),
                                          std::move(f));
}

// ---- FrameRotationCost --------------------------------------------------------------

// Inputs [base (3), base_q (4), joints (n)], i.e. the local vector is q.
std::vector<FunctionInput> configurationInputs(const robot::Model& model);

// What FrameRotationCost needs that does not depend on c: frames, their
// structural columns, and the per-knot buffers.
class FrameRotationKinematics {
 public:
  FrameRotationKinematics(std::shared_ptr<const robot::Model> model,
                          std::vector<robot::FrameIndex> frames);

  class Data : public FunctionData {
   public:
    explicit Data(const FrameRotationKinematics& k);
    robot::Data robot;
    Eigen::VectorXd q, last_q;
    bool valid = false;
    std::vector<Eigen::MatrixXd> jacobians;  // per frame 9 x nq
    Eigen::MatrixXd hessian;                 // nq x nq
    Eigen::VectorXd lambda;                  // 9
    Eigen::MatrixXd jc;                      // 9M x |U|: jacobians on the used columns
    Eigen::MatrixXd hc;                      // E x E: Hessian of c in the entries it reads
    Eigen::MatrixXd tmp;                     // E x |U|
    std::vector<double> rotations;           // 9M, column-major per frame
  };

  const robot::Model& model() const { return *model_; }
  int numFrames() const { return static_cast<int>(frames_.size()); }
  const std::vector<int>& columns() const { return columns_; }  // U, sorted
  // Entries E of the stacked rotations (9 per frame) that c reads, sorted.
  const std::vector<int>& entries() const { return entries_; }
  // Kinematics at q = z (cached: recomputed only when z changes); fills rotations.
  void update(const double* z, Data& d) const;
  void computeJacobians(Data& d) const;  // fills jacobians and jc
  // Pattern of c(R(q)) from the frames' structural columns, given the entries of R
  // c reads and which frame pairs its Hessian in R couples. Sets entries() and
  // columns() (the columns of the frames c reads).
  void buildPatterns(std::vector<int> entries, const std::vector<std::vector<bool>>& coupled,
                     Sparsity& jac, Sparsity& hes);
  // values[k] += scale * (J_E^T hc J_E)(i, j) + sum_f scale * d2 R_f / dq2 [g_f] (i, j)
  // over the pattern `hes`; g (9M, zero outside E) is the gradient of c in R.
  void accumulateHessian(Data& d, const double* g, double scale, const Sparsity& hes,
                         double* values) const;

 private:
  std::shared_ptr<const robot::Model> model_;
  std::vector<robot::FrameIndex> frames_;
  std::vector<std::vector<int>> frame_jac_cols_, frame_hes_cols_;
  std::vector<int> columns_;
  std::vector<int> entries_;
  std::vector<int> column_slot_;  // q column -> position in columns_, or -1
};

// c(R_1(q) ... R_M(q)) with `c(const T* R /*9M, column-major per frame*/) -> T`.
template <int M, class F>
class FrameRotationCost final : public KnotFunction {
  static constexpr int kN = 9 * M;

 public:
  FrameRotationCost(std::string name, std::shared_ptr<const robot::Model> model,
                    std::vector<robot::FrameIndex> frames, F c,
                    const std::vector<double>& sample_rotations)
      : name_(std::move(name)), kin_(model, std::move(frames)), c_(std::move(c)) {
    if (kin_.numFrames() != M) throw Error("function '" + name_ + "': wrong number of frames");
    inputs_ = configurationInputs(*model);
    // Which entries of R c reads and which frame pairs it couples, from its structural
    // Hessian at a sample point.
    ad::Pattern<kN> r[kN];
    for (int i = 0; i < kN; ++i) r[i] = ad::Pattern<kN>::variable(sample_rotations[i], i, kN);
    const ad::Pattern<kN> out = c_(static_cast<const ad::Pattern<kN>*>(r));
    std::vector<std::vector<bool>> coupled(M, std::vector<bool>(M, false));
    std::vector<int> entries;
    for (int a = 0; a < kN; ++a) {
      if (out.dep[a]) entries.push_back(a);
      for (int b = 0; b < kN; ++b)
        if (out.hess[a][b]) coupled[a / 9][b / 9] = true;
    }
    kin_.buildPatterns(entries, coupled, jac_, hes_);
  }

  std::string name() const override { return name_; }
  std::vector<FunctionInput> inputs() const override { return inputs_; }
  int outputSize() const override { return 1; }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<FrameRotationKinematics::Data>(kin_);
  }

  void evaluate(const double* z, const KnotContext&, FunctionData* data,
                double* out) const override {
    auto& d = static_cast<FrameRotationKinematics::Data&>(*data);
    kin_.update(z, d);
    out[0] = c_(static_cast<const double*>(d.rotations.data()));
  }
  void jacobian(const double* z, const KnotContext&, FunctionData* data,
                double* values) const override {
    auto& d = prepare(z, data);
    const ad::Jet1<kN> c = costInRotations<ad::Jet1<kN>>(d);
    // d c / d q_U = g^T jc; the Jacobian pattern is U in order.
    const std::vector<int>& e = kin_.entries();
    const int nu = static_cast<int>(kin_.columns().size());
    for (int u = 0; u < nu; ++u) {
      double s = 0.0;
      for (size_t l = 0; l < e.size(); ++l) s += c.grad(l) * d.jc(e[l], u);
      values[u] = s;
    }
  }
  void hessian(const double* z, const KnotContext&, FunctionData* data, const double* weights,
               double* values) const override {
    std::fill(values, values + hes_.nnz(), 0.0);
    if (weights[0] == 0.0) return;
    auto& d = prepare(z, data);
    const ad::Jet2<kN> c = costInRotations<ad::Jet2<kN>>(d);
    const std::vector<int>& e = kin_.entries();
    double g[kN] = {};
    for (size_t l = 0; l < e.size(); ++l) {
      g[e[l]] = c.grad(l);
      for (size_t m = 0; m < e.size(); ++m) d.hc(l, m) = c.hess(l, m);
    }
    kin_.accumulateHessian(d, g, weights[0], hes_, values);
  }

 private:
  FrameRotationKinematics::Data& prepare(const double* z, FunctionData* data) const {
    auto& d = static_cast<FrameRotationKinematics::Data&>(*data);
    kin_.update(z, d);
    kin_.computeJacobians(d);
    return d;
  }
  // c with AD over the entries it reads only (the others enter as constants).
  template <class J>
  J costInRotations(const FrameRotationKinematics::Data& d) const {
    const std::vector<int>& e = kin_.entries();
    const int ne = static_cast<int>(e.size());
    J r[kN];
    for (int i = 0; i < kN; ++i) r[i] = J(d.rotations[i]);
    for (int l = 0; l < ne; ++l) r[e[l]] = J::variable(d.rotations[e[l]], l, ne);
    return c_(static_cast<const J*>(r));
  }

  std::string name_;
  FrameRotationKinematics kin_;
  F c_;
  std::vector<FunctionInput> inputs_;
  Sparsity jac_, hes_;
};

template <int M, class F>
KnotFunctionPtr makeFrameRotationCost(std::string name, std::shared_ptr<const robot::Model> model,
                                      std::vector<robot::FrameIndex> frames, F c,
                                      const std::vector<double>& sample_rotations) {
  return std::make_shared<FrameRotationCost<M, F>>(
      std::move(name), std::move(model), std::move(frames), std::move(c), sample_rotations);
}

}  // namespace ocelot::walking::tasks
