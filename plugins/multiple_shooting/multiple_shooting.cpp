// Direct multiple shooting with a fixed step: states and controls at every
// knot, one integrator defect per interval, path constraints at the selected
// knots, costs summed over the knots with the step as quadrature weight.
//
// NLP variables: [x_0 u_0 | x_1 u_1 | ... | x_N u_N | p]. Constraint rows:
// the initial-state rows, then per knot k the defect of interval k-1 (k > 0)
// followed by the path constraints at k; stageStructure() says so. The Jacobian and the Hessian of
// the Lagrangian are assembled from the plugins' sparse blocks through index maps computed once;
// evaluation does not allocate. With several evaluation threads the knots are evaluated in parallel
// (oneTBB) into their own buffers and summed in a fixed order, so the values do not depend on the
// thread count.
#include <tbb/parallel_for.h>
#include <tbb/task_arena.h>

#include <algorithm>
#include <cmath>
#include <map>
#include <unordered_map>

#include "ocelot/bound_function.hpp"
#include "ocelot/error.hpp"
#include "ocelot/plugin.hpp"

namespace ocelot {
namespace {

enum class Quadrature { Trapezoidal, LeftRectangle };

// Assigns an index to each distinct lower-triangular (row, col) of the Hessian.
class HessianIndex {
 public:
  int add(int r, int c) {
    if (c > r) std::swap(r, c);
    const long long key = (static_cast<long long>(r) << 32) | static_cast<unsigned>(c);
    auto [it, inserted] = index_.emplace(key, static_cast<int>(rows.size()));
    if (inserted) {
      rows.push_back(r);
      cols.push_back(c);
    }
    return it->second;
  }
  std::vector<int> rows, cols;

 private:
  std::unordered_map<long long, int> index_;
};

class MultipleShootingNlp final : public TranscribedNlp {
 public:
  MultipleShootingNlp(std::shared_ptr<const OcpProblem> problem, Quadrature quadrature,
                      bool linear_extrapolation, bool drop_fixed_initial_constraints)
      : problem_(std::move(problem)),
        quadrature_(quadrature),
        linear_extrapolation_(linear_extrapolation),
        drop_fixed_initial_constraints_(drop_fixed_initial_constraints) {
    const OcpProblem& P = *problem_;
    const VariableLayout& L = P.layout;
    nx_ = L.numStates();
    nu_ = L.numControls();
    np_ = L.numParameters();
    N_ = P.horizon.intervals;
    K_ = N_ + 1;
    stride_ = nx_ + nu_;
    n_ = K_ * stride_ + np_;
    t0_ = P.horizon.start_time;
    x0_hat_ = P.initial_state;
    if (!P.horizon.final_time_variable.empty())
      tf_index_ = knotToNlp(0, L.get(P.horizon.final_time_variable).offset);
    buildVariables();
    buildConstraints();
    buildCosts();
    structure_.hess_rows = hidx_.rows;
    structure_.hess_cols = hidx_.cols;
    hess_values_.assign(hidx_.rows.size(), 0.0);
    z_.assign(L.knotSize(), 0.0);
    interval_work_.resize(N_);
    for (IntervalWork& iw : interval_work_) {
      iw.w.assign(P.integrator->intervalLayout().size(), 0.0);
      iw.jac.assign(P.integrator->defectJacobianSparsity().nnz(), 0.0);
      iw.hes.assign(
          P.integrator->providesExactHessian() ? P.integrator->defectHessianSparsity().nnz() : 0,
          0.0);
    }
    knot_cons_.resize(K_);
    for (size_t t = 0; t < cons_.size(); ++t) {
      cons_[t].active.assign(cons_[t].knots.size(), 0);
      for (size_t j = 0; j < cons_[t].knots.size(); ++j)
        knot_cons_[cons_[t].knots[j]].push_back({static_cast<int>(t), static_cast<int>(j)});
    }
    g_work_.assign(structure_.num_constraints, 0.0);
  }

  // ---- SparseNlp -------------------------------------------------------------------------
  const NlpStructure& structure() const override { return structure_; }

  void bounds(double* xl, double* xu, double* gl, double* gu) const override {
    std::copy(x_lower_.begin(), x_lower_.end(), xl);
    std::copy(x_upper_.begin(), x_upper_.end(), xu);
    std::copy(g_lower_.begin(), g_lower_.end(), gl);
    std::copy(g_upper_.begin(), g_upper_.end(), gu);
    // Initial-state rows follow the current initial state.
    for (size_t r = 0; r < init_states_.size(); ++r) gl[r] = gu[r] = x0_hat_[init_states_[r]];
  }

  void initialGuess(double* x) const override { std::copy(guess_.begin(), guess_.end(), x); }
  bool hasExactHessian() const override { return problem_->integrator->providesExactHessian(); }

