#pragma once
// Small SparseNlp problems with known optima, shared by the solver tests.
// Patterns are dense (every Jacobian entry, the whole lower Hessian triangle):
// these problems exercise the solvers, not sparsity.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "ocelot/nlp.hpp"

namespace ocelot::test {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

class TestNlp : public SparseNlp {
 public:
  // `dense_hessian` false: a diagonal Hessian pattern (subclass overrides hessian()).
  TestNlp(std::string name, int n, int m, bool dense_hessian = true) : name_(std::move(name)) {
    s_.num_variables = n;
    s_.num_constraints = m;
    for (int j = 0; j < m; ++j)
      for (int i = 0; i < n; ++i) {
        s_.jac_rows.push_back(j);
        s_.jac_cols.push_back(i);
      }
    for (int i = 0; i < n; ++i)
      for (int k = dense_hessian ? 0 : i; k <= i; ++k) {
        s_.hess_rows.push_back(i);
        s_.hess_cols.push_back(k);
      }
    x_lower.assign(n, -kInfinity);
    x_upper.assign(n, kInfinity);
    g_lower.assign(m, -kInfinity);
    g_upper.assign(m, kInfinity);
    x0.assign(n, 0.0);
    if (dense_hessian) hess_dense_.resize(static_cast<size_t>(n) * n);
    // One knot, every variable a control and every row a path row: the trivial
    // stage structure, so structure-exploiting solvers run the same suite.
    StageStructure::Knot knot;
    knot.control = {0, n};
    knot.path_rows = {0, m};
    stages_.knots.push_back(knot);
  }

  // Known solution.
  double f_star = 0.0;
  std::vector<double> x_star;
  // Bounds and start, set by each problem.
  std::vector<double> x_lower, x_upper, g_lower, g_upper, x0;
  // Whether hessian() may be used (false: an NLP without second derivatives).
  bool exact_hessian = true;
  // Whether stageStructure() offers the trivial one-knot structure.
  bool offers_stage_structure = true;
  // Evaluation counters.
  int objective_calls = 0, hessian_calls = 0;
  // Called at each objective evaluation (with its count), e.g. to request a stop.
  std::function<void(int)> on_objective;

  const std::string& name() const { return name_; }
  int n() const { return s_.num_variables; }
  int m() const { return s_.num_constraints; }

  const NlpStructure& structure() const override { return s_; }
  void bounds(double* xl, double* xu, double* gl, double* gu) const override {
    std::copy(x_lower.begin(), x_lower.end(), xl);
    std::copy(x_upper.begin(), x_upper.end(), xu);
    std::copy(g_lower.begin(), g_lower.end(), gl);
    std::copy(g_upper.begin(), g_upper.end(), gu);
  }
  void initialGuess(double* x) const override { std::copy(x0.begin(), x0.end(), x); }
  bool hasExactHessian() const override { return exact_hessian; }

  bool objective(const double* x, double& f) override {
    ++objective_calls;
    if (on_objective) on_objective(objective_calls);
    f = evalF(x);
    return finite(&f, 1, "objective");
  }
  bool gradient(const double* x, double* grad) override {
    evalGrad(x, grad);
    return finite(grad, n(), "objective gradient");
  }
  bool constraints(const double* x, double* g) override {
    evalG(x, g);
    return finite(g, m(), "constraints");
  }
  bool jacobian(const double* x, double* values) override {
    evalJac(x, values);  // row-major dense
    return finite(values, n() * m(), "constraint Jacobian");
  }
  bool hessian(const double* x, double obj_factor, const double* lambda, double* values) override {
    ++hessian_calls;
    std::fill(hess_dense_.begin(), hess_dense_.end(), 0.0);
    evalHess(x, obj_factor, lambda, hess_dense_.data());
    size_t k = 0;
    for (int i = 0; i < n(); ++i)
      for (int j = 0; j <= i; ++j) values[k++] = hess_dense_[static_cast<size_t>(i) * n() + j];
    return finite(values, static_cast<int>(k), "Lagrangian Hessian");
  }

  std::string variableName(int i) const override { return name_ + " x[" + std::to_string(i) + "]"; }
  std::string constraintName(int j) const override { return name_ + " row " + std::to_string(j); }
  const std::string& lastError() const override { return error_; }
  const StageStructure* stageStructure() const override {
    return offers_stage_structure ? &stages_ : nullptr;
  }

 protected:
  virtual double evalF(const double* x) const = 0;
  virtual void evalGrad(const double* x, double* grad) const = 0;
  virtual void evalG(const double*, double*) const {}
  virtual void evalJac(const double*, double*) const {}
  // Adds sigma * d2f + sum lambda_j d2g_j into the dense row-major n x n matrix
  // (only the lower triangle is read).
  virtual void evalHess(const double* x, double sigma, const double* lambda, double* h) const = 0;

 private:
  bool finite(const double* v, int size, const char* what) {
    for (int i = 0; i < size; ++i)
      if (!std::isfinite(v[i])) {
        error_ = "test NLP '" + name_ + "': " + what + " entry " + std::to_string(i) + " is " +
                 std::to_string(v[i]);
        return false;
      }
    return true;
  }

