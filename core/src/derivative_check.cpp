#include "ocelot/derivative_check.hpp"

#include <algorithm>
#include <cmath>
#include <random>
#include <sstream>

#include "ocelot/bound_function.hpp"
#include "ocelot/error.hpp"

namespace ocelot {

namespace {

struct Dense {
  int rows = 0, cols = 0;
  std::vector<double> a;
  Dense(int r, int c) : rows(r), cols(c), a(static_cast<size_t>(r) * c, 0.0) {}
  double& operator()(int r, int c) { return a[static_cast<size_t>(r) * cols + c]; }
};

// Accumulates entries and keeps the worst ones.
struct Collector {
  CheckReport report;
  double tolerance;
  void consider(CheckEntry e) {
    if (e.error > report.worst.error || report.worst.what.empty()) report.worst = e;
    if (e.error > tolerance) {
      report.passed = false;
      report.failures.push_back(std::move(e));
    }
  }
  void finish() {
    std::sort(report.failures.begin(), report.failures.end(),
              [](const CheckEntry& a, const CheckEntry& b) { return a.error > b.error; });
    if (report.failures.size() > 20) report.failures.resize(20);
  }
};

// Relative error after discounting the finite difference's rounding noise,
// which grows with the magnitude of the differenced values.
double relErr(double a, double b, double noise) {
  return std::max(0.0, std::abs(a - b) - noise) / std::max(1.0, std::abs(b));
}
constexpr double kEps = 2.2e-16;

// Generic check of a vector function given callbacks; shared by knot functions
// and integrators (same mathematics, different call shapes).
struct Callbacks {
  int n = 0, m = 0;
  std::function<void(const double*, double*)> eval;
  std::function<void(const double*, double*)> jac;  // values in pattern order
  std::function<void(const double*, const double*, double*)> hes;
  const Sparsity* jp = nullptr;
  const Sparsity* hp = nullptr;
  std::function<std::string(int)> row_name;
  std::function<std::string(int)> col_name;
};

void denseJacobian(const Callbacks& cb, const double* z, Dense& J, std::vector<double>& buf) {
  buf.resize(cb.jp->nnz());
  cb.jac(z, buf.data());
  std::fill(J.a.begin(), J.a.end(), 0.0);
  for (int k = 0; k < cb.jp->nnz(); ++k) J(cb.jp->rows[k], cb.jp->cols[k]) += buf[k];
}

void checkOne(const Callbacks& cb, const std::string& owner, const std::string& fname,
              const std::vector<double>& z0, const CheckOptions& opt, std::mt19937_64& rng,
              Collector& col) {
  std::normal_distribution<double> normal(0.0, 1.0);
  const int n = cb.n, m = cb.m;
  std::vector<double> z(n), zp(n), fp(m), fm(m), buf, w(m);
  Dense J(m, n), Jp(m, n), Jm(m, n);
  std::vector<bool> jac_declared(static_cast<size_t>(m) * n, false),
      hes_declared(static_cast<size_t>(n) * n, false);
  for (int k = 0; k < cb.jp->nnz(); ++k)
    jac_declared[static_cast<size_t>(cb.jp->rows[k]) * n + cb.jp->cols[k]] = true;
  for (int k = 0; k < cb.hp->nnz(); ++k) {
    hes_declared[static_cast<size_t>(cb.hp->rows[k]) * n + cb.hp->cols[k]] = true;
    hes_declared[static_cast<size_t>(cb.hp->cols[k]) * n + cb.hp->rows[k]] = true;
  }
  for (int p = 0; p < opt.points; ++p) {
    for (int i = 0; i < n; ++i) z[i] = z0[i] + opt.sample_scale * normal(rng);
    for (int r = 0; r < m; ++r) w[r] = normal(rng);
    denseJacobian(cb, z.data(), J, buf);
    // Jacobian by central differences, column by column.
    for (int c = 0; c < n; ++c) {
      const double h = opt.step * std::max(1.0, std::abs(z[c]));
      zp = z;
      zp[c] = z[c] + h;
      cb.eval(zp.data(), fp.data());
      zp[c] = z[c] - h;
      cb.eval(zp.data(), fm.data());
      for (int r = 0; r < m; ++r) {
        const double num = (fp[r] - fm[r]) / (2 * h);
        const double noise = 100 * kEps * std::max(std::abs(fp[r]), std::abs(fm[r])) / h;
        const bool declared = jac_declared[static_cast<size_t>(r) * n + c];
        CheckEntry e{owner,
                     fname,
                     declared ? "jacobian" : "sparsity-jacobian",
                     "row '" + cb.row_name(r) + "', variable " + cb.col_name(c),
                     J(r, c),
                     num,
                     relErr(J(r, c), num, noise)};
        if (!declared && std::max(0.0, std::abs(num) - noise) <= col.tolerance) continue;
        col.consider(std::move(e));
      }
    }
    // Hessian of w^T f by central differences of the analytic gradient J^T w.
    buf.resize(cb.hp->nnz());
    cb.hes(z.data(), w.data(), buf.data());
    Dense H(n, n);
    for (int k = 0; k < cb.hp->nnz(); ++k) {
      H(cb.hp->rows[k], cb.hp->cols[k]) += buf[k];
      if (cb.hp->rows[k] != cb.hp->cols[k]) H(cb.hp->cols[k], cb.hp->rows[k]) += buf[k];
    }
    const double hstep = std::sqrt(opt.step) * 1e-2;  // ~1e-5: gradient FD error balance
    for (int c = 0; c < n; ++c) {
      const double h = hstep * std::max(1.0, std::abs(z[c]));
      zp = z;
      zp[c] = z[c] + h;
      denseJacobian(cb, zp.data(), Jp, buf);
      zp[c] = z[c] - h;
      denseJacobian(cb, zp.data(), Jm, buf);
      for (int r = c; r < n; ++r) {
        double num = 0, scale = 0;
        for (int i = 0; i < m; ++i) {
          num += w[i] * (Jp(i, r) - Jm(i, r)) / (2 * h);
          scale += std::abs(w[i]) * std::max(std::abs(Jp(i, r)), std::abs(Jm(i, r)));
        }
        const double noise = 100 * kEps * scale / h;
        const bool declared = hes_declared[static_cast<size_t>(r) * n + c];
        CheckEntry e{owner,
                     fname,
                     declared ? "hessian" : "sparsity-hessian",
                     "variables " + cb.col_name(r) + " x " + cb.col_name(c),
                     H(r, c),
                     num,
                     relErr(H(r, c), num, noise)};
        if (!declared && std::max(0.0, std::abs(num) - noise) <= col.tolerance) continue;
        col.consider(std::move(e));
      }
    }
  }
  col.report.functions_checked++;
}

}  // namespace

std::string CheckReport::summary() const {
  std::ostringstream os;
  os << (passed ? "PASSED" : "FAILED") << ": " << functions_checked << " functions checked";
  if (!worst.what.empty())
    os << "; worst " << worst.what << " entry: plugin '" << worst.owner << "', function '"
       << worst.function << "', " << worst.location << ": analytic " << worst.analytic
       << ", finite difference " << worst.numeric << ", relative error " << worst.error;
  for (const auto& f : failures)
    os << "\n  " << f.what << ": plugin '" << f.owner << "', function '" << f.function << "', "
       << f.location << ": analytic " << f.analytic << " vs " << f.numeric << " (error " << f.error
       << ")";
  return os.str();
}

CheckReport checkFunction(const KnotFunction& f, const std::vector<std::string>& input_names,
                          const std::string& owner, const std::vector<double>& z0,
                          const KnotContext& ctx, const CheckOptions& options) {
  auto data = f.createData();
  Callbacks cb;
  cb.n = f.inputSize();
  cb.m = f.outputSize();
  cb.eval = [&](const double* z, double* out) { f.evaluate(z, ctx, data.get(), out); };
  cb.jac = [&](const double* z, double* v) { f.jacobian(z, ctx, data.get(), v); };
  cb.hes = [&](const double* z, const double* w, double* v) {
    f.hessian(z, ctx, data.get(), w, v);
  };
  cb.jp = &f.jacobianSparsity();
  cb.hp = &f.hessianSparsity();
  cb.row_name = [&](int r) { return f.outputName(r); };
  cb.col_name = [&](int c) {
    return c < static_cast<int>(input_names.size()) ? input_names[c] : "input " + std::to_string(c);
  };
  Collector col;
  col.tolerance = options.tolerance;
  std::mt19937_64 rng(options.seed);
  checkOne(cb, owner, f.name(), z0, options, rng, col);
  col.finish();
  return col.report;
}

CheckReport checkIntegrator(const Integrator& integrator, const std::string& owner,
                            const std::vector<double>& w0, const IntervalContext& ctx,
                            const CheckOptions& options) {
  auto data = integrator.createData();
  const IntervalLayout& L = integrator.intervalLayout();
  Callbacks cb;
  cb.n = L.size();
  cb.m = L.nx;
  cb.eval = [&](const double* w, double* d) { integrator.defect(w, ctx, *data, d); };
  cb.jac = [&](const double* w, double* v) { integrator.defectJacobian(w, ctx, *data, v); };
  cb.hes = [&](const double* w, const double* l, double* v) {
    integrator.defectHessian(w, ctx, *data, l, v);
  };
  cb.jp = &integrator.defectJacobianSparsity();
  cb.hp = &integrator.defectHessianSparsity();
  cb.row_name = [](int r) { return "defect " + std::to_string(r); };
  cb.col_name = [&](int c) {
    if (c < L.u0()) return "x0[" + std::to_string(c) + "]";
    if (c < L.x1()) return "u0[" + std::to_string(c - L.u0()) + "]";
    if (c < L.u1()) return "x1[" + std::to_string(c - L.x1()) + "]";
    if (c < L.p()) return "u1[" + std::to_string(c - L.u1()) + "]";
    if (c < L.h()) return "p[" + std::to_string(c - L.p()) + "]";
    return std::string("h");
  };
  Collector col;
  col.tolerance = options.tolerance;
  std::mt19937_64 rng(options.seed);
  CheckOptions opt = options;
  std::vector<double> center = w0;
  if (!integrator.providesExactHessian()) {
    // Only the Jacobian can be checked; skip the Hessian by an empty pattern.
    Sparsity none;
    cb.hp = &none;
    cb.hes = [](const double*, const double*, double*) {};
    // The empty Hessian pattern would flag every nonzero: compare the Jacobian only.
    Collector jcol;
    jcol.tolerance = opt.tolerance;
    Callbacks jcb = cb;
    checkOne(jcb, owner, "defect", center, opt, rng, jcol);
    for (auto& f : jcol.report.failures)
      if (f.what == "jacobian" || f.what == "sparsity-jacobian") col.consider(f);
    col.report.functions_checked = jcol.report.functions_checked;
    col.finish();
    return col.report;
  }
  checkOne(cb, owner, "defect", center, opt, rng, col);
  col.finish();
  return col.report;
}

CheckReport checkProblem(const OcpProblem& problem, const CheckOptions& options) {
  CheckReport total;
  const int N = problem.horizon.numKnots();
  const int mid = N / 2;
  const std::vector<double>& zmid = problem.initial_guess.at(mid);
  KnotContext ctx;
  ctx.knot = mid;
  ctx.num_knots = N;
  ctx.t_rel = mid * problem.horizon.dt;
  ctx.t = problem.horizon.start_time + ctx.t_rel;
  ctx.horizon = problem.horizon.intervals * problem.horizon.dt;
  auto merge = [&](const CheckReport& r) {
    total.functions_checked += r.functions_checked;
    if (!r.passed) total.passed = false;
    for (const auto& f : r.failures) total.failures.push_back(f);
    if (r.worst.error > total.worst.error || total.worst.what.empty()) total.worst = r.worst;
  };
  auto checkBound = [&](const KnotFunctionPtr& f, const std::string& owner) {
    BoundFunction b = BoundFunction::bind(f, problem.layout, owner);
    std::vector<double> z0(b.inputSize());
    b.gather(zmid.data(), z0.data());
    merge(checkFunction(*f, b.input_names, owner, z0, ctx, options));
  };
  for (const auto& t : problem.dynamics_terms) checkBound(t.term.function, t.owner);
  for (const auto& t : problem.constraints) checkBound(t.term.function, t.owner);
  for (const auto& t : problem.costs) checkBound(t.term.function, t.owner);
  if (problem.integrator && N >= 2) {
    const VariableLayout& L = problem.layout;
    const auto& z0 = problem.initial_guess.at(0);
    const auto& z1 = problem.initial_guess.at(1);
    std::vector<double> w;
    w.insert(w.end(), z0.begin(), z0.begin() + L.numStates() + L.numControls());
    w.insert(w.end(), z1.begin(), z1.begin() + L.numStates() + L.numControls());
    w.insert(w.end(), z0.begin() + L.parameterOffset(), z0.end());
    w.push_back(problem.horizon.dt);
    IntervalContext ictx;
    ictx.start = ctx;
    ictx.start.knot = 0;
    ictx.start.t_rel = 0;
    ictx.start.t = problem.horizon.start_time;
    ictx.end = ictx.start;
    ictx.end.knot = 1;
    ictx.end.t_rel = problem.horizon.dt;
    ictx.end.t += problem.horizon.dt;
    CheckOptions o = options;
    o.sample_scale = std::min(options.sample_scale, 0.1);
    // Keep the step positive: perturb around it, the sample may not flip its sign.
    merge(checkIntegrator(*problem.integrator, "integrator", w, ictx, o));
  }
  std::sort(total.failures.begin(), total.failures.end(),
            [](const CheckEntry& a, const CheckEntry& b) { return a.error > b.error; });
  if (total.failures.size() > 20) total.failures.resize(20);
  return total;
}

CheckReport checkNlp(SparseNlp& nlp, const std::vector<double>& x0, const CheckOptions& options) {
  const NlpStructure& st = nlp.structure();
  const int n = st.num_variables, m = st.num_constraints;
  if (n > 1000)
    throw Error("checkNlp compares dense finite differences; use a horizon with fewer knots (" +
                std::to_string(n) + " variables, at most 1000)");
  // The NLP as one vector function [f; g] of x, checked like any knot function,
  // with the objective as output 0 and multipliers as the Hessian weights.
  Sparsity jac, hes;
  for (int i = 0; i < n; ++i) jac.add(0, i);  // gradient: dense row
  for (size_t k = 0; k < st.jac_rows.size(); ++k) jac.add(st.jac_rows[k] + 1, st.jac_cols[k]);
  for (size_t k = 0; k < st.hess_rows.size(); ++k) hes.add(st.hess_rows[k], st.hess_cols[k]);
  std::vector<double> g(m), grad(n), jv(st.jac_rows.size());
  bool ok = true;
  Callbacks cb;
  cb.n = n;
  cb.m = m + 1;
  cb.eval = [&](const double* x, double* out) {
    ok = nlp.objective(x, out[0]) && nlp.constraints(x, out + 1) && ok;
  };
  cb.jac = [&](const double* x, double* v) {
    ok = nlp.gradient(x, grad.data()) && nlp.jacobian(x, jv.data()) && ok;
    std::copy(grad.begin(), grad.end(), v);
    std::copy(jv.begin(), jv.end(), v + n);
  };
  cb.hes = [&](const double* x, const double* w, double* v) {
    ok = nlp.hessian(x, w[0], w + 1, v) && ok;
  };
  cb.jp = &jac;
  cb.hp = &hes;
  cb.row_name = [&](int r) {
    return r == 0 ? std::string("objective") : nlp.constraintName(r - 1);
  };
  cb.col_name = [&](int c) { return nlp.variableName(c); };
  Collector col;
  col.tolerance = options.tolerance;
  std::mt19937_64 rng(options.seed);
  checkOne(cb, "nlp", "assembled NLP", x0, options, rng, col);
  col.finish();
  if (!ok) {
    col.report.passed = false;
    col.report.worst.what = "evaluation";
    col.report.worst.location = nlp.lastError();
  }
  return col.report;
}

}  // namespace ocelot