  bool objective(const double* x, double& f) override {
    refreshContexts();
    forEachKnot([&](int k) {
      for (auto& c : costs_) {
        if (c.quad[k] == 0.0) continue;
        auto& d = c.data[k];
        gatherKnot(x, k, c.bound, d.z.data());
        c.bound.function->evaluate(d.z.data(), ctx_[k], d.data.get(), d.out.data());
      }
    });
    // Summed in a fixed order, whatever the thread count.
    f = 0.0;
    for (auto& c : costs_) {
      for (int k = 0; k < K_; ++k) {
        const double q = c.quad[k];
        if (q == 0.0) continue;
        const double v = c.data[k].out[0];
        if (!std::isfinite(v)) return fault("cost", c.owner, c.bound, k, 0);
        f += (c.mayer ? q : q * step(x)) * weightAt(c, k) * v;
      }
    }
    return true;
  }

  bool gradient(const double* x, double* grad) override {
    refreshContexts();
    forEachKnot([&](int k) {
      for (auto& c : costs_) {
        if (c.quad[k] == 0.0) continue;
        auto& d = c.data[k];
        gatherKnot(x, k, c.bound, d.z.data());
        c.bound.function->jacobian(d.z.data(), ctx_[k], d.data.get(), d.jac.data());
        if (tf_index_ >= 0 && !c.mayer)
          c.bound.function->evaluate(d.z.data(), ctx_[k], d.data.get(), d.out.data());
      }
    });
    std::fill(grad, grad + n_, 0.0);
    const double h = step(x);
    for (auto& c : costs_) {
      const Sparsity& J = c.bound.function->jacobianSparsity();
      for (int k = 0; k < K_; ++k) {
        const double q = c.quad[k];
        if (q == 0.0) continue;
        auto& d = c.data[k];
        const double scale = c.mayer ? q * weightAt(c, k) : q * h * weightAt(c, k);
        for (int e = 0; e < J.nnz(); ++e) {
          if (!std::isfinite(d.jac[e])) return fault("cost gradient", c.owner, c.bound, k, 0);
          grad[knotToNlp(k, c.bound.input_index[J.cols[e]])] += scale * d.jac[e];
        }
        if (tf_index_ >= 0 && !c.mayer) grad[tf_index_] += q * weightAt(c, k) * d.out[0] / N_;
      }
    }
    return true;
  }

  bool constraints(const double* x, double* g) override {
    refreshContexts();
    for (size_t r = 0; r < init_states_.size(); ++r) g[r] = x[init_states_[r]];
    forEachKnot([&](int k) {
      if (k < N_) {
        IntervalWork& iw = interval_work_[k];
        gatherInterval(x, k, iw.w);
        problem_->integrator->defect(iw.w.data(), ictx_[k], *interval_data_[k], g + defect_row_[k]);
      }
      for (const auto& [t, j] : knot_cons_[k]) {
        auto& c = cons_[t];
        auto& d = c.data[j];
        gatherKnot(x, k, c.bound, d.z.data());
        c.bound.function->evaluate(d.z.data(), ctx_[k], d.data.get(), g + c.rows[j]);
      }
    });
    for (int k = 0; k < N_; ++k)
      for (int i = 0; i < nx_; ++i)
        if (!std::isfinite(g[defect_row_[k] + i])) {
          error_ = "integrator defect of interval " + std::to_string(k) + " is not finite at " +
                   problem_->dynamics->rowName(i);
          return false;
        }
    for (auto& c : cons_)
      for (size_t j = 0; j < c.knots.size(); ++j)
        for (int r = 0; r < c.m; ++r)
          if (!std::isfinite(g[c.rows[j] + r]))
            return fault("constraint", c.owner, c.bound, c.knots[j], r);
    return true;
  }

  bool jacobian(const double* x, double* values) override {
    refreshContexts();
    // Values go to the offsets recorded when the pattern was laid out knot by knot.
    for (size_t r = 0; r < init_states_.size(); ++r) values[r] = 1.0;
    const double inv_n = 1.0 / N_;
    forEachKnot([&](int k) {
      if (k < N_) {
        IntervalWork& iw = interval_work_[k];
        gatherInterval(x, k, iw.w);
        problem_->integrator->defectJacobian(iw.w.data(), ictx_[k], *interval_data_[k],
                                             iw.jac.data());
        double* v = values + defect_jac_offset_[k];
        for (size_t e = 0; e < defect_jac_keep_.size(); ++e) {
          const double val = iw.jac[defect_jac_keep_[e]];
          v[e] = defect_jac_is_h_[e] ? val * inv_n : val;
        }
      }
      for (const auto& [t, j] : knot_cons_[k]) {
        auto& c = cons_[t];
        auto& d = c.data[j];
        gatherKnot(x, k, c.bound, d.z.data());
        c.bound.function->jacobian(d.z.data(), ctx_[k], d.data.get(), values + c.jac_offset[j]);
      }
    });
    for (auto& c : cons_) {
      const int nnz = c.bound.function->jacobianSparsity().nnz();
      for (size_t j = 0; j < c.knots.size(); ++j) {
        const double* v = values + c.jac_offset[j];
        for (int e = 0; e < nnz; ++e)
          if (!std::isfinite(v[e]))
            return fault("constraint Jacobian", c.owner, c.bound, c.knots[j], 0);
      }
    }
    return true;
  }

