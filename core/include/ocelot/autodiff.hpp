#pragma once
// Forward-mode automatic differentiation for small knot functions.
//
// A plugin writes its mathematics once, as a template over the scalar type:
//
//   auto f = [](const auto* z, const ocelot::KnotContext& ctx, auto* out) {
//     out[0] = z[0] * sin(z[1]);
//   };
//
// and makeAutoDiffFunction() instantiates it for double (values), Jet1
// (Jacobian), Jet2 (Hessian) and Pattern (structural sparsity). Debian 12 ships
// no maintained AD library for C++ (no CppAD, no autodiff); Eigen's unsupported
// AutoDiffScalar allocates with dynamic sizes and is impractical nested for second
// order, so these small types live here. See docs/design.md.
#include <algorithm>
#include <bitset>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <string>
#include <utility>
#include <vector>

#include "ocelot/error.hpp"
#include "ocelot/function.hpp"

namespace ocelot::ad {

// So that `ad::sin(x)` (or unqualified sin inside `using namespace ocelot::ad`)
// also works for plain doubles.
using std::atan;
using std::atan2;
using std::cos;
using std::cosh;
using std::exp;
using std::log;
using std::pow;
using std::sin;
using std::sinh;
using std::sqrt;
using std::tanh;

// Value and gradient. Derivative storage is fixed (no allocation); only the
// first n entries are active, and constants carry n = 0.
template <int N>
struct Jet1 {
  double v = 0.0;
  int n = 0;
  double d[N];

  Jet1() = default;
  Jet1(double value) : v(value), n(0) {}  // NOLINT: implicit from constants
  Jet1(const Jet1& o) : v(o.v), n(o.n) { std::copy(o.d, o.d + n, d); }
  Jet1& operator=(const Jet1& o) {
    v = o.v;
    n = o.n;
    std::copy(o.d, o.d + n, d);
    return *this;
  }
  static Jet1 variable(double value, int index, int size) {
    Jet1 j(value);
    j.n = size;
    std::fill(j.d, j.d + size, 0.0);
    j.d[index] = 1.0;
    return j;
  }
  double grad(int i) const { return i < n ? d[i] : 0.0; }
};

// Value, gradient and lower-triangular Hessian (packed row-wise: (i, j) with
// j <= i at i*(i+1)/2 + j).
template <int N>
struct Jet2 {
  static constexpr int kPacked = N * (N + 1) / 2;
  double v = 0.0;
  int n = 0;
  double g[N];
  double h[kPacked];

  Jet2() = default;
  Jet2(double value) : v(value), n(0) {}  // NOLINT: implicit from constants
  Jet2(const Jet2& o) : v(o.v), n(o.n) {
    std::copy(o.g, o.g + n, g);
    std::copy(o.h, o.h + n * (n + 1) / 2, h);
  }
  Jet2& operator=(const Jet2& o) {
    v = o.v;
    n = o.n;
    std::copy(o.g, o.g + n, g);
    std::copy(o.h, o.h + n * (n + 1) / 2, h);
    return *this;
  }
  static Jet2 variable(double value, int index, int size) {
    Jet2 j(value);
    j.n = size;
    std::fill(j.g, j.g + size, 0.0);
    std::fill(j.h, j.h + size * (size + 1) / 2, 0.0);
    j.g[index] = 1.0;
    return j;
  }
  double grad(int i) const { return i < n ? g[i] : 0.0; }
  double hess(int i, int j) const {
    if (j > i) std::swap(i, j);
    return i < n ? h[i * (i + 1) / 2 + j] : 0.0;
  }
};

// Structural dependency tracking: which inputs a value depends on, and which
// input pairs its second derivative may couple. Also carries the value so that
// value-dependent branches follow the same path as at the evaluation point.
template <int N>
struct Pattern {
  double v = 0.0;
  std::bitset<N> dep;
  std::bitset<N> hess[N];  // symmetric

