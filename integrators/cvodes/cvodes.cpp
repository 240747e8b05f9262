// Variable-step, error-controlled integration of one interval with SUNDIALS
// CVODES (BDF or Adams), in normalised time s in [0, 1]:
//   dx/ds = h f(x, u(s), p, t0 + s h),   u(s) = (1 - s) u0 + s u1,
//   d = x1 - x(1).
// The defect Jacobian comes from CVODES forward sensitivities w.r.t.
// [x0, u0, u1, p, h] (user-supplied sensitivity right-hand side, built from the
// sparse f_z). Second derivatives are not available: providesExactHessian() is
// false and defectHessian() throws.
//
// Everything CVODES needs (memory, vectors, matrix, linear solver) is created in
// createData() and reused: each call re-initialises with CVodeReInit and
// CVodeSensReInit. createData() also runs one integration of xdot = 0 so that the
// buffers CVODES allocates lazily in its first step exist before the first real
// call. The KLU solver keeps its symbolic analysis and pivot order across calls
// (CVODES would redo both at every re-initialisation): it refactors in place and
// only factors afresh when KLU's condition estimate degrades.
#include <cvodes/cvodes.h>
#include <nvector/nvector_serial.h>
#include <sundials/sundials_context.h>
#include <sunlinsol/sunlinsol_dense.h>
#include <sunlinsol/sunlinsol_klu.h>
#include <sunmatrix/sunmatrix_dense.h>
#include <sunmatrix/sunmatrix_sparse.h>

#include <algorithm>
#include <cassert>
#include <cmath>
#include <cstdio>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "../common/dynamics_view.hpp"
#include "../common/example_config.hpp"
#include "../common/sparse.hpp"
#include "ocelot/error.hpp"
#include "ocelot/plugin.hpp"

namespace ocelot::integrators {
namespace {

struct CvodesOptions {
  double rtol = 1e-8;
  double atol = 1e-10;
  int max_steps = 10000;
  bool bdf = true;
  enum class LinearSolver { Auto, Dense, Sparse } linear_solver = LinearSolver::Auto;
  bool staggered = true;
  bool sensitivity_error_control = true;
};

class CvodesIntegrator final : public Integrator {
 public:
  explicit CvodesIntegrator(CvodesOptions options) : opt_(options) {}

  void setup(const ContinuousDynamics& dynamics) override;
  bool providesExactHessian() const override { return false; }
  const Sparsity& defectJacobianSparsity() const override { return jac_sparsity_; }
  const Sparsity& defectHessianSparsity() const override { return hes_sparsity_; }

  std::unique_ptr<IntegratorData> createData() const override;
  void defect(const double* w, const IntervalContext& ctx, IntegratorData& data,
              double* d) const override;
  void defectJacobian(const double* w, const IntervalContext& ctx, IntegratorData& data,
                      double* values) const override;
  void defectHessian(const double*, const IntervalContext&, IntegratorData&, const double*,
                     double*) const override {
    throw Error(
        "integrator 'cvodes' provides no second derivatives of its defect; use a "
        "limited-memory (quasi-Newton) Hessian approximation in the solver, or choose an "
        "integrator with an exact Hessian (trapezoidal, rk4, euler)");
  }

 private:
  class Data;
  static int rhs(realtype s, N_Vector y, N_Vector ydot, void* user);
  static int jacobian(realtype s, N_Vector y, N_Vector fy, SUNMatrix J, void* user, N_Vector,
                      N_Vector, N_Vector);
  static int sensitivityRhs(int ns, realtype s, N_Vector y, N_Vector ydot, N_Vector* ys,
                            N_Vector* ysdot, void* user, N_Vector, N_Vector);
  static void errorHandler(int code, const char* module, const char* function, char* msg,
                           void* user);

  void checkSetup(const char* call) const;
  // KLU's initialize, which CVODES calls at every re-initialisation: keeps the
  // analysis and factors once they exist.
  static int keepKluFactorization(SUNLinearSolver ls);
  void integrate(const double* w, const IntervalContext& ctx, Data& data, bool sens) const;
  // z = [x, u(s), p] and the context at s.
  void knotAt(double s, const double* x, Data& data) const;
  int numSensitivities() const { return interval_.nx + 2 * interval_.nu + interval_.np + 1; }