  bool hessian(const double* x, double obj_factor, const double* lambda, double* values) override {
    refreshContexts();
    const double h = step(x);
    const double inv_n = 1.0 / N_;
    // Each knot's blocks into their own buffers; then added in a fixed order.
    forEachKnot([&](int k) {
      if (k < N_) {
        IntervalWork& iw = interval_work_[k];
        gatherInterval(x, k, iw.w);
        problem_->integrator->defectHessian(iw.w.data(), ictx_[k], *interval_data_[k],
                                            lambda + defect_row_[k], iw.hes.data());
      }
      for (const auto& [t, j] : knot_cons_[k]) {
        auto& c = cons_[t];
        auto& d = c.data[j];
        c.active[j] = false;
        for (int r = 0; r < c.m; ++r) c.active[j] = c.active[j] || lambda[c.rows[j] + r] != 0.0;
        if (!c.active[j] || c.hes_map[j].empty()) continue;
        gatherKnot(x, k, c.bound, d.z.data());
        c.bound.function->hessian(d.z.data(), ctx_[k], d.data.get(), lambda + c.rows[j],
                                  d.hes.data());
      }
      if (obj_factor == 0.0) return;
      for (auto& c : costs_) {
        const double q = c.quad[k];
        if (q == 0.0) continue;
        auto& d = c.data[k];
        gatherKnot(x, k, c.bound, d.z.data());
        const double scale = obj_factor * (c.mayer ? q : q * h) * weightAt(c, k);
        if (!c.hes_map[k].empty()) {
          d.weights[0] = scale;
          c.bound.function->hessian(d.z.data(), ctx_[k], d.data.get(), d.weights.data(),
                                    d.hes.data());
        }
        if (tf_index_ >= 0 && !c.mayer)
          c.bound.function->jacobian(d.z.data(), ctx_[k], d.data.get(), d.jac.data());
      }
    });
    std::fill(values, values + hidx_.rows.size(), 0.0);
    for (int k = 0; k < N_; ++k) {
      const auto& map = defect_hes_map_[k];
      const std::vector<double>& hes = interval_work_[k].hes;
      for (size_t e = 0; e < map.size(); ++e)
        if (map[e] >= 0) values[map[e]] += hes[e] * defect_hes_scale_[e];
    }
    for (auto& c : cons_) {
      for (size_t j = 0; j < c.knots.size(); ++j) {
        if (!c.active[j] || c.hes_map[j].empty()) continue;
        const auto& map = c.hes_map[j];
        for (size_t e = 0; e < map.size(); ++e) values[map[e]] += c.data[j].hes[e];
      }
    }
    if (obj_factor != 0.0) {
      for (auto& c : costs_) {
        const Sparsity& J = c.bound.function->jacobianSparsity();
        for (int k = 0; k < K_; ++k) {
          if (c.quad[k] == 0.0) continue;
          auto& d = c.data[k];
          if (!c.hes_map[k].empty()) {
            const auto& map = c.hes_map[k];
            for (size_t e = 0; e < map.size(); ++e) values[map[e]] += d.hes[e];
          }
          if (tf_index_ >= 0 && !c.mayer) {
            // d^2/dT dz of q (T/N) w L(z): q w grad L / N.
            const double s = obj_factor * c.quad[k] * weightAt(c, k) * inv_n;
            for (int e = 0; e < J.nnz(); ++e) values[c.tf_map[k][e]] += s * d.jac[e];
          }
        }
      }
    }
    for (size_t e = 0; e < hidx_.rows.size(); ++e)
      if (!std::isfinite(values[e])) {
        error_ = "Hessian entry " + variableName(hidx_.rows[e]) + " x " +
                 variableName(hidx_.cols[e]) + " is not finite";
        return false;
      }
    return true;
  }

  void setEvaluationThreads(int threads) override {
    threads = std::max(1, threads);
    if (threads == threads_) return;
    threads_ = threads;
    arena_.reset();
    if (threads > 1) arena_ = std::make_unique<tbb::task_arena>(threads);
  }

  std::string variableName(int i) const override {
    if (i >= K_ * stride_)
      return "parameter " + problem_->layout.componentName(nx_ + nu_ + i - K_ * stride_);
    return "knot " + std::to_string(i / stride_) + ", " +
           problem_->layout.componentName(i % stride_);
  }

