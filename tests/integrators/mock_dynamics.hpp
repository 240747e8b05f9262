#pragma once
// Small ContinuousDynamics implementations for the integrator tests, so these
// tests depend on no other plugin.
//
// AdDynamics wraps a templated f(z, ctx, xdot) through the core's automatic
// differentiation (small systems); ChainDynamics is hand-differentiated and
// allocation-free at any size (the 87-state benchmark).
#include <algorithm>
#include <cmath>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ocelot/autodiff.hpp"
#include "ocelot/dynamics.hpp"

namespace ocelot::test {

inline VariableLayout makeLayout(int nx, int nu, int np) {
  VariableLayout layout;
  auto add = [&](const char* name, VariableKind kind, int size) {
    if (size == 0) return;
    VariableSpec s;
    s.name = name;
    s.kind = kind;
    s.size = size;
    s.owner = "mock";
    layout.declare(s);
  };
  add("x", VariableKind::State, nx);
  add("u", VariableKind::Control, nu);
  add("p", VariableKind::Parameter, np);
  layout.finalize();
  return layout;
}

template <class F>
class AdDynamics final : public ContinuousDynamics {
 public:
  AdDynamics(std::string name, int nx, int nu, int np, F f)
      : name_(std::move(name)),
        layout_(makeLayout(nx, nu, np)),
        fn_(makeAutoDiffFunction(name_, {{"z", nx + nu + np}}, nx, std::move(f))) {
    // Warm the AD adapter's thread-local buffers, so that later calls do not allocate.
    std::vector<double> z(nx + nu + np, 0.3), out(nx), jac(fn_->jacobianSparsity().nnz()),
        hes(fn_->hessianSparsity().nnz()), w(nx, 1.0);
    KnotContext ctx;
    fn_->evaluate(z.data(), ctx, nullptr, out.data());
    fn_->jacobian(z.data(), ctx, nullptr, jac.data());
    fn_->hessian(z.data(), ctx, nullptr, w.data(), hes.data());
  }
  const std::string& name() const { return name_; }
  const VariableLayout& layout() const override { return layout_; }
  const Sparsity& jacobianSparsity() const override { return fn_->jacobianSparsity(); }
  const Sparsity& hessianSparsity() const override { return fn_->hessianSparsity(); }
  std::unique_ptr<DynamicsData> createData() const override {
    return std::make_unique<DynamicsData>();
  }
  void evaluate(const double* z, const KnotContext& ctx, DynamicsData&,
                double* xdot) const override {
    fn_->evaluate(z, ctx, nullptr, xdot);
  }
  void jacobian(const double* z, const KnotContext& ctx, DynamicsData&,
                double* values) const override {
    fn_->jacobian(z, ctx, nullptr, values);
  }
  void hessian(const double* z, const KnotContext& ctx, DynamicsData&, const double* weights,
               double* values) const override {
    fn_->hessian(z, ctx, nullptr, weights, values);
  }
  std::string rowName(int row) const override { return name_ + " x[" + std::to_string(row) + "]"; }