  Pattern() = default;
  Pattern(double value) : v(value) {}  // NOLINT: implicit from constants
  static Pattern variable(double value, int index, int /*size*/) {
    Pattern p(value);
    p.dep.set(index);
    return p;
  }
};

template <class T>
struct IsJet : std::false_type {};

// ---- value access -------------------------------------------------------------
inline double value(double x) {
  return x;
}
template <int N>
double value(const Jet1<N>& x) {
  return x.v;
}
template <int N>
double value(const Jet2<N>& x) {
  return x.v;
}
template <int N>
double value(const Pattern<N>& x) {
  return x.v;
}

// ---- Jet1 arithmetic ------------------------------------------------------------
namespace detail {
// result = a*x + b*y (gradients), lengths may differ (missing entries are zero).
template <int N>
inline void axpby1(double a, const Jet1<N>& x, double b, const Jet1<N>& y, Jet1<N>& r) {
  const int n = std::max(x.n, y.n);
  for (int i = 0; i < n; ++i) r.d[i] = a * x.grad(i) + b * y.grad(i);
  r.n = n;
}
template <int N>
inline Jet1<N> unary1(const Jet1<N>& x, double f, double df) {
  Jet1<N> r(f);
  r.n = x.n;
  for (int i = 0; i < x.n; ++i) r.d[i] = df * x.d[i];
  return r;
}
}  // namespace detail

template <int N>
Jet1<N> operator+(const Jet1<N>& a, const Jet1<N>& b) {
  Jet1<N> r(a.v + b.v);
  detail::axpby1(1.0, a, 1.0, b, r);
  return r;
}
template <int N>
Jet1<N> operator-(const Jet1<N>& a, const Jet1<N>& b) {
  Jet1<N> r(a.v - b.v);
  detail::axpby1(1.0, a, -1.0, b, r);
  return r;
}
template <int N>
Jet1<N> operator*(const Jet1<N>& a, const Jet1<N>& b) {
  Jet1<N> r(a.v * b.v);
  detail::axpby1(b.v, a, a.v, b, r);
  return r;
}
template <int N>
Jet1<N> operator/(const Jet1<N>& a, const Jet1<N>& b) {
  const double inv = 1.0 / b.v;
  Jet1<N> r(a.v * inv);
  detail::axpby1(inv, a, -a.v * inv * inv, b, r);
  return r;
}
template <int N>
Jet1<N> operator-(const Jet1<N>& a) {
  return detail::unary1(a, -a.v, -1.0);
}
template <int N>
Jet1<N> operator+(const Jet1<N>& a, double b) {
  Jet1<N> r(a);
  r.v += b;
  return r;
}
template <int N>
Jet1<N> operator+(double a, const Jet1<N>& b) {
  return b + a;
}
template <int N>
Jet1<N> operator-(const Jet1<N>& a, double b) {
  return a + (-b);
}
template <int N>
Jet1<N> operator-(double a, const Jet1<N>& b) {
  return detail::unary1(b, a - b.v, -1.0);
}
template <int N>
Jet1<N> operator*(const Jet1<N>& a, double b) {
  return detail::unary1(a, a.v * b, b);
}
template <int N>
Jet1<N> operator*(double a, const Jet1<N>& b) {
  return detail::unary1(b, a * b.v, a);
}
template <int N>
Jet1<N> operator/(const Jet1<N>& a, double b) {
  return detail::unary1(a, a.v / b, 1.0 / b);
}
template <int N>
Jet1<N> operator/(double a, const Jet1<N>& b) {
  return detail::unary1(b, a / b.v, -a / (b.v * b.v));
}

// ---- Jet2 arithmetic ------------------------------------------------------------
namespace detail {
// r = f(x) with derivatives df, d2f.
template <int N>
inline Jet2<N> unary2(const Jet2<N>& x, double f, double df, double d2f) {
  Jet2<N> r(f);
  const int n = x.n;
  r.n = n;
  for (int i = 0; i < n; ++i) r.g[i] = df * x.g[i];
  for (int i = 0, k = 0; i < n; ++i)
    for (int j = 0; j <= i; ++j, ++k) r.h[k] = df * x.h[k] + d2f * x.g[i] * x.g[j];
  return r;
}
// r = F(a, b) with partials Fa, Fb, Faa, Fab, Fbb.
template <int N>
inline Jet2<N> binary2(const Jet2<N>& a, const Jet2<N>& b, double f, double fa, double fb,
                       double faa, double fab, double fbb) {
  Jet2<N> r(f);
  const int n = std::max(a.n, b.n);
  r.n = n;
  for (int i = 0; i < n; ++i) r.g[i] = fa * a.grad(i) + fb * b.grad(i);
  for (int i = 0, k = 0; i < n; ++i) {
    const double ai = a.grad(i), bi = b.grad(i);
    for (int j = 0; j <= i; ++j, ++k) {
      const double aj = a.grad(j), bj = b.grad(j);
      const double ha = i < a.n ? a.h[k] : 0.0;
      const double hb = i < b.n ? b.h[k] : 0.0;
      r.h[k] = fa * ha + fb * hb + faa * ai * aj + fab * (ai * bj + bi * aj) + fbb * bi * bj;
    }
  }
  return r;
}
}  // namespace detail

template <int N>
Jet2<N> operator+(const Jet2<N>& a, const Jet2<N>& b) {
  return detail::binary2(a, b, a.v + b.v, 1.0, 1.0, 0.0, 0.0, 0.0);
}
template <int N>
Jet2<N> operator-(const Jet2<N>& a, const Jet2<N>& b) {
  return detail::binary2(a, b, a.v - b.v, 1.0, -1.0, 0.0, 0.0, 0.0);
}
template <int N>
Jet2<N> operator*(const Jet2<N>& a, const Jet2<N>& b) {
  return detail::binary2(a, b, a.v * b.v, b.v, a.v, 0.0, 1.0, 0.0);
}
template <int N>
Jet2<N> operator/(const Jet2<N>& a, const Jet2<N>& b) {
  const double ib = 1.0 / b.v;
  return detail::binary2(a, b, a.v * ib, ib, -a.v * ib * ib, 0.0, -ib * ib,
                         2.0 * a.v * ib * ib * ib);
}
template <int N>
Jet2<N> operator-(const Jet2<N>& a) {
  return detail::unary2(a, -a.v, -1.0, 0.0);
}
template <int N>
Jet2<N> operator+(const Jet2<N>& a, double b) {
  Jet2<N> r(a);
  r.v += b;
  return r;
}
template <int N>
Jet2<N> operator+(double a, const Jet2<N>& b) {
  return b + a;
}
template <int N>
Jet2<N> operator-(const Jet2<N>& a, double b) {
  return a + (-b);
}
template <int N>
Jet2<N> operator-(double a, const Jet2<N>& b) {
  return detail::unary2(b, a - b.v, -1.0, 0.0);
}
template <int N>
Jet2<N> operator*(const Jet2<N>& a, double b) {
  return detail::unary2(a, a.v * b, b, 0.0);
}
template <int N>
Jet2<N> operator*(double a, const Jet2<N>& b) {
  return detail::unary2(b, a * b.v, a, 0.0);
}
template <int N>
Jet2<N> operator/(const Jet2<N>& a, double b) {
  return detail::unary2(a, a.v / b, 1.0 / b, 0.0);
}
template <int N>
Jet2<N> operator/(double a, const Jet2<N>& b) {
  const double ib = 1.0 / b.v;
  return detail::unary2(b, a * ib, -a * ib * ib, 2.0 * a * ib * ib * ib);
}

// ---- Pattern arithmetic -----------------------------------------------------------
namespace detail {
template <int N, class Bits>
inline void outerOr(Pattern<N>& r, const Bits& a, const Bits& b) {
  for (int i = 0; i < N; ++i) {
    if (a[i]) r.hess[i] |= b;
    if (b[i]) r.hess[i] |= a;
  }
}
template <int N>
inline Pattern<N> linear(const Pattern<N>& a, const Pattern<N>& b, double v) {
  Pattern<N> r(v);
  r.dep = a.dep | b.dep;
  for (int i = 0; i < N; ++i) r.hess[i] = a.hess[i] | b.hess[i];
  return r;
}
template <int N>
inline Pattern<N> nonlinear(const Pattern<N>& a, double v) {
  Pattern<N> r(v);
  r.dep = a.dep;
  for (int i = 0; i < N; ++i) r.hess[i] = a.hess[i];
  outerOr(r, a.dep, a.dep);
  return r;
}
}  // namespace detail

template <int N>
Pattern<N> operator+(const Pattern<N>& a, const Pattern<N>& b) {
  return detail::linear(a, b, a.v + b.v);
}
template <int N>
Pattern<N> operator-(const Pattern<N>& a, const Pattern<N>& b) {
  return detail::linear(a, b, a.v - b.v);
}
template <int N>
Pattern<N> operator*(const Pattern<N>& a, const Pattern<N>& b) {
  Pattern<N> r = detail::linear(a, b, a.v * b.v);
  detail::outerOr(r, a.dep, b.dep);
  return r;
}
template <int N>
Pattern<N> operator/(const Pattern<N>& a, const Pattern<N>& b) {
  Pattern<N> r = detail::linear(a, b, a.v / b.v);
  detail::outerOr(r, a.dep | b.dep, b.dep);
  return r;
}
template <int N>
Pattern<N> operator-(const Pattern<N>& a) {
  Pattern<N> r(a);
  r.v = -a.v;
  return r;
}
template <int N>
Pattern<N> operator+(const Pattern<N>& a, double b) {
  Pattern<N> r(a);
  r.v += b;
  return r;
}
template <int N>
Pattern<N> operator+(double a, const Pattern<N>& b) {
  return b + a;
}
template <int N>
Pattern<N> operator-(const Pattern<N>& a, double b) {
  return a + (-b);
}
template <int N>
Pattern<N> operator-(double a, const Pattern<N>& b) {
  Pattern<N> r(b);
  r.v = a - b.v;
  return r;
}
template <int N>
Pattern<N> operator*(const Pattern<N>& a, double b) {
  Pattern<N> r(a);
  r.v *= b;
  return r;
}
template <int N>
Pattern<N> operator*(double a, const Pattern<N>& b) {
  return b * a;
}
template <int N>
Pattern<N> operator/(const Pattern<N>& a, double b) {
  Pattern<N> r(a);
  r.v /= b;
  return r;
}
template <int N>
Pattern<N> operator/(double a, const Pattern<N>& b) {
  return detail::nonlinear(b, a / b.v);
}

// ---- compound assignment and comparisons (on values) ------------------------------
#define OCELOT_AD_COMPOUND(T)                    \
  template <int N>                               \
  T<N>& operator+=(T<N>& a, const T<N>& b) {     \
    return a = a + b;                            \
  }                                              \
  template <int N>                               \
  T<N>& operator-=(T<N>& a, const T<N>& b) {     \
    return a = a - b;                            \
  }                                              \
  template <int N>                               \
  T<N>& operator*=(T<N>& a, const T<N>& b) {     \
    return a = a * b;                            \
  }                                              \
  template <int N>                               \
  T<N>& operator/=(T<N>& a, const T<N>& b) {     \
    return a = a / b;                            \
  }                                              \
  template <int N>                               \
  T<N>& operator+=(T<N>& a, double b) {          \
    a.v += b;                                    \
    return a;                                    \
  }                                              \
  template <int N>                               \
  T<N>& operator-=(T<N>& a, double b) {          \
    a.v -= b;                                    \
    return a;                                    \
  }                                              \
  template <int N>                               \
  T<N>& operator*=(T<N>& a, double b) {          \
    return a = a * b;                            \
  }                                              \
  template <int N>                               \
  T<N>& operator/=(T<N>& a, double b) {          \
    return a = a / b;                            \
  }                                              \
  template <int N>                               \
  bool operator<(const T<N>& a, const T<N>& b) { \
    return a.v < b.v;                            \
  }                                              \
  template <int N>                               \
  bool operator>(const T<N>& a, const T<N>& b) { \
    return a.v > b.v;                            \
  }                                              \
  template <int N>                               \
  bool operator<(const T<N>& a, double b) {      \
    return a.v < b;                              \
  }                                              \
  template <int N>                               \
  bool operator>(const T<N>& a, double b) {      \
    return a.v > b;                              \
  }                                              \
  template <int N>                               \
  bool operator<(double a, const T<N>& b) {      \
    return a < b.v;                              \
  }                                              \
  template <int N>                               \
  bool operator>(double a, const T<N>& b) {      \
    return a > b.v;                              \
  }
OCELOT_AD_COMPOUND(Jet1)
OCELOT_AD_COMPOUND(Jet2)
OCELOT_AD_COMPOUND(Pattern)
#undef OCELOT_AD_COMPOUND

// ---- elementary functions ----------------------------------------------------------
// Each is defined once through (f, f', f'') and applied to every scalar type.
namespace detail {
template <int N>
Jet1<N> apply(const Jet1<N>& x, double f, double df, double /*d2f*/) {
  return unary1(x, f, df);
}
template <int N>
Jet2<N> apply(const Jet2<N>& x, double f, double df, double d2f) {
  return unary2(x, f, df, d2f);
}
template <int N>
Pattern<N> apply(const Pattern<N>& x, double f, double /*df*/, double d2f) {
  (void)d2f;
  return nonlinear(x, f);
}
}  // namespace detail

#define OCELOT_AD_UNARY(name, F, DF, D2F)      \
  template <class T>                           \
  auto name(const T& x)->decltype(x.v, T()) {  \
    const double v = x.v;                      \
    (void)v;                                   \
    return detail::apply(x, (F), (DF), (D2F)); \
  }
OCELOT_AD_UNARY(sin, std::sin(v), std::cos(v), -std::sin(v))
OCELOT_AD_UNARY(cos, std::cos(v), -std::sin(v), -std::cos(v))
OCELOT_AD_UNARY(exp, std::exp(v), std::exp(v), std::exp(v))
OCELOT_AD_UNARY(log, std::log(v), 1.0 / v, -1.0 / (v * v))
OCELOT_AD_UNARY(sqrt, std::sqrt(v), 0.5 / std::sqrt(v), -0.25 / (v * std::sqrt(v)))
OCELOT_AD_UNARY(tanh, std::tanh(v), 1.0 - std::tanh(v) * std::tanh(v),
                -2.0 * std::tanh(v) * (1.0 - std::tanh(v) * std::tanh(v)))
OCELOT_AD_UNARY(cosh, std::cosh(v), std::sinh(v), std::cosh(v))
OCELOT_AD_UNARY(sinh, std::sinh(v), std::cosh(v), std::sinh(v))
OCELOT_AD_UNARY(atan, std::atan(v), 1.0 / (1.0 + v * v), -2.0 * v / ((1.0 + v * v) * (1.0 + v * v)))
// Hyperbolic secant, the paper's contact activation: sech' = -sech tanh,
// sech'' = sech (tanh^2 - sech^2).
OCELOT_AD_UNARY(sech, 1.0 / std::cosh(v), -std::tanh(v) / std::cosh(v),
                (std::tanh(v) * std::tanh(v) - 1.0 / (std::cosh(v) * std::cosh(v))) / std::cosh(v))
#undef OCELOT_AD_UNARY

inline double sech(double x) {
  return 1.0 / std::cosh(x);
}
template <class T>
T square(const T& x) {
  return x * x;
}
template <class T>
auto pow(const T& x, double p) -> decltype(x.v, T()) {
  const double v = x.v;
  return detail::apply(x, std::pow(v, p), p * std::pow(v, p - 1.0),
                       p * (p - 1.0) * std::pow(v, p - 2.0));
}

// ---- external functions -----------------------------------------------------------
// y = phi(x_0..x_{n-1}) for a function evaluated outside AD (e.g. analytic rigid-
// body kinematics or a walking surface): given phi's value, gradient (n) and
// Hessian (n x n, row-major) at the values of x, propagate the derivatives.
inline double external(const double* /*x*/, int /*n*/, double value, const double* /*grad*/,
                       const double* /*hess*/) {
  return value;
}
template <int N>
Jet1<N> external(const Jet1<N>* x, int n, double value, const double* grad, const double*) {
  Jet1<N> r(value);
  int m = 0;
  for (int j = 0; j < n; ++j) m = std::max(m, x[j].n);
  r.n = m;
  for (int i = 0; i < m; ++i) {
    double s = 0;
    for (int j = 0; j < n; ++j) s += grad[j] * x[j].grad(i);
    r.d[i] = s;
  }
  return r;
}
template <int N>
Jet2<N> external(const Jet2<N>* x, int n, double value, const double* grad, const double* hess) {
  Jet2<N> r(value);
  int m = 0;
  for (int j = 0; j < n; ++j) m = std::max(m, x[j].n);
  r.n = m;
  for (int i = 0; i < m; ++i) {
    double s = 0;
    for (int j = 0; j < n; ++j) s += grad[j] * x[j].grad(i);
    r.g[i] = s;
  }
  for (int i = 0, k = 0; i < m; ++i)
    for (int l = 0; l <= i; ++l, ++k) {
      double s = 0;
      for (int j = 0; j < n; ++j) {
        if (grad[j] != 0.0 && i < x[j].n) s += grad[j] * x[j].h[k];
        for (int q = 0; q < n; ++q) s += hess[j * n + q] * x[j].grad(i) * x[q].grad(l);
      }
      r.h[k] = s;
    }
  return r;
}
template <int N>
Pattern<N> external(const Pattern<N>* x, int n, double value, const double*, const double*) {
  Pattern<N> r(value);
  for (int j = 0; j < n; ++j) {
    r.dep |= x[j].dep;
    for (int i = 0; i < N; ++i) r.hess[i] |= x[j].hess[i];
  }
  detail::outerOr(r, r.dep, r.dep);
  return r;
}

// ---- the adapter --------------------------------------------------------------------
// Largest local input size handled by automatic differentiation; larger
// functions should provide hand-written derivatives.
constexpr int kMaxInputs = 64;

template <class F>
class AutoDiffFunction final : public KnotFunction {
 public:
  AutoDiffFunction(std::string name, std::vector<FunctionInput> inputs, int output_size, F f,
                   std::vector<std::string> output_names)
      : name_(std::move(name)),
        inputs_(std::move(inputs)),
        m_(output_size),
        f_(std::move(f)),
        output_names_(std::move(output_names)) {
    n_ = 0;
    for (const auto& in : inputs_) n_ += in.size;
    if (n_ > kMaxInputs)
      throw Error("function '" + name_ + "' reads " + std::to_string(n_) +
                  " inputs; automatic differentiation supports at most " +
                  std::to_string(kMaxInputs) + ": split it or write its derivatives by hand");
    detectSparsity();
  }