  std::string constraintName(int j) const override {
    const RowInfo& r = row_info_.at(j);
    switch (r.type) {
      case RowInfo::Initial:
        return "initial state " + problem_->layout.componentName(r.index);
      case RowInfo::Defect:
        return "integrator defect, interval " + std::to_string(r.knot) + " (knots " +
               std::to_string(r.knot) + "-" + std::to_string(r.knot + 1) + "), " +
               problem_->dynamics->rowName(r.index);
      case RowInfo::Path: {
        const ConstraintBlock& c = cons_[r.term];
        return "plugin '" + c.owner + "' (" + c.bound.function->name() + "), knot " +
               std::to_string(r.knot) + ", row '" + c.bound.function->outputName(r.index) + "'";
      }
    }
    return "?";
  }

  const std::string& lastError() const override { return error_; }
  const StageStructure* stageStructure() const override { return &stages_; }

  // ---- TranscribedNlp ---------------------------------------------------------------------
  const OcpProblem& problem() const override { return *problem_; }
  int numKnots() const override { return K_; }

  void knotVector(const double* x, int k, double* z) const override {
    std::copy(x + k * stride_, x + (k + 1) * stride_, z);
    std::copy(x + K_ * stride_, x + n_, z + stride_);
  }

  double knotTime(const double* x, int k) const override { return t0_ + k * step(x); }
  void setStartTime(double t0) override { t0_ = t0; }
  double startTime() const override { return t0_; }
  void setInitialState(const double* x0) override {
    std::copy(x0, x0 + nx_, x0_hat_.begin());
    std::copy(x0, x0 + nx_, guess_.begin());
  }
  void setInitialGuess(const std::vector<double>& x) override {
    if (static_cast<int>(x.size()) != n_) throw Error("initial guess has the wrong size");
    guess_ = x;
  }

  PrimalDual shift(const PrimalDual& p, int s) const override {
    PrimalDual out;
    out.x.assign(n_, 0.0);
    for (int k = 0; k < K_; ++k) {
      const int src = k + s;
      for (int i = 0; i < stride_; ++i) {
        double v;
        if (src <= N_) {
          v = p.x[src * stride_ + i];
        } else if (linear_extrapolation_ && N_ >= 1) {
          const double last = p.x[N_ * stride_ + i], prev = p.x[(N_ - 1) * stride_ + i];
          v = last + (src - N_) * (last - prev);
        } else {
          v = p.x[N_ * stride_ + i];
        }
        out.x[k * stride_ + i] = v;
      }
    }
    std::copy(p.x.begin() + K_ * stride_, p.x.end(), out.x.begin() + K_ * stride_);
    // Keep the extrapolated point inside the bounds.
    for (int i = 0; i < n_; ++i) out.x[i] = std::min(std::max(out.x[i], x_lower_[i]), x_upper_[i]);
    if (!p.hasMultipliers()) return out;
    out.lambda.assign(structure_.num_constraints, 0.0);
    for (int j = 0; j < structure_.num_constraints; ++j) {
      const RowInfo& r = row_info_[j];
      if (r.type == RowInfo::Initial) {
        out.lambda[j] = p.lambda[j];
        continue;
      }
      const auto& rows = slot_rows_.at(r.slot);
      int src = r.knot + s;
      while (src >= static_cast<int>(rows.size()) || rows[src] < 0) {
        if (--src < r.knot) break;
      }
      out.lambda[j] = (src >= r.knot && src < static_cast<int>(rows.size()) && rows[src] >= 0)
                          ? p.lambda[rows[src]]
                          : p.lambda[j];
    }
    auto shiftBound = [&](const std::vector<double>& in, std::vector<double>& o) {
      o.assign(n_, 0.0);
      for (int k = 0; k < K_; ++k) {
        const int src = std::min(k + s, N_);
        for (int i = 0; i < stride_; ++i) o[k * stride_ + i] = in[src * stride_ + i];
      }
      std::copy(in.begin() + K_ * stride_, in.end(), o.begin() + K_ * stride_);
    };
    shiftBound(p.z_lower, out.z_lower);
    shiftBound(p.z_upper, out.z_upper);
    return out;
  }

  std::vector<InitialStateRow> initialStateRows() const override {
    std::vector<InitialStateRow> rows(init_states_.size());
    for (size_t r = 0; r < init_states_.size(); ++r)
      rows[r] = {static_cast<int>(r), init_states_[r]};
    return rows;
  }

  Violation maxViolation(const double* x) override {
    Violation v;
    for (int i = 0; i < n_; ++i) {
      const double e = std::max(x_lower_[i] - x[i], x[i] - x_upper_[i]);
      if (e > v.value) {
        v.value = e;
        v.where = "bound of " + variableName(i);
      }
    }
    if (!constraints(x, g_work_.data())) {
      v.value = INFINITY;
      v.where = error_;
      return v;
    }
    std::vector<double> gl(structure_.num_constraints), gu(structure_.num_constraints);
    std::vector<double> xl(n_), xu(n_);
    bounds(xl.data(), xu.data(), gl.data(), gu.data());
    for (int j = 0; j < structure_.num_constraints; ++j) {
      const double e = std::max(gl[j] - g_work_[j], g_work_[j] - gu[j]);
      if (e > v.value) {
        v.value = e;
        v.where = constraintName(j);
      }
    }
    return v;
  }