 private:
  std::string name_;
  VariableLayout layout_;
  KnotFunctionPtr fn_;
};

template <class F>
std::shared_ptr<ContinuousDynamics> makeAdDynamics(std::string name, int nx, int nu, int np, F f) {
  return std::make_shared<AdDynamics<F>>(std::move(name), nx, nu, np, std::move(f));
}

// Nonlinear pendulum with a torque: theta' = omega, omega' = -9.81 sin theta - 0.2 omega + u.
inline std::shared_ptr<ContinuousDynamics> pendulum() {
  return makeAdDynamics("pendulum", 2, 1, 0, [](const auto* z, const KnotContext&, auto* xd) {
    using ocelot::ad::sin;
    xd[0] = z[1];
    xd[1] = -9.81 * sin(z[0]) - 0.2 * z[1] + z[2];
  });
}

// Three states, two controls, two parameters, nonlinear in all of them.
inline std::shared_ptr<ContinuousDynamics> parametric() {
  return makeAdDynamics("parametric", 3, 2, 2, [](const auto* z, const KnotContext&, auto* xd) {
    using ocelot::ad::cos;
    using ocelot::ad::exp;
    using ocelot::ad::sin;
    const auto* x = z;
    const auto* u = z + 3;
    const auto* p = z + 5;
    xd[0] = p[0] * x[1] * cos(x[2]) + u[0] * u[1];
    xd[1] = -p[1] * x[0] * x[0] + sin(u[0]) * x[2];
    xd[2] = x[0] * x[1] - p[0] * p[1] * x[2] + exp(0.1 * u[1]);
  });
}

// `blocks` pendulums, each with its own torque, sharing the gravity parameter:
// f is block-diagonal in (x, u).
inline std::shared_ptr<ContinuousDynamics> pendulumBlocks(int blocks) {
  return makeAdDynamics("pendulum_blocks", 2 * blocks, blocks, 1,
                        [blocks](const auto* z, const KnotContext&, auto* xd) {
                          using ocelot::ad::sin;
                          const auto& g = z[3 * blocks];
                          for (int b = 0; b < blocks; ++b) {
                            const auto& th = z[2 * b];
                            const auto& om = z[2 * b + 1];
                            const auto& u = z[2 * blocks + b];
                            xd[2 * b] = om;
                            xd[2 * b + 1] = -g * sin(th) - 0.1 * (b + 1) * om + u * om;
                          }
                        });
}

// A smooth problem with a known solution, u(t) = t linear between knots:
//   x0' = p x0 (1 - x0)          x0(t) = 1 / (1 + (1/x0(0) - 1) exp(-p t)),
//   x1' = -2 x1 + u              x1(t) = (x1(0) + 1/4) exp(-2t) + t/2 - 1/4.
inline std::shared_ptr<ContinuousDynamics> logisticForced() {
  return makeAdDynamics("logistic_forced", 2, 1, 1,
                        [](const auto* z, const KnotContext&, auto* xd) {
                          xd[0] = z[3] * z[0] * (1.0 - z[0]);
                          xd[1] = -2.0 * z[1] + z[2];
                        });
}
inline void logisticForcedExact(double t, double x0, double x1, double p, double* out) {
  out[0] = 1.0 / (1.0 + (1.0 / x0 - 1.0) * std::exp(-p * t));
  out[1] = (x1 + 0.25) * std::exp(-2.0 * t) + 0.5 * t - 0.25;
}

// x' = t: the stage times are visible in the defect.
inline std::shared_ptr<ContinuousDynamics> clock() {
  return makeAdDynamics("clock", 1, 0, 0, [](const auto* z, const KnotContext& ctx, auto* xd) {
    xd[0] = 0.0 * z[0] + ctx.t;
  });
}

// Common part of the hand-written mocks: layout, patterns built entry by entry.
class HandWrittenDynamics : public ContinuousDynamics {
 public:
  HandWrittenDynamics(std::string name, int nx, int nu, int np)
      : name_(std::move(name)), layout_(makeLayout(nx, nu, np)) {}
  const VariableLayout& layout() const override { return layout_; }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }
  std::unique_ptr<DynamicsData> createData() const override {
    return std::make_unique<DynamicsData>();
  }
  std::string rowName(int row) const override { return name_ + " x[" + std::to_string(row) + "]"; }

 protected:
  // Index of (r, c) in the Jacobian pattern / of (max, min) in the Hessian's lower
  // triangle, added when new.
  int jacobianSlot(int r, int c) { return slot(jac_index_, jac_, r, c); }
  int hessianSlot(int r, int c) { return slot(hes_index_, hes_, std::max(r, c), std::min(r, c)); }
  int jacobianSize() const { return jac_.nnz(); }
  int hessianSize() const { return hes_.nnz(); }

 private:
  static int slot(std::map<std::pair<int, int>, int>& index, Sparsity& s, int r, int c) {
    auto it = index.find({r, c});
    if (it != index.end()) return it->second;
    index.emplace(std::make_pair(r, c), s.nnz());
    s.add(r, c);
    return s.nnz() - 1;
  }
  std::string name_;
  VariableLayout layout_;
  Sparsity jac_, hes_;
  std::map<std::pair<int, int>, int> jac_index_, hes_index_;
};