  CvodesOptions opt_;
  DynamicsView view_;
  bool ready_ = false;
  bool sparse_ = false;
  SparsePattern jx_csc_;     // (f_x | I) stored column by column (the pattern of its transpose)
  std::vector<int> jx_src_;  // storage index in f_z of each entry, -1 for an added diagonal
  SparsePattern d_;          // defect Jacobian pattern
  std::vector<int> d_sens_;  // sensitivity index of each entry, -1 for the x1 identity
  Sparsity jac_sparsity_, hes_sparsity_;
};

class CvodesIntegrator::Data final : public IntegratorData {
 public:
  ~Data() override {
    if (mem) CVodeFree(&mem);
    if (ls) SUNLinSolFree(ls);
    if (mat) SUNMatDestroy(mat);
    if (ys) N_VDestroyVectorArray(ys, ns);
    if (y) N_VDestroy(y);
    if (sun) SUNContext_Free(&sun);
  }
  const CvodesIntegrator* self = nullptr;
  SUNContext sun = nullptr;
  void* mem = nullptr;
  N_Vector y = nullptr;
  N_Vector* ys = nullptr;
  int ns = 0;
  SUNMatrix mat = nullptr;
  SUNLinearSolver ls = nullptr;
  std::unique_ptr<DynamicsData> dyn;
  std::vector<double> z, f, fz, scratch;
  std::vector<double*> ys_in, ys_out;  // data pointers of the sensitivity vectors
  const double* w = nullptr;
  IntervalContext ctx;
  KnotContext knot;
  std::exception_ptr error;
  char message[512] = {0};  // last CVODES error message
  bool warm_up = false;     // callbacks return zeros: xdot = 0
  std::vector<double> zero_w;
};

void CvodesIntegrator::setup(const ContinuousDynamics& dynamics) {
  view_.setup(dynamics, "cvodes");
  interval_ = intervalLayoutOf(view_);
  const IntervalLayout& L = interval_;
  const int nx = L.nx, nu = L.nu, np = L.np, nw = L.size();
  const SparsePattern& fz = view_.jacobian();

  // f_x with its diagonal (the Newton matrix I - gamma J needs it stored).
  std::vector<Entry> e;
  for (int r = 0; r < nx; ++r) {
    e.emplace_back(r, r, 1.0);
    for (SparsePattern::InnerIterator it(fz, r); it; ++it)
      if (it.col() < nx) e.emplace_back(r, it.col(), 1.0);
  }
  const SparsePattern jx = patternFromEntries(nx, nx, e);
  std::vector<int> src;
  jx_csc_ = transposeWithSource(jx, src);
  jx_src_.resize(src.size());
  for (int col = 0; col < nx; ++col)
    for (int q = jx_csc_.outerIndexPtr()[col]; q < jx_csc_.outerIndexPtr()[col + 1]; ++q)
      jx_src_[q] = findEntry(fz, jx_csc_.innerIndexPtr()[q], col);
  switch (opt_.linear_solver) {
    case CvodesOptions::LinearSolver::Dense:
      sparse_ = false;
      break;
    case CvodesOptions::LinearSolver::Sparse:
      sparse_ = true;
      break;
    case CvodesOptions::LinearSolver::Auto:
      sparse_ = nx >= 20 && jx.nonZeros() <= 0.2 * static_cast<double>(nx) * nx;
      break;
  }

  // Structure of the flow's sensitivities: x(1) depends on x0_j iff state j is
  // reachable in the dependency graph of f_x (transitive closure), and on u, p
  // through that closure times f_u, f_p.
  SparsePattern closure = jx;
  for (;;) {
    SparsePattern next = structuralUnion(closure, structuralProduct(closure, closure));
    if (next.nonZeros() == closure.nonZeros()) break;
    closure = next;
  }
  const SparsePattern reach = structuralProduct(closure, fz);
  e.clear();
  for (int r = 0; r < nx; ++r) {
    e.emplace_back(r, L.x1() + r, 1.0);
    e.emplace_back(r, L.h(), 1.0);
    for (SparsePattern::InnerIterator it(closure, r); it; ++it)
      e.emplace_back(r, L.x0() + it.col(), 1.0);
    for (SparsePattern::InnerIterator it(reach, r); it; ++it) {
      const int c = it.col();
      if (c < nx) continue;
      if (c < nx + nu) {
        e.emplace_back(r, L.u0() + c - nx, 1.0);
        e.emplace_back(r, L.u1() + c - nx, 1.0);
      } else {
        e.emplace_back(r, L.p() + c - nx - nu, 1.0);
      }
    }
  }
  d_ = patternFromEntries(nx, nw, e);
  d_sens_.resize(d_.nonZeros());
  for (int r = 0; r < nx; ++r)
    for (int q = d_.outerIndexPtr()[r]; q < d_.outerIndexPtr()[r + 1]; ++q) {
      const int c = d_.innerIndexPtr()[q];
      int sens = -1;  // x1
      if (c < L.u0())
        sens = c;  // x0
      else if (c < L.x1())
        sens = nx + (c - L.u0());  // u0
      else if (c >= L.u1() && c < L.p())
        sens = nx + nu + (c - L.u1());  // u1
      else if (c >= L.p() && c < L.h())
        sens = nx + 2 * nu + (c - L.p());  // p
      else if (c == L.h())
        sens = nx + 2 * nu + np;
      d_sens_[q] = sens;
    }
  jac_sparsity_ = toSparsity(d_);
  hes_sparsity_ = Sparsity{};
  ready_ = true;
}

void CvodesIntegrator::checkSetup(const char* call) const {
  if (!ready_) throw Error(std::string("integrator 'cvodes': ") + call + "() called before setup");
}

namespace {
void check(int flag, const char* call) {
  if (flag < 0)
    throw Error(std::string("integrator 'cvodes': ") + call + " failed with flag " +
                std::to_string(flag));
}
template <class T>
T* checkPtr(T* p, const char* call) {
  if (p == nullptr) throw Error(std::string("integrator 'cvodes': ") + call + " returned null");
  return p;
}
}  // namespace

std::unique_ptr<IntegratorData> CvodesIntegrator::createData() const {
  checkSetup("createData");
  const int nx = interval_.nx;
  auto d = std::make_unique<Data>();
  d->self = this;
  d->dyn = view_.dynamics().createData();
  d->z.assign(view_.nz(), 0.0);
  d->f.assign(nx, 0.0);
  d->fz.assign(view_.jacobian().nonZeros(), 0.0);
  d->scratch.assign(view_.scratchSize(), 0.0);
  d->ns = numSensitivities();
  d->ys_in.assign(d->ns, nullptr);
  d->ys_out.assign(d->ns, nullptr);

  check(SUNContext_Create(nullptr, &d->sun), "SUNContext_Create");
  d->y = checkPtr(N_VNew_Serial(nx, d->sun), "N_VNew_Serial");
  N_VConst(0.0, d->y);
  d->mem = checkPtr(CVodeCreate(opt_.bdf ? CV_BDF : CV_ADAMS, d->sun), "CVodeCreate");
  check(CVodeSetErrHandlerFn(d->mem, &CvodesIntegrator::errorHandler, d.get()),
        "CVodeSetErrHandlerFn");
  check(CVodeInit(d->mem, &CvodesIntegrator::rhs, 0.0, d->y), "CVodeInit");
  check(CVodeSetUserData(d->mem, d.get()), "CVodeSetUserData");
  check(CVodeSStolerances(d->mem, opt_.rtol, opt_.atol), "CVodeSStolerances");
  check(CVodeSetMaxNumSteps(d->mem, opt_.max_steps), "CVodeSetMaxNumSteps");
  if (sparse_) {
    d->mat =
        checkPtr(SUNSparseMatrix(nx, nx, jx_csc_.nonZeros(), CSC_MAT, d->sun), "SUNSparseMatrix");
    d->ls = checkPtr(SUNLinSol_KLU(d->y, d->mat, d->sun), "SUNLinSol_KLU");
  } else {
    d->mat = checkPtr(SUNDenseMatrix(nx, nx, d->sun), "SUNDenseMatrix");
    d->ls = checkPtr(SUNLinSol_Dense(d->y, d->mat, d->sun), "SUNLinSol_Dense");
  }
  check(CVodeSetLinearSolver(d->mem, d->ls, d->mat), "CVodeSetLinearSolver");
  check(CVodeSetJacFn(d->mem, &CvodesIntegrator::jacobian), "CVodeSetJacFn");

  d->ys = checkPtr(N_VCloneVectorArray(d->ns, d->y), "N_VCloneVectorArray");
  for (int j = 0; j < d->ns; ++j) N_VConst(0.0, d->ys[j]);
  const int ism = opt_.staggered ? CV_STAGGERED : CV_SIMULTANEOUS;
  check(CVodeSensInit(d->mem, d->ns, ism, &CvodesIntegrator::sensitivityRhs, d->ys),
        "CVodeSensInit");
  check(CVodeSensEEtolerances(d->mem), "CVodeSensEEtolerances");
  check(CVodeSetSensErrCon(d->mem, opt_.sensitivity_error_control ? SUNTRUE : SUNFALSE),
        "CVodeSetSensErrCon");
  check(CVodeSensToggleOff(d->mem), "CVodeSensToggleOff");
  if (sparse_) d->ls->ops->initialize = &CvodesIntegrator::keepKluFactorization;

  // One integration of xdot = 0, states and sensitivities, allocates what CVODES
  // allocates in its first step.
  d->zero_w.assign(interval_.size(), 0.0);
  d->warm_up = true;
  integrate(d->zero_w.data(), IntervalContext{}, *d, true);
  d->warm_up = false;
  if (sparse_) {
    // Factor afresh at the first real matrix (its pivot order is kept after that).
    static_cast<SUNLinearSolverContent_KLU>(d->ls->content)->first_factorize = 1;
  }
  return d;
}

int CvodesIntegrator::keepKluFactorization(SUNLinearSolver ls) {
  auto* content = static_cast<SUNLinearSolverContent_KLU>(ls->content);
  if (content->symbolic == nullptr || content->numeric == nullptr)
    return SUNLinSolInitialize_KLU(ls);
  content->last_flag = SUNLS_SUCCESS;
  return SUNLS_SUCCESS;
}

void CvodesIntegrator::knotAt(double s, const double* x, Data& d) const {
  const IntervalLayout& L = interval_;
  const double* w = d.w;
  std::copy(x, x + L.nx, d.z.begin());
  for (int i = 0; i < L.nu; ++i) d.z[L.nx + i] = (1.0 - s) * w[L.u0() + i] + s * w[L.u1() + i];
  std::copy(w + L.p(), w + L.p() + L.np, d.z.begin() + L.nx + L.nu);
  d.knot = stageContext(d.ctx, s, w[L.h()], false);
}

int CvodesIntegrator::rhs(realtype s, N_Vector y, N_Vector ydot, void* user) {
  Data& d = *static_cast<Data*>(user);
  const CvodesIntegrator& self = *d.self;
  try {
    if (d.warm_up) {
      N_VConst(0.0, ydot);
      return 0;
    }
    const int nx = self.interval_.nx;
    const double h = d.w[self.interval_.h()];
    self.knotAt(s, NV_DATA_S(y), d);
    double* out = NV_DATA_S(ydot);
    self.view_.dynamics().evaluate(d.z.data(), d.knot, *d.dyn, out);
    for (int r = 0; r < nx; ++r) {
      if (!std::isfinite(out[r])) return 1;  // recoverable: CVODES retries a smaller step
      out[r] *= h;
    }
    return 0;
  } catch (...) {
    d.error = std::current_exception();
    return -1;
  }
}

int CvodesIntegrator::jacobian(realtype s, N_Vector y, N_Vector, SUNMatrix J, void* user, N_Vector,
                               N_Vector, N_Vector) {
  Data& d = *static_cast<Data*>(user);
  const CvodesIntegrator& self = *d.self;
  try {
    const int nx = self.interval_.nx;
    const double h = d.w[self.interval_.h()];
    self.knotAt(s, NV_DATA_S(y), d);
    if (d.warm_up)
      std::fill(d.fz.begin(), d.fz.end(), 0.0);
    else
      self.view_.evalJacobian(d.z.data(), d.knot, *d.dyn, d.scratch.data(), d.fz.data());
    if (self.sparse_) {
      const SparsePattern& p = self.jx_csc_;
      sunindextype* colptr = SM_INDEXPTRS_S(J);
      sunindextype* rowval = SM_INDEXVALS_S(J);
      realtype* val = SM_DATA_S(J);
      for (int c = 0; c <= nx; ++c) colptr[c] = p.outerIndexPtr()[c];
      for (int q = 0; q < p.nonZeros(); ++q) {
        rowval[q] = p.innerIndexPtr()[q];
        const int src = self.jx_src_[q];
        val[q] = src < 0 ? 0.0 : h * d.fz[src];
      }
    } else {
      SUNMatZero(J);
      const SparsePattern& fz = self.view_.jacobian();
      for (int r = 0; r < nx; ++r)
        for (int k = fz.outerIndexPtr()[r]; k < fz.outerIndexPtr()[r + 1]; ++k) {
          const int c = fz.innerIndexPtr()[k];
          if (c < nx) SM_ELEMENT_D(J, r, c) = h * d.fz[k];
        }
    }
    return 0;
  } catch (...) {
    d.error = std::current_exception();
    return -1;
  }
}

int CvodesIntegrator::sensitivityRhs(int ns, realtype s, N_Vector y, N_Vector ydot, N_Vector* ys,
                                     N_Vector* ysdot, void* user, N_Vector, N_Vector) {
  Data& d = *static_cast<Data*>(user);
  const CvodesIntegrator& self = *d.self;
  try {
    if (d.warm_up) {
      for (int j = 0; j < ns; ++j) N_VConst(0.0, ysdot[j]);
      return 0;
    }
    const IntervalLayout& L = self.interval_;
    const int nx = L.nx, nu = L.nu;
    const double h = d.w[L.h()];
    self.knotAt(s, NV_DATA_S(y), d);
    self.view_.evalJacobian(d.z.data(), d.knot, *d.dyn, d.scratch.data(), d.fz.data());
    for (int j = 0; j < ns; ++j) {
      d.ys_in[j] = NV_DATA_S(ys[j]);
      d.ys_out[j] = NV_DATA_S(ysdot[j]);
      std::fill(d.ys_out[j], d.ys_out[j] + nx, 0.0);
    }
    // f itself, for the h sensitivity: dx/ds = h f.
    const double* rate = NV_DATA_S(ydot);
    if (h != 0.0) {
      for (int r = 0; r < nx; ++r) d.f[r] = rate[r] / h;
    } else {
      self.view_.dynamics().evaluate(d.z.data(), d.knot, *d.dyn, d.f.data());
    }
    const SparsePattern& fz = self.view_.jacobian();
    double* const* in = d.ys_in.data();
    double* const* out = d.ys_out.data();
    const int su0 = nx, su1 = nx + nu, sp = nx + 2 * nu;
    for (int r = 0; r < nx; ++r) {
      for (int k = fz.outerIndexPtr()[r]; k < fz.outerIndexPtr()[r + 1]; ++k) {
        const int c = fz.innerIndexPtr()[k];
        const double v = h * d.fz[k];
        if (c < nx) {
          for (int j = 0; j < ns; ++j) out[j][r] += v * in[j][c];
        } else if (c < nx + nu) {
          out[su0 + c - nx][r] += (1.0 - s) * v;
          out[su1 + c - nx][r] += s * v;
        } else {
          out[sp + c - nx - nu][r] += v;
        }
      }
      out[ns - 1][r] += d.f[r];
    }
    return 0;
  } catch (...) {
    d.error = std::current_exception();
    return -1;
  }
}

void CvodesIntegrator::errorHandler(int code, const char* module, const char* function, char* msg,
                                    void* user) {
  Data& d = *static_cast<Data*>(user);
  if (code == CV_WARNING) return;
  std::snprintf(d.message, sizeof(d.message), "%s in %s: %s", module ? module : "CVODES",
                function ? function : "?", msg ? msg : "");
}

void CvodesIntegrator::integrate(const double* w, const IntervalContext& ctx, Data& d,
                                 bool sens) const {
  const IntervalLayout& L = interval_;
  const int nx = L.nx;
  d.w = w;
  d.ctx = ctx;
  d.error = nullptr;
  d.message[0] = '\0';
  std::copy(w + L.x0(), w + L.x0() + nx, NV_DATA_S(d.y));
  check(CVodeReInit(d.mem, 0.0, d.y), "CVodeReInit");
  check(CVodeSetStopTime(d.mem, 1.0), "CVodeSetStopTime");
  if (sens) {
    for (int j = 0; j < d.ns; ++j) {
      N_VConst(0.0, d.ys[j]);
      if (j < nx) NV_Ith_S(d.ys[j], j) = 1.0;
    }
    check(CVodeSensReInit(d.mem, opt_.staggered ? CV_STAGGERED : CV_SIMULTANEOUS, d.ys),
          "CVodeSensReInit");
  } else {
    check(CVodeSensToggleOff(d.mem), "CVodeSensToggleOff");
  }
  realtype reached = 0.0;
  const int flag = CVode(d.mem, 1.0, d.y, &reached, CV_NORMAL);
  if (d.error) std::rethrow_exception(d.error);
  if (flag < 0) {
    char text[800];
    std::snprintf(text, sizeof(text),
                  "integrator 'cvodes': integration of the interval at knot %d (t = %g, h = %g) "
                  "failed at s = %g with CVODE flag %d%s%s%s",
                  ctx.start.knot, ctx.start.t, w[L.h()], reached, flag, d.message[0] ? " (" : "",
                  d.message, d.message[0] ? ")" : "");
    throw EvaluationError(text);
  }
  if (sens) check(CVodeGetSens(d.mem, &reached, d.ys), "CVodeGetSens");
}

void CvodesIntegrator::defect(const double* w, const IntervalContext& ctx, IntegratorData& data,
                              double* d) const {
  checkSetup("defect");
  assert(dynamic_cast<Data*>(&data) != nullptr);
  Data& dt = static_cast<Data&>(data);
  integrate(w, ctx, dt, false);
  const double* x = NV_DATA_S(dt.y);
  for (int r = 0; r < interval_.nx; ++r) d[r] = w[interval_.x1() + r] - x[r];
}

void CvodesIntegrator::defectJacobian(const double* w, const IntervalContext& ctx,
                                      IntegratorData& data, double* values) const {
  checkSetup("defectJacobian");
  assert(dynamic_cast<Data*>(&data) != nullptr);
  Data& dt = static_cast<Data&>(data);
  integrate(w, ctx, dt, true);
  for (int r = 0; r < interval_.nx; ++r)
    for (int q = d_.outerIndexPtr()[r]; q < d_.outerIndexPtr()[r + 1]; ++q) {
      const int sens = d_sens_[q];
      values[q] = sens < 0 ? 1.0 : -NV_Ith_S(dt.ys[sens], r);
    }
}

ParamSpec boundedDouble(const std::string& name, const std::string& value, const std::string& doc,
                        double max) {
  ParamSpec s;
  s.name = name;
  s.type = ParamType::Double;
  s.default_value = value;
  s.doc = doc;
  s.min = 0.0;
  s.min_exclusive = true;
  s.max = max;
  return s;
}

Schema cvodesSchema() {
  Schema s;
  s.add(boundedDouble("rtol", "1e-8",
                      "Relative error tolerance of the states and of the sensitivities", 1.0));
  s.add(boundedDouble("atol", "1e-10",
                      "Absolute error tolerance of the states (in their units); the "
                      "sensitivities use the same value",
                      1e3));
  s.withDefault("max_steps", ParamType::Int, "10000",
                "Largest number of internal steps over one interval before giving up")
      .range(1, 1e9);
  s.withDefault("method", ParamType::String, "bdf",
                "Linear multistep family: bdf (stiff, variable order 1-5) or adams (non-stiff, "
                "variable order 1-12)")
      .choices({"bdf", "adams"});
  s.withDefault("linear_solver", ParamType::String, "auto",
                "Linear solver of the Newton iteration: dense (dense LU), sparse "
                "(KLU on the pattern of f_x), or auto (sparse for 20+ states with f_x at most "
                "20% dense)")
      .choices({"auto", "dense", "sparse"});
  s.withDefault("sensitivity_method", ParamType::String, "staggered",
                "How the forward sensitivities are corrected: staggered (after the states "
                "converge) or simultaneous (one Newton system with the states)")
      .choices({"staggered", "simultaneous"});
  s.withDefault("sensitivity_error_control", ParamType::Bool, "true",
                "Include the sensitivities in the local error test (more accurate Jacobian, "
                "smaller steps)");
  return s;
}

CvodesOptions optionsFrom(const Params& p) {
  CvodesOptions o;
  o.rtol = p.getDouble("rtol");
  o.atol = p.getDouble("atol");
  o.max_steps = p.getInt("max_steps");
  o.bdf = p.getString("method") == "bdf";
  const std::string ls = p.getString("linear_solver");
  o.linear_solver = ls == "dense"    ? CvodesOptions::LinearSolver::Dense
                    : ls == "sparse" ? CvodesOptions::LinearSolver::Sparse
                                     : CvodesOptions::LinearSolver::Auto;
  o.staggered = p.getString("sensitivity_method") == "staggered";
  o.sensitivity_error_control = p.getBool("sensitivity_error_control");
  return o;
}

}  // namespace
}  // namespace ocelot::integrators

OCELOT_PLUGIN(registrar) {
  registrar.addIntegrator(
      "cvodes",
      "SUNDIALS CVODES variable-step BDF/Adams with forward sensitivities (Jacobian only, no "
      "exact Hessian)",
      ocelot::integrators::cvodesSchema(),
      [](const ocelot::BuildContext&, const ocelot::Params& params) {
        return std::make_shared<ocelot::integrators::CvodesIntegrator>(
            ocelot::integrators::optionsFrom(params));
      },
      ocelot::integrators::exampleConfig("cvodes", false));
}