 private:
  struct RowInfo {
    enum Type { Initial, Defect, Path } type = Initial;
    int knot = 0;
    int index = 0;  // state index, or output row of the term
    int term = 0;   // constraint block
    int slot = 0;   // identifies "the same row at another knot" for shifting
  };
  struct ConstraintBlock {
    std::string owner;
    BoundFunction bound;
    int m = 0;
    std::vector<int> knots;
    std::vector<int> rows;        // first row per selected knot
    std::vector<int> jac_offset;  // first Jacobian value per selected knot
    std::vector<BoundFunctionData> data;
    std::vector<std::vector<int>> hes_map;
    std::vector<char> active;  // per selected knot: a nonzero multiplier (Hessian)
  };
  struct CostBlock {
    std::string owner;
    BoundFunction bound;
    bool mayer = false;
    WeightSchedule weight;
    std::vector<double> quad;  // quadrature factor per knot
    std::vector<BoundFunctionData> data;
    std::vector<std::vector<int>> hes_map;
    std::vector<std::vector<int>> tf_map;  // (T, input) Hessian entries, free final time
  };

  // A block at knot 0 that reads only fixed initial states is a function of
  // constants: its rows are linear combinations of the initial-state rows, and
  // keeping them makes the constraint Jacobian rank deficient (and active
  // inequalities degenerate).
  bool onlyFixedInitialStates(const ConstraintBlock& b) const {
    const Sparsity& J = b.bound.function->jacobianSparsity();
    for (int e = 0; e < J.nnz(); ++e) {
      const int col = knotToNlp(0, b.bound.input_index[J.cols[e]]);
      if (col >= nx_ || !problem_->initial_state_fixed[col]) return false;
    }
    return true;
  }

  bool rowReadsOnlyFixedInitialStates(const ConstraintBlock& b, int row) const {
    const Sparsity& J = b.bound.function->jacobianSparsity();
    bool any = false;
    for (int e = 0; e < J.nnz(); ++e) {
      if (J.rows[e] != row) continue;
      any = true;
      const int col = knotToNlp(0, b.bound.input_index[J.cols[e]]);
      if (col >= nx_ || !problem_->initial_state_fixed[col]) return false;
    }
    return any;
  }

  int knotToNlp(int k, int zi) const {
    return zi < stride_ ? k * stride_ + zi : K_ * stride_ + (zi - stride_);
  }
  double step(const double* x) const {
    return tf_index_ >= 0 ? x[tf_index_] / N_ : problem_->horizon.dt;
  }
  double stepGuess() const {
    return tf_index_ >= 0 ? guess_[tf_index_] / N_ : problem_->horizon.dt;
  }
  // Knot times follow the start time; refreshed before each evaluation so that
  // the per-knot work only reads them.
  void refreshContexts() {
    const double h = problem_->horizon.dt;
    for (int k = 0; k < K_; ++k) {
      ctx_[k].t_rel = k * h;
      ctx_[k].t = t0_ + ctx_[k].t_rel;
    }
    for (int k = 0; k < N_; ++k) {
      ictx_[k].start = ctx_[k];
      ictx_[k].end = ctx_[k + 1];
    }
  }
  // body(k) for every knot; on the arena's threads when there are several.
  template <class F>
  void forEachKnot(F&& body) {
    if (arena_)
      arena_->execute([&] { tbb::parallel_for(0, K_, [&](int k) { body(k); }); });
    else
      for (int k = 0; k < K_; ++k) body(k);
  }
  double weightAt(const CostBlock& c, int k) const { return c.weight.at(k * problem_->horizon.dt); }

  void gatherKnot(const double* x, int k, const BoundFunction& b, double* zl) {
    for (size_t i = 0; i < b.input_index.size(); ++i) zl[i] = x[knotToNlp(k, b.input_index[i])];
  }
  void gatherInterval(const double* x, int k, std::vector<double>& w) const {
    // w = [x0 u0 x1 u1 p h]
    std::copy(x + k * stride_, x + (k + 2) * stride_, w.begin());
    std::copy(x + K_ * stride_, x + n_, w.begin() + 2 * stride_);
    w.back() = step(x);
  }
  bool fault(const char* what, const std::string& owner, const BoundFunction& b, int k, int row) {
    error_ = std::string(what) + " of plugin '" + owner + "' (" + b.function->name() +
             ") is not finite at knot " + std::to_string(k) + ", row '" +
             b.function->outputName(row) + "'";
    return false;
  }