// xdot_i = -0.5 x_i + 0.3 sin(x_{i+1}) + u_{i mod nu} cos(x_i) + p_{i mod np} x_i:
// four entries per Jacobian row at any size; hand-written, allocation-free.
class ChainDynamics final : public HandWrittenDynamics {
 public:
  ChainDynamics(int nx, int nu, int np) : HandWrittenDynamics("chain", nx, nu, np), nx_(nx) {
    auto hpos = [&](int r, int c) { return hessianSlot(r, c); };
    for (int i = 0; i < nx; ++i) {
      Row row;
      row.next = (i + 1) % nx;
      row.u = nu > 0 ? nx + i % nu : -1;
      row.p = np > 0 ? nx + nu + i % np : -1;
      jacobianSlot(i, i);
      if (row.next != i) jacobianSlot(i, row.next);
      if (row.u >= 0) jacobianSlot(i, row.u);
      if (row.p >= 0) jacobianSlot(i, row.p);
      row.h_next = hpos(row.next, row.next);
      row.h_self = row.u >= 0 ? hpos(i, i) : -1;
      row.h_ux = row.u >= 0 ? hpos(row.u, i) : -1;
      row.h_px = row.p >= 0 ? hpos(row.p, i) : -1;
      rows_.push_back(row);
    }
  }
  void evaluate(const double* z, const KnotContext&, DynamicsData&, double* xd) const override {
    for (int i = 0; i < nx_; ++i) {
      const Row& r = rows_[i];
      xd[i] = -0.5 * z[i] + 0.3 * std::sin(z[r.next]);
      if (r.u >= 0) xd[i] += z[r.u] * std::cos(z[i]);
      if (r.p >= 0) xd[i] += z[r.p] * z[i];
    }
  }
  void jacobian(const double* z, const KnotContext&, DynamicsData&, double* v) const override {
    int k = 0;
    for (int i = 0; i < nx_; ++i) {
      const Row& r = rows_[i];
      double self = -0.5;
      if (r.u >= 0) self -= z[r.u] * std::sin(z[i]);
      if (r.p >= 0) self += z[r.p];
      if (r.next == i) self += 0.3 * std::cos(z[i]);
      v[k++] = self;
      if (r.next != i) v[k++] = 0.3 * std::cos(z[r.next]);
      if (r.u >= 0) v[k++] = std::cos(z[i]);
      if (r.p >= 0) v[k++] = z[i];
    }
  }
  void hessian(const double* z, const KnotContext&, DynamicsData&, const double* w,
               double* v) const override {
    std::fill(v, v + hessianSize(), 0.0);
    for (int i = 0; i < nx_; ++i) {
      const Row& r = rows_[i];
      v[r.h_next] -= 0.3 * std::sin(z[r.next]) * w[i];
      if (r.u >= 0) {
        v[r.h_self] -= z[r.u] * std::cos(z[i]) * w[i];
        v[r.h_ux] -= std::sin(z[i]) * w[i];
      }
      if (r.p >= 0) v[r.h_px] += w[i];
    }
  }

 private:
  struct Row {
    int next = 0, u = -1, p = -1;
    int h_next = -1, h_self = -1, h_ux = -1, h_px = -1;
  };
  int nx_;
  std::vector<Row> rows_;
};