  std::string name_;
  NlpStructure s_;
  StageStructure stages_;
  std::string error_;
  std::vector<double> hess_dense_;
};

// Hock-Schittkowski 71: min x0 x3 (x0 + x1 + x2) + x2
//   s.t. x0 x1 x2 x3 >= 25, sum x_i^2 = 40 + shift, 1 <= x <= 5.
class Hs071 : public TestNlp {
 public:
  explicit Hs071(double shift = 0.0) : TestNlp("hs071", 4, 2) {
    x_lower.assign(4, 1.0);
    x_upper.assign(4, 5.0);
    g_lower = {25.0, 40.0 + shift};
    g_upper = {kInfinity, 40.0 + shift};
    x0 = {1.0, 5.0, 5.0, 1.0};
    if (shift == 0.0) {
      f_star = 17.0140173;
      x_star = {1.0, 4.7429996, 3.8211499, 1.3794082};
    }
  }

 protected:
  double evalF(const double* x) const override { return x[0] * x[3] * (x[0] + x[1] + x[2]) + x[2]; }
  void evalGrad(const double* x, double* g) const override {
    g[0] = x[3] * (2 * x[0] + x[1] + x[2]);
    g[1] = x[0] * x[3];
    g[2] = x[0] * x[3] + 1;
    g[3] = x[0] * (x[0] + x[1] + x[2]);
  }
  void evalG(const double* x, double* g) const override {
    g[0] = x[0] * x[1] * x[2] * x[3];
    g[1] = x[0] * x[0] + x[1] * x[1] + x[2] * x[2] + x[3] * x[3];
  }
  void evalJac(const double* x, double* J) const override {
    J[0] = x[1] * x[2] * x[3];
    J[1] = x[0] * x[2] * x[3];
    J[2] = x[0] * x[1] * x[3];
    J[3] = x[0] * x[1] * x[2];
    for (int i = 0; i < 4; ++i) J[4 + i] = 2 * x[i];
  }
  void evalHess(const double* x, double s, const double* l, double* h) const override {
    auto H = [h](int i, int j) -> double& { return h[i * 4 + j]; };
    H(0, 0) = s * 2 * x[3];
    H(1, 0) = s * x[3] + l[0] * x[2] * x[3];
    H(2, 0) = s * x[3] + l[0] * x[1] * x[3];
    H(2, 1) = l[0] * x[0] * x[3];
    H(3, 0) = s * (2 * x[0] + x[1] + x[2]) + l[0] * x[1] * x[2];
    H(3, 1) = s * x[0] + l[0] * x[0] * x[2];
    H(3, 2) = s * x[0] + l[0] * x[0] * x[1];
    for (int i = 0; i < 4; ++i) H(i, i) += 2 * l[1];
  }
};

// Convex QP: min |x - (1, 2, 3)|^2  s.t.  x0 + x1 + x2 = 3,  x2 <= 1.5 (active),
// x0 - x1 >= -10 (inactive). Solution (0.25, 1.25, 1.5), f = 3.375.
class ConvexQp : public TestNlp {
 public:
  ConvexQp() : TestNlp("convex_qp", 3, 3) {
    g_lower = {3.0, -kInfinity, -10.0};
    g_upper = {3.0, 1.5, kInfinity};
    x0 = {0.0, 0.0, 0.0};
    f_star = 3.375;
    x_star = {0.25, 1.25, 1.5};
  }

 protected:
  static constexpr double c[3] = {1.0, 2.0, 3.0};
  double evalF(const double* x) const override {
    double f = 0;
    for (int i = 0; i < 3; ++i) f += (x[i] - c[i]) * (x[i] - c[i]);
    return f;
  }
  void evalGrad(const double* x, double* g) const override {
    for (int i = 0; i < 3; ++i) g[i] = 2 * (x[i] - c[i]);
  }
  void evalG(const double* x, double* g) const override {
    g[0] = x[0] + x[1] + x[2];
    g[1] = x[2];
    g[2] = x[0] - x[1];
  }
  void evalJac(const double*, double* J) const override {
    const double v[9] = {1, 1, 1, 0, 0, 1, 1, -1, 0};
    std::copy(v, v + 9, J);
  }
  void evalHess(const double*, double s, const double*, double* h) const override {
    for (int i = 0; i < 3; ++i) h[i * 3 + i] = 2 * s;
  }
};

// Rosenbrock with bounds -1.5 <= x0 <= 0.5, -0.5 <= x1 <= 2: the upper bound on
// x0 is active; solution (0.5, 0.25), f = 0.25. No constraint rows.
class BoundedRosenbrock : public TestNlp {
 public:
  BoundedRosenbrock() : TestNlp("bounded_rosenbrock", 2, 0) {
    x_lower = {-1.5, -0.5};
    x_upper = {0.5, 2.0};
    x0 = {-1.2, 1.0};
    f_star = 0.25;
    x_star = {0.5, 0.25};
  }