  void buildVariables() {
    const VariableLayout& L = problem_->layout;
    x_lower_.assign(n_, -kInf);
    x_upper_.assign(n_, kInf);
    guess_.assign(n_, 0.0);
    for (const auto& v : L.variables()) {
      for (int k = 0; k < (v.spec.kind == VariableKind::Parameter ? 1 : K_); ++k) {
        for (int i = 0; i < v.spec.size; ++i) {
          const int idx = knotToNlp(k, v.offset + i);
          if (!v.spec.lower.empty()) x_lower_[idx] = v.spec.lower[i];
          if (!v.spec.upper.empty()) x_upper_[idx] = v.spec.upper[i];
        }
      }
    }
    for (int k = 0; k < K_; ++k) {
      const auto& z = problem_->initial_guess[k];
      for (int i = 0; i < stride_; ++i) guess_[k * stride_ + i] = z[i];
    }
    for (int i = 0; i < np_; ++i)
      guess_[K_ * stride_ + i] = problem_->initial_guess[0][stride_ + i];
    ctx_.resize(K_);
    for (int k = 0; k < K_; ++k) {
      ctx_[k].knot = k;
      ctx_[k].num_knots = K_;
      ctx_[k].horizon = N_ * problem_->horizon.dt;
    }
    ictx_.resize(N_);
  }

  void addRow(RowInfo info, double lo, double hi) {
    row_info_.push_back(info);
    g_lower_.push_back(lo);
    g_upper_.push_back(hi);
  }