  std::string name() const override { return name_; }
  std::vector<FunctionInput> inputs() const override { return inputs_; }
  int outputSize() const override { return m_; }
  std::string outputName(int row) const override {
    return row < static_cast<int>(output_names_.size()) ? output_names_[row]
                                                        : KnotFunction::outputName(row);
  }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }

  void evaluate(const double* z, const KnotContext& ctx, FunctionData*,
                double* out) const override {
    f_(z, ctx, out);
  }
  void jacobian(const double* z, const KnotContext& ctx, FunctionData*,
                double* values) const override {
    if (n_ <= 16)
      jacobianImpl<16>(z, ctx, values);
    else
      jacobianImpl<kMaxInputs>(z, ctx, values);
  }
  void hessian(const double* z, const KnotContext& ctx, FunctionData*, const double* w,
               double* values) const override {
    hessianDispatch(z, ctx, w, values);
  }

 private:
  template <class T, class Seed>
  void seeded(const double* z, T* zt, Seed seed) const {
    for (int i = 0; i < n_; ++i) zt[i] = seed(z[i], i);
  }
  template <int N>
  void jacobianImpl(const double* z, const KnotContext& ctx, double* values) const {
    thread_local std::vector<Jet1<N>> zt, out;
    zt.resize(n_);
    out.resize(m_);
    for (int i = 0; i < n_; ++i) zt[i] = Jet1<N>::variable(z[i], i, n_);
    f_(static_cast<const Jet1<N>*>(zt.data()), ctx, out.data());
    for (int k = 0; k < jac_.nnz(); ++k) values[k] = out[jac_.rows[k]].grad(jac_.cols[k]);
  }
  // One pass with every input active costs O(n^2) per operation. When each
  // output's second derivatives involve only a few inputs, one pass per output
  // with only those inputs active (the rest are constants) is much cheaper.
  void hessianDispatch(const double* z, const KnotContext& ctx, const double* w,
                       double* values) const {
    if (!per_output_) {
      if (n_ <= 16)
        hessianImpl<16>(z, ctx, w, values);
      else
        hessianImpl<kMaxInputs>(z, ctx, w, values);
      return;
    }
    std::fill(values, values + hes_.nnz(), 0.0);
    for (int r = 0; r < m_; ++r) {
      if (w[r] == 0.0 || active_[r].empty()) continue;
      if (active_[r].size() <= 8)
        outputHessian<8>(r, z, ctx, w[r], values);
      else if (active_[r].size() <= 16)
        outputHessian<16>(r, z, ctx, w[r], values);
      else
        outputHessian<kMaxInputs>(r, z, ctx, w[r], values);
    }
  }
  template <int N>
  void outputHessian(int r, const double* z, const KnotContext& ctx, double w,
                     double* values) const {
    thread_local std::vector<Jet2<N>> zt, out;
    zt.resize(n_);
    out.resize(m_);
    for (int i = 0; i < n_; ++i) zt[i] = Jet2<N>(z[i]);
    const auto& act = active_[r];
    const int k = static_cast<int>(act.size());
    for (int c = 0; c < k; ++c) zt[act[c]] = Jet2<N>::variable(z[act[c]], c, k);
    f_(static_cast<const Jet2<N>*>(zt.data()), ctx, out.data());
    for (const auto& e : entries_[r]) values[e.k] += w * out[r].hess(e.ci, e.cj);
  }
  template <int N>
  void hessianImpl(const double* z, const KnotContext& ctx, const double* w, double* values) const {
    thread_local std::vector<Jet2<N>> zt, out;
    zt.resize(n_);
    out.resize(m_);
    for (int i = 0; i < n_; ++i) zt[i] = Jet2<N>::variable(z[i], i, n_);
    f_(static_cast<const Jet2<N>*>(zt.data()), ctx, out.data());
    std::fill(values, values + hes_.nnz(), 0.0);
    for (int r = 0; r < m_; ++r) {
      if (w[r] == 0.0) continue;
      for (int k = 0; k < hes_.nnz(); ++k)
        values[k] += w[r] * out[r].hess(hes_.rows[k], hes_.cols[k]);
    }
  }
  void detectSparsity() {
    using P = Pattern<kMaxInputs>;
    std::vector<P> zt(n_), out(m_);
    std::vector<std::bitset<kMaxInputs>> jac(m_), hes(n_);
    out_hess_.assign(m_, std::vector<std::bitset<kMaxInputs>>(n_));
    // Union over a few seeded points so that value-dependent branches are covered.
    std::mt19937 rng(12345);
    std::uniform_real_distribution<double> dist(0.1, 0.9);
    for (int trial = 0; trial < 3; ++trial) {
      for (int i = 0; i < n_; ++i) zt[i] = P::variable(dist(rng), i, n_);
      KnotContext ctx;
      f_(static_cast<const P*>(zt.data()), ctx, out.data());
      for (int r = 0; r < m_; ++r) {
        jac[r] |= out[r].dep;
        for (int i = 0; i < n_; ++i) {
          hes[i] |= out[r].hess[i];
          out_hess_[r][i] |= out[r].hess[i];
        }
      }
    }
    for (int r = 0; r < m_; ++r)
      for (int c = 0; c < n_; ++c)
        if (jac[r][c]) jac_.add(r, c);
    for (int i = 0; i < n_; ++i)
      for (int j = 0; j <= i; ++j)
        if (hes[i][j]) hes_.add(i, j);
    // Inputs active in each output's second derivatives, and the cost model.
    active_.assign(m_, {});
    entries_.assign(m_, {});
    long per_output_cost = 0;
    for (int r = 0; r < m_; ++r) {
      std::vector<int> local(n_, -1);
      for (int i = 0; i < n_; ++i)
        if (out_hess_[r][i].any()) {
          local[i] = static_cast<int>(active_[r].size());
          active_[r].push_back(i);
        }
      for (int k = 0; k < hes_.nnz(); ++k) {
        const int a = hes_.rows[k], b = hes_.cols[k];
        if (out_hess_[r][a][b]) entries_[r].push_back({k, local[a], local[b]});
      }
      const long a = static_cast<long>(active_[r].size());
      per_output_cost += a * a;
    }
    per_output_ = m_ > 1 && 2 * per_output_cost < static_cast<long>(n_) * n_;
    out_hess_.clear();
  }

  std::string name_;
  std::vector<FunctionInput> inputs_;
  int n_ = 0;
  int m_ = 0;
  F f_;
  std::vector<std::string> output_names_;
  Sparsity jac_, hes_;
  struct Entry {
    int k, ci, cj;  // pattern entry and its local indices among the active inputs
  };
  bool per_output_ = false;
  std::vector<std::vector<int>> active_;
  std::vector<std::vector<Entry>> entries_;
  std::vector<std::vector<std::bitset<kMaxInputs>>> out_hess_;  // only during detection
};

}  // namespace ocelot::ad

namespace ocelot {

// Build a knot function from a generic lambda `f(const T* z, const KnotContext&, T* out)`.
template <class F>
KnotFunctionPtr makeAutoDiffFunction(std::string name, std::vector<FunctionInput> inputs,
                                     int output_size, F f,
                                     std::vector<std::string> output_names = {}) {
  return std::make_shared<ad::AutoDiffFunction<F>>(std::move(name), std::move(inputs), output_size,
                                                   std::move(f), std::move(output_names));
}

}  // namespace ocelot