 protected:
  double evalF(const double* x) const override {
    const double a = 1 - x[0], b = x[1] - x[0] * x[0];
    return a * a + 100 * b * b;
  }
  void evalGrad(const double* x, double* g) const override {
    const double b = x[1] - x[0] * x[0];
    g[0] = -2 * (1 - x[0]) - 400 * x[0] * b;
    g[1] = 200 * b;
  }
  void evalHess(const double* x, double s, const double*, double* h) const override {
    h[0] = s * (2 - 400 * (x[1] - 3 * x[0] * x[0]));
    h[2] = s * (-400 * x[0]);
    h[3] = s * 200;
  }
};

// Two two-sided rows: min (x0-2)^2 + (x1-2)^2 + (x2+3)^2
//   s.t. 1 <= x0^2 + x1^2 <= 2 (upper side active), -1 <= x2 + 0 x0 <= 1 (lower
//   side active). Solution (1, 1, -1), f = 6.
class TwoSidedRows : public TestNlp {
 public:
  TwoSidedRows() : TestNlp("two_sided_rows", 3, 2) {
    g_lower = {1.0, -1.0};
    g_upper = {2.0, 1.0};
    x0 = {1.2, 0.3, 0.5};
    f_star = 6.0;
    x_star = {1.0, 1.0, -1.0};
  }

 protected:
  double evalF(const double* x) const override {
    return (x[0] - 2) * (x[0] - 2) + (x[1] - 2) * (x[1] - 2) + (x[2] + 3) * (x[2] + 3);
  }
  void evalGrad(const double* x, double* g) const override {
    g[0] = 2 * (x[0] - 2);
    g[1] = 2 * (x[1] - 2);
    g[2] = 2 * (x[2] + 3);
  }
  void evalG(const double* x, double* g) const override {
    g[0] = x[0] * x[0] + x[1] * x[1];
    g[1] = x[2];
  }
  void evalJac(const double* x, double* J) const override {
    const double v[6] = {2 * x[0], 2 * x[1], 0, 0, 0, 1};
    std::copy(v, v + 6, J);
  }
  void evalHess(const double*, double s, const double* l, double* h) const override {
    h[0] = 2 * s + 2 * l[0];
    h[4] = 2 * s + 2 * l[0];
    h[8] = 2 * s;
  }
};

// Infeasible: x0^2 + x1^2 <= 1 and x0 + x1 >= 3 cannot both hold.
class InfeasibleNlp : public TestNlp {
 public:
  InfeasibleNlp() : TestNlp("infeasible", 2, 2) {
    g_lower = {-kInfinity, 3.0};
    g_upper = {1.0, kInfinity};
    x0 = {0.5, 0.5};
  }

 protected:
  double evalF(const double* x) const override { return x[0] * x[0] + 2 * x[1] * x[1]; }
  void evalGrad(const double* x, double* g) const override {
    g[0] = 2 * x[0];
    g[1] = 4 * x[1];
  }
  void evalG(const double* x, double* g) const override {
    g[0] = x[0] * x[0] + x[1] * x[1];
    g[1] = x[0] + x[1];
  }
  void evalJac(const double* x, double* J) const override {
    const double v[4] = {2 * x[0], 2 * x[1], 1, 1};
    std::copy(v, v + 4, J);
  }
  void evalHess(const double*, double s, const double* l, double* h) const override {
    h[0] = 2 * s + 2 * l[0];
    h[3] = 4 * s + 2 * l[0];
  }
};

// The objective is NaN everywhere (log of a negative number): the solver must
// report an EvaluationError carrying lastError().
class NanObjective : public ConvexQp {
 public:
  NanObjective() {
    f_star = std::nan("");
    x_star.clear();
  }

 protected:
  double evalF(const double* x) const override { return ConvexQp::evalF(x) + std::log(-1.0); }
};

// n variables, one linear equality: min sum x_i^2 s.t. sum x_i = 1. Used to
// check size limits; solution x_i = 1/n.
class LargeSum : public TestNlp {
 public:
  explicit LargeSum(int n) : TestNlp("large_sum", n, 1, false) {
    g_lower = {1.0};
    g_upper = {1.0};
    f_star = 1.0 / n;
  }

 protected:
  double evalF(const double* x) const override {
    double f = 0;
    for (int i = 0; i < n(); ++i) f += x[i] * x[i];
    return f;
  }
  void evalGrad(const double* x, double* g) const override {
    for (int i = 0; i < n(); ++i) g[i] = 2 * x[i];
  }
  void evalG(const double* x, double* g) const override {
    g[0] = 0;
    for (int i = 0; i < n(); ++i) g[0] += x[i];
  }
  void evalJac(const double*, double* J) const override { std::fill(J, J + n(), 1.0); }
  void evalHess(const double*, double, const double*, double*) const override {}

 public:
  bool hessian(const double*, double obj_factor, const double*, double* values) override {
    ++hessian_calls;
    std::fill(values, values + n(), 2 * obj_factor);
    return true;
  }
};

}  // namespace ocelot::test