  void buildConstraints() {
    const OcpProblem& P = *problem_;
    Integrator& integ = *P.integrator;
    const IntervalLayout& IL = integ.intervalLayout();
    if (IL.nx != nx_ || IL.nu != nu_ || IL.np != np_)
      throw Error("integrator interval layout does not match the problem");
    auto& jr = structure_.jac_rows;
    auto& jc = structure_.jac_cols;
    int slot = 0;
    // Initial state.
    for (int i = 0; i < nx_; ++i) {
      if (!P.initial_state_fixed[i]) continue;
      RowInfo r;
      r.type = RowInfo::Initial;
      r.index = i;
      r.slot = -1;
      jr.push_back(static_cast<int>(row_info_.size()));
      jc.push_back(i);
      init_states_.push_back(i);
      addRow(r, x0_hat_[i], x0_hat_[i]);
    }
    // Integrator entries: keep those not on the h column unless the final time is free.
    const Sparsity& DJ = integ.defectJacobianSparsity();
    for (int e = 0; e < DJ.nnz(); ++e) {
      const bool on_h = DJ.cols[e] == IL.h();
      if (on_h && tf_index_ < 0) continue;
      defect_jac_keep_.push_back(e);
      defect_jac_is_h_.push_back(on_h);
    }
    auto wToNlp = [&](int k, int c) -> int {
      if (c < IL.x1()) return k * stride_ + c;                   // x0, u0
      if (c < IL.p()) return (k + 1) * stride_ + (c - IL.x1());  // x1, u1
      if (c < IL.h()) return K_ * stride_ + (c - IL.p());        // p
      return tf_index_;                                          // h = T / N
    };
    const int defect_slot = slot;
    slot += nx_;
    // Path constraint blocks.
    for (size_t t = 0; t < P.constraints.size(); ++t) {
      ConstraintBlock b;
      b.owner = P.constraints[t].owner;
      b.bound = BoundFunction::bind(P.constraints[t].term.function, P.layout, b.owner);
      b.m = b.bound.function->outputSize();
      cons_.push_back(std::move(b));
    }
    std::vector<int> cons_slot(cons_.size());
    for (size_t t = 0; t < cons_.size(); ++t) {
      cons_slot[t] = slot;
      slot += cons_[t].m;
    }
    slot_rows_.assign(slot, std::vector<int>(K_, -1));
    defect_row_.assign(N_, 0);
    defect_jac_offset_.assign(N_, 0);
    interval_data_.clear();
    for (int k = 0; k < K_; ++k) {
      if (k > 0) {
        const int iv = k - 1;
        defect_row_[iv] = static_cast<int>(row_info_.size());
        defect_jac_offset_[iv] = static_cast<int>(jr.size());
        for (int e : defect_jac_keep_) {
          jr.push_back(defect_row_[iv] + DJ.rows[e]);
          jc.push_back(wToNlp(iv, DJ.cols[e]));
        }
        for (int i = 0; i < nx_; ++i) {
          RowInfo r;
          r.type = RowInfo::Defect;
          r.knot = iv;
          r.index = i;
          r.slot = defect_slot + i;
          slot_rows_[r.slot][iv] = static_cast<int>(row_info_.size());
          addRow(r, 0.0, 0.0);
        }
        interval_data_.push_back(integ.createData());
      }
      const int path_begin = static_cast<int>(row_info_.size());
      for (size_t t = 0; t < cons_.size(); ++t) {
        ConstraintBlock& b = cons_[t];
        const ConstraintTerm& term = P.constraints[t].term;
        if (!term.knots.contains(k, K_)) continue;
        if (k == 0 && drop_fixed_initial_constraints_ && onlyFixedInitialStates(b)) continue;
        b.knots.push_back(k);
        b.rows.push_back(static_cast<int>(row_info_.size()));
        b.jac_offset.push_back(static_cast<int>(jr.size()));
        const Sparsity& J = b.bound.function->jacobianSparsity();
        for (int e = 0; e < J.nnz(); ++e) {
          jr.push_back(b.rows.back() + J.rows[e]);
          jc.push_back(knotToNlp(k, b.bound.input_index[J.cols[e]]));
        }
        for (int r = 0; r < b.m; ++r) {
          RowInfo info;
          info.type = RowInfo::Path;
          info.knot = k;
          info.index = r;
          info.term = static_cast<int>(t);
          info.slot = cons_slot[t] + r;
          slot_rows_[info.slot][k] = static_cast<int>(row_info_.size());
          // A row of a kept term that still reads only fixed initial states is a
          // constant: it is kept, without bounds, so that it cannot be active
          // together with the initial-state rows (dependent gradients).
          if (k == 0 && drop_fixed_initial_constraints_ && rowReadsOnlyFixedInitialStates(b, r))
            addRow(info, -kInf, kInf);
          else
            addRow(info, term.lower[r], term.upper[r]);
        }
        b.data.emplace_back(b.bound);
      }
      StageStructure::Knot& knot = stages_.knots.emplace_back();
      knot.state = {k * stride_, nx_};
      knot.control = {k * stride_ + nx_, nu_};
      knot.path_rows = {path_begin, static_cast<int>(row_info_.size()) - path_begin};
    }
    for (int k = 0; k < N_; ++k) stages_.intervals.push_back({{defect_row_[k], nx_}});
    for (int i = 0; i < np_; ++i) stages_.parameters.push_back(K_ * stride_ + i);
    for (size_t r = 0; r < init_states_.size(); ++r)
      stages_.initial_state_rows.push_back({static_cast<int>(r), init_states_[r]});
    structure_.num_variables = n_;
    structure_.num_constraints = static_cast<int>(row_info_.size());
    // Hessian maps: defects per interval, constraints per knot.
    const Sparsity& DH = integ.providesExactHessian() ? integ.defectHessianSparsity() : empty_;
    defect_hes_scale_.assign(DH.nnz(), 1.0);
    defect_hes_map_.assign(N_, std::vector<int>(DH.nnz(), -1));
    for (int k = 0; k < N_; ++k)
      for (int e = 0; e < DH.nnz(); ++e) {
        const bool rh = DH.rows[e] == IL.h(), ch = DH.cols[e] == IL.h();
        if ((rh || ch) && tf_index_ < 0) continue;
        defect_hes_scale_[e] = (rh ? 1.0 / N_ : 1.0) * (ch ? 1.0 / N_ : 1.0);
        defect_hes_map_[k][e] = hidx_.add(wToNlp(k, DH.rows[e]), wToNlp(k, DH.cols[e]));
      }
    for (auto& b : cons_) {
      const Sparsity& H = b.bound.function->hessianSparsity();
      for (int k : b.knots) {
        std::vector<int> map(H.nnz());
        for (int e = 0; e < H.nnz(); ++e)
          map[e] = hidx_.add(knotToNlp(k, b.bound.input_index[H.rows[e]]),
                             knotToNlp(k, b.bound.input_index[H.cols[e]]));
        b.hes_map.push_back(std::move(map));
      }
    }
  }

  void buildCosts() {
    const OcpProblem& P = *problem_;
    for (const auto& owned : P.costs) {
      CostBlock c;
      c.owner = owned.owner;
      c.bound = BoundFunction::bind(owned.term.function, P.layout, c.owner);
      c.mayer = owned.term.type == CostTerm::Type::Mayer;
      c.weight = owned.term.weight;
      c.quad.assign(K_, 0.0);
      for (int k = 0; k < K_; ++k) {
        if (c.mayer) {
          c.quad[k] = k == N_ ? 1.0 : 0.0;
        } else if (quadrature_ == Quadrature::Trapezoidal) {
          c.quad[k] = (k == 0 || k == N_) ? 0.5 : 1.0;
        } else {
          c.quad[k] = k < N_ ? 1.0 : 0.0;
        }
      }
      const Sparsity& H = c.bound.function->hessianSparsity();
      const Sparsity& J = c.bound.function->jacobianSparsity();
      c.hes_map.resize(K_);
      c.tf_map.resize(K_);
      for (int k = 0; k < K_; ++k) {
        c.data.emplace_back(c.bound);
        if (c.quad[k] == 0.0) continue;
        for (int e = 0; e < H.nnz(); ++e)
          c.hes_map[k].push_back(hidx_.add(knotToNlp(k, c.bound.input_index[H.rows[e]]),
                                           knotToNlp(k, c.bound.input_index[H.cols[e]])));
        if (tf_index_ >= 0 && !c.mayer)
          for (int e = 0; e < J.nnz(); ++e)
            c.tf_map[k].push_back(
                hidx_.add(tf_index_, knotToNlp(k, c.bound.input_index[J.cols[e]])));
      }
      costs_.push_back(std::move(c));
    }
  }