// xdot_r = sum of terms c sin(z_a), c z_a or c z_a z_b: any sparsity pattern with
// nonlinear entries, hand-differentiated and allocation-free.
class TermDynamics final : public HandWrittenDynamics {
 public:
  struct Term {
    double c = 1.0;
    int a = 0;
    int b = -1;  // -1: linear (or sine) in z_a only
    bool sine = false;
  };
  TermDynamics(std::string name, int nx, int nu, int np, std::vector<std::vector<Term>> rows)
      : HandWrittenDynamics(std::move(name), nx, nu, np), rows_(std::move(rows)) {
    for (int r = 0; r < nx; ++r)
      for (const Term& t : rows_[r]) {
        Slots sl;
        sl.ja = jacobianSlot(r, t.a);
        if (t.b >= 0) sl.jb = jacobianSlot(r, t.b);
        if (t.sine) sl.h = hessianSlot(t.a, t.a);
        if (t.b >= 0) sl.h = hessianSlot(t.a, t.b);
        slots_.push_back(sl);
      }
  }
  void evaluate(const double* z, const KnotContext&, DynamicsData&, double* xd) const override {
    for (size_t r = 0; r < rows_.size(); ++r) {
      xd[r] = 0.0;
      for (const Term& t : rows_[r])
        xd[r] += t.sine ? t.c * std::sin(z[t.a]) : t.b < 0 ? t.c * z[t.a] : t.c * z[t.a] * z[t.b];
    }
  }
  void jacobian(const double* z, const KnotContext&, DynamicsData&, double* v) const override {
    std::fill(v, v + jacobianSize(), 0.0);
    size_t k = 0;
    for (const auto& row : rows_)
      for (const Term& t : row) {
        const Slots& sl = slots_[k++];
        if (t.sine) {
          v[sl.ja] += t.c * std::cos(z[t.a]);
        } else if (t.b < 0) {
          v[sl.ja] += t.c;
        } else {
          v[sl.ja] += t.c * z[t.b];
          v[sl.jb] += t.c * z[t.a];
        }
      }
  }
  void hessian(const double* z, const KnotContext&, DynamicsData&, const double* w,
               double* v) const override {
    std::fill(v, v + hessianSize(), 0.0);
    size_t k = 0;
    for (size_t r = 0; r < rows_.size(); ++r)
      for (const Term& t : rows_[r]) {
        const Slots& sl = slots_[k++];
        if (t.sine)
          v[sl.h] -= t.c * std::sin(z[t.a]) * w[r];
        else if (t.b >= 0)
          v[sl.h] += (t.a == t.b ? 2.0 : 1.0) * t.c * w[r];
      }
  }

 private:
  struct Slots {
    int ja = -1, jb = -1, h = -1;
  };
  std::vector<std::vector<Term>> rows_;
  std::vector<Slots> slots_;
};

// The walking problem's structure (reference-settings.md): 8 contact points with
// force and position (48 states), momentum (6), CoM (3), base position (3) and
// quaternion (4), 23 joints; controls: point force and velocity controls (48),
// base velocity (3), quaternion derivative (4), joint velocities (23). Forces and
// positions follow their controls with height-dependent gains, the momentum sums
// forces and (p_i - com) x f_i, the CoM follows the momentum, the base position
// the rotated base velocity.
inline std::shared_ptr<ContinuousDynamics> walkingLike() {
  using T = TermDynamics::Term;
  const int nx = 87, force = 0, pos = 24, mom = 48, com = 54, base = 57, quat = 60, joint = 64;
  const int uf = nx, uv = nx + 24, ubase = nx + 48, uquat = nx + 51, ujoint = nx + 55;
  std::vector<std::vector<T>> rows(nx);
  for (int i = 0; i < 8; ++i)
    for (int k = 0; k < 3; ++k) {
      const int f = force + 3 * i + k, p = pos + 3 * i + k, height = pos + 3 * i + 2;
      rows[f] = {{-1.0, f}, {1.0, uf + 3 * i + k}, {0.5, height, f}, {0.2, height, -1, true}};
      rows[p] = {{1.0, uv + 3 * i + k}, {0.3, height, uv + 3 * i + k}, {0.1, p, -1, true}};
    }
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < 8; ++i) rows[mom + k].push_back({1.0, force + 3 * i + k});
    // angular: sum_i (p_i - com) x f_i, component k
    const int a = (k + 1) % 3, b = (k + 2) % 3;
    for (int i = 0; i < 8; ++i) {
      const int pi = pos + 3 * i, fi = force + 3 * i;
      rows[mom + 3 + k].push_back({1.0, pi + a, fi + b});
      rows[mom + 3 + k].push_back({-1.0, pi + b, fi + a});
      rows[mom + 3 + k].push_back({-1.0, com + a, fi + b});
      rows[mom + 3 + k].push_back({1.0, com + b, fi + a});
    }
    rows[com + k] = {{1.0 / 30.0, mom + k}};
    for (int q = 0; q < 4; ++q) rows[base + k].push_back({0.5, quat + q, ubase + (k + q) % 3});
    rows[base + k].push_back({1.0, ubase + k});
  }
  for (int q = 0; q < 4; ++q) rows[quat + q] = {{1.0, uquat + q}};
  for (int j = 0; j < 23; ++j) rows[joint + j] = {{1.0, ujoint + j}};
  return std::make_shared<TermDynamics>("walking_like", nx, 78, 0, std::move(rows));
}

}  // namespace ocelot::test