  std::shared_ptr<const OcpProblem> problem_;
  Quadrature quadrature_;
  bool linear_extrapolation_;
  bool drop_fixed_initial_constraints_;
  int nx_ = 0, nu_ = 0, np_ = 0, N_ = 0, K_ = 0, stride_ = 0, n_ = 0;
  int tf_index_ = -1;
  double t0_ = 0.0;
  std::vector<double> x0_hat_;
  std::vector<int> init_states_;
  NlpStructure structure_;
  StageStructure stages_;
  std::vector<double> x_lower_, x_upper_, g_lower_, g_upper_, guess_;
  std::vector<RowInfo> row_info_;
  std::vector<std::vector<int>> slot_rows_;
  std::vector<int> defect_row_;
  std::vector<int> defect_jac_offset_;
  std::vector<std::unique_ptr<IntegratorData>> interval_data_;
  std::vector<int> defect_jac_keep_;
  std::vector<char> defect_jac_is_h_;
  std::vector<double> defect_hes_scale_;
  std::vector<std::vector<int>> defect_hes_map_;
  std::vector<ConstraintBlock> cons_;
  std::vector<CostBlock> costs_;
  HessianIndex hidx_;
  // Per interval: its vector w and its defect's derivative values.
  struct IntervalWork {
    std::vector<double> w, jac, hes;
  };
  std::vector<IntervalWork> interval_work_;
  // Per knot: the (constraint block, selected-knot index) pairs evaluated there.
  std::vector<std::vector<std::pair<int, int>>> knot_cons_;
  int threads_ = 1;
  std::unique_ptr<tbb::task_arena> arena_;
  std::vector<double> hess_values_, z_, g_work_;
  std::vector<KnotContext> ctx_;
  std::vector<IntervalContext> ictx_;
  Sparsity empty_;
  std::string error_;
};

class MultipleShooting final : public Transcription {
 public:
  MultipleShooting(Quadrature q, bool linear, bool drop)
      : quadrature_(q), linear_(linear), drop_(drop) {}
  std::unique_ptr<TranscribedNlp> transcribe(std::shared_ptr<const OcpProblem> problem) override {
    return std::make_unique<MultipleShootingNlp>(std::move(problem), quadrature_, linear_, drop_);
  }

 private:
  Quadrature quadrature_;
  bool linear_;
  bool drop_;
};

}  // namespace
}  // namespace ocelot

OCELOT_PLUGIN(registrar) {
  using namespace ocelot;
  Schema schema;
  schema
      .withDefault("quadrature", ParamType::String, "trapezoidal",
                   "How Lagrange costs are summed over the knots: trapezoidal (h/2 at both "
                   "ends, h inside) or left_rectangle (h at knots 0..N-1)")
      .choices({"trapezoidal", "left_rectangle"})
      .withDefault("shift_extrapolation", ParamType::String, "hold",
                   "How a warm-start shift fills the last knots: hold (repeat the last knot) or "
                   "linear (extrapolate the last interval)")
      .choices({"hold", "linear"})
      .withDefault("fixed_initial_constraints", ParamType::String, "drop",
                   "Path constraints at knot 0 that read only fixed initial states (e.g. a "
                   "kinematic consistency of the states): drop (they are constants there, and "
                   "would make the constraint Jacobian rank deficient; single rows of other "
                   "terms that read only fixed states lose their bounds) or keep")
      .choices({"drop", "keep"});
  registrar.addTranscription(
      "multiple_shooting",
      "Direct multiple shooting with a fixed step; sparse Jacobian and exact Lagrangian Hessian",
      schema,
      [](const BuildContext&, const Params& p) {
        return std::make_shared<MultipleShooting>(
            p.getString("quadrature") == "trapezoidal" ? Quadrature::Trapezoidal
                                                       : Quadrature::LeftRectangle,
            p.getString("shift_extrapolation") == "linear",
            p.getString("fixed_initial_constraints") == "drop");
      },
      R"(
horizon: {intervals: 10, final_time: 1.0}
dynamics: [{plugin: double_integrator}]
initial_state: {position: [0], velocity: [0]}
constraints:
  - {plugin: fix_value, variable: position, value: [1]}
costs: [{plugin: quadratic, variable: acceleration, weights: [2]}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting, quadrature: trapezoidal}
solver: {plugin: ipopt}
)");
}
