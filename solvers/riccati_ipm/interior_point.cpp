#include "interior_point.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>

#include "ocelot/error.hpp"
#include "riccati_kkt.hpp"
#include "stage_layout.hpp"

namespace ocelot::riccati {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
using Clock = std::chrono::steady_clock;

double seconds(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

// Filter line search constants (Wachter and Biegler 2006, Ipopt's defaults).
constexpr double kGammaTheta = 1e-5, kGammaPhi = 1e-8, kDelta = 1.0, kSTheta = 1.1, kSPhi = 2.3,
                 kEta = 1e-4, kAlphaMinFactor = 0.05, kKappaSoc = 0.99, kKappaSigma = 1e10,
                 kScaleMax = 100.0;

// The row types after classification of the NLP's bounds.
enum class Row : unsigned char {
  Hard,         // initial state, defect, hard path equality: c = target
  Elastic,      // path equality with elastic variables: c - target + t_l - t_u = 0
  Inequality,   // c - s = 0, s in [s_l, s_u]
  ElasticIneq,  // c - s + t_l - t_u = 0
  Inactive,     // no bounds: not a constraint
};

}  // namespace

class InteriorPoint::Run {
 public:
  explicit Run(SparseNlp& nlp) : nlp_(nlp), layout_(nlp), kkt_(layout_) {
    const NlpStructure& s = nlp.structure();
    n_ = s.num_variables;
    m_ = s.num_constraints;
    jac_rows_ = s.jac_rows;
    jac_cols_ = s.jac_cols;
    hess_rows_ = s.hess_rows;
    hess_cols_ = s.hess_cols;
    const auto vec = [](std::vector<double>& v, int size) { v.assign(size, 0.0); };
    for (auto* v : {&w_, &wt_, &xl_, &xu_, &xl0_, &xu0_, &zl_, &zu_, &dzl_, &dzu_, &grad_, &diag_,
                    &grad_scale_})
      vec(*v, n_);
    for (auto* v : {&c_,       &ct_,      &gl_,   &gu_,        &lam_,    &target_, &gamma_,
                    &gamma0_,  &cs_,      &s_,    &st_,        &sl_,     &su_,     &tl_,
                    &tu_,      &tlt_,     &tut_,  &zsl_,       &zsu_,    &ztl_,    &ztu_,
                    &ds_,      &dtl_,     &dtu_,  &sig_s_,     &sig_tl_, &sig_tu_, &rtil_s_,
                    &rtil_tl_, &rtil_tu_, &csoc_, &row_scale_, &resid_})
      vec(*v, m_);
    vec(rhs_, n_ + m_);
    vec(saved_sol_, n_ + m_);
    for (Step* st : {&aff_, &cen_}) {
      vec(st->sol, n_ + m_);
      vec(st->ds, m_);
      vec(st->dtl, m_);
      vec(st->dtu, m_);
    }
    for (auto* v : {&saved_ds_, &saved_dtl_, &saved_dtu_}) vec(*v, m_);
    for (auto* v : {&saved_dzl_, &saved_dzu_}) vec(*v, n_);
    vec(sol_, n_ + m_);
    vec(res_, n_ + m_);
    vec(corr_, n_ + m_);
    vec(jac_, static_cast<int>(jac_rows_.size()));
    vec(hess_, static_cast<int>(hess_rows_.size()));
    vec(blocks_, layout_.numBlockValues());
    vec(lam_eval_, m_);
    has_l_.assign(n_, 0);
    has_u_.assign(n_, 0);
    row_.assign(m_, Row::Hard);
    row_has_l_.assign(m_, 0);
    row_has_u_.assign(m_, 0);
    filter_.reserve(1024);
    progress_.reserve(4096);
    feasible_.assign(n_, 0.0);
    w0_.assign(n_, 0.0);
    g0_.assign(n_, 0.0);
    dw_work_.assign(n_, 0.0);
    hd_work_.assign(n_, 0.0);
    c0_.assign(m_, 0.0);
  }

  bool matches(const SparseNlp& nlp) const {
    if (&nlp != &nlp_) return false;
    const NlpStructure& s = nlp.structure();
    return s.num_variables == n_ && s.num_constraints == m_ && s.jac_rows == jac_rows_ &&
           s.jac_cols == jac_cols_ && s.hess_rows == hess_rows_ && s.hess_cols == hess_cols_;
  }

  SolveResult solve(const PrimalDual* start, const IpmOptions& options,
                    const std::atomic<bool>& stop, IpmStatistics& stats);

 private:
  // ---- evaluation (scaled) -------------------------------------------------------
  struct Failure {
    SolveStatus status;
    std::string message;
  };
  bool evalF(const double* x, double& f) {
    const auto t0 = Clock::now();
    bool ok = false;
    try {
      ok = nlp_.objective(x, f);
    } catch (const std::exception& e) {
      throwEval(std::string("exception: ") + e.what());
    }
    eval_s_ += seconds(t0);
    f *= obj_scale_;
    return ok && std::isfinite(f);
  }
  bool evalC(const double* x, double* c) {
    const auto t0 = Clock::now();
    bool ok = false;
    try {
      ok = nlp_.constraints(x, c);
    } catch (const std::exception& e) {
      throwEval(std::string("exception: ") + e.what());
    }
    eval_s_ += seconds(t0);
    for (int j = 0; j < m_; ++j) c[j] *= row_scale_[j];
    return ok;
  }
  // Derivatives at w_ with multipliers lam_ (scaled problem): gradient, blocks.
  // Derivatives at w_ (scaled problem): gradient and Jacobian, then the
  // Hessian of the Lagrangian with the multipliers lam_; into the blocks.
  bool evalFirstDerivatives() {
    const auto t0 = Clock::now();
    bool ok = false;
    try {
      ok = nlp_.gradient(w_.data(), grad_.data()) && nlp_.jacobian(w_.data(), jac_.data());
    } catch (const std::exception& e) {
      throwEval(std::string("exception: ") + e.what());
    }
    eval_s_ += seconds(t0);
    if (!ok) return false;
    for (int i = 0; i < n_; ++i) grad_[i] *= obj_scale_;
    for (size_t e = 0; e < jac_.size(); ++e) jac_[e] *= row_scale_[jac_rows_[e]];
    layout_.scatterJacobian(jac_.data(), blocks_.data());
    jacobian_changed_ = true;
    return true;
  }
  bool evalHessian() {
    const auto t0 = Clock::now();
    bool ok = false;
    try {
      for (int j = 0; j < m_; ++j)
        lam_eval_[j] = row_[j] == Row::Inactive ? 0.0 : lam_[j] * row_scale_[j];
      ok = nlp_.hessian(w_.data(), obj_scale_, lam_eval_.data(), hess_.data());
    } catch (const std::exception& e) {
      throwEval(std::string("exception: ") + e.what());
    }
    eval_s_ += seconds(t0);
    if (!ok) return false;
    layout_.scatterHessian(hess_.data(), blocks_.data());
    return true;
  }
  bool evalDerivatives() { return evalFirstDerivatives() && evalHessian(); }
  // The multiplier step that minimises the dual infeasibility at the new point
  // along dlambda (Ipopt's alpha_for_y min-dual-infeas), in [0, 1].
  double minDualInfeasibilityStep() {
    std::fill(grad_scale_.begin(), grad_scale_.end(), 0.0);
    std::fill(wt_.begin(), wt_.end(), 0.0);
    for (size_t k = 0; k < jac_.size(); ++k) {
      grad_scale_[jac_cols_[k]] += jac_[k] * lam_[jac_rows_[k]];
      wt_[jac_cols_[k]] += jac_[k] * sol_[n_ + jac_rows_[k]];
    }
    double rv = 0.0, vv = 0.0;
    for (int i = 0; i < n_; ++i) {
      const double r = grad_[i] + grad_scale_[i] - zl_[i] + zu_[i];
      rv += r * wt_[i];
      vv += wt_[i] * wt_[i];
    }
    return vv > 0.0 ? std::min(1.0, std::max(0.0, -rv / vv)) : 1.0;
  }
  [[noreturn]] void throwEval(const std::string& what) {
    throw Failure{SolveStatus::EvaluationError, what};
  }
  std::string nlpError(const char* what) const {
    const std::string& e = nlp_.lastError();
    return std::string("riccati_ipm: ") + what + (e.empty() ? " is not finite" : ": " + e);
  }

  // ---- setup -----------------------------------------------------------------------
  void classify();
  void computeScaling();
  void initialise(const PrimalDual* start);
  // ---- per iteration ---------------------------------------------------------------
  void rowResiduals(const double* c, const double* s, const double* tl, const double* tu,
                    double* out) const;
  double theta(const double* c, const double* s, const double* tl, const double* tu);
  double theta_(std::vector<double>& c, std::vector<double>& s, std::vector<double>& tl,
                std::vector<double>& tu) {
    return theta(c.data(), s.data(), tl.data(), tu.data());
  }
  double barrierObjective(double f, const double* w, const double* s, const double* tl,
                          const double* tu) const;
  double barrierDirectional() const;
  struct Errors {
    double dual = 0, primal = 0, compl_ = 0, scaled = 0;
    double dual_unscaled = 0, primal_unscaled = 0, compl_unscaled = 0;
  };
  Errors errors(double mu);
  void buildDiagonals(double delta_w);
  void buildRhs(const double* row_resid);
  // The smallest regularisation, at least `at_least`, with the right inertia.
  bool factorizeWithCorrection(IpmStatistics& stats, double at_least = 0.0);
  [[noreturn]] bool singularDefect(int interval);
  double solveRefined(IpmStatistics& stats);
  // The feasibility restoration phase from a point with violation theta and
  // barrier objective phi; true when it reached a point the filter accepts.
  bool restore(IpmStatistics& stats, double tau, double theta, double phi);
  void leastSquareMultipliers(IpmStatistics& stats);
  void recoverSteps();
  void recoverRowSteps();    // slack and elastic steps from sol_ and the last rhs
  void recoverBoundDuals();  // bound multipliers' steps from sol_ and mu_
  struct Step {
    std::vector<double> sol, ds, dtl, dtu;
  };
  void keepStep(Step& into) {
    into.sol = sol_;
    into.ds = ds_;
    into.dtl = dtl_;
    into.dtu = dtu_;
  }
  // sol_ (and the row steps) = aff_ + sigma cen_.
  void combineStep(double sigma) {
    for (size_t i = 0; i < sol_.size(); ++i) sol_[i] = aff_.sol[i] + sigma * cen_.sol[i];
    for (int j = 0; j < m_; ++j) {
      ds_[j] = aff_.ds[j] + sigma * cen_.ds[j];
      dtl_[j] = aff_.dtl[j] + sigma * cen_.dtl[j];
      dtu_[j] = aff_.dtu[j] + sigma * cen_.dtu[j];
    }
  }
  double bestCentring(double mu_avg, double tau);
  void fractionToBoundary(double tau, double& alpha_primal, double& alpha_dual) const;
  // Average complementarity after the steps (sol_, ds_, ...) scaled by the
  // primal and dual step sizes (0, 0: the current one).
  double complementarity(double alpha_primal, double alpha_dual) const;
  void trialPoint(double alpha, const double* dw, const double* ds, const double* dtl,
                  const double* dtu);
  void accept(double alpha, double alpha_dual);
  // The result at the current point; `every_path_row` reports violated hard
  // path rows among the softened ones too (a real-time iteration's plan).
  void fillResult(SolveResult& r, bool every_path_row = false);
  SolveResult solveRealTime(const PrimalDual* start, const std::atomic<bool>& stop,
                            IpmStatistics& stats);
  // The quadratic model of the last linearisation at w_: c_, grad_ and f_.
  void modelAt(const std::vector<double>& w, double& f, double* c, double* grad);
  // The Newton step, kept while second-order corrections overwrite it.
  void saveStep() {
    saved_sol_ = sol_;
    saved_ds_ = ds_;
    saved_dtl_ = dtl_;
    saved_dtu_ = dtu_;
    saved_dzl_ = dzl_;
    saved_dzu_ = dzu_;
  }
  void restoreStep() {
    sol_ = saved_sol_;
    ds_ = saved_ds_;
    dtl_ = saved_dtl_;
    dtu_ = saved_dtu_;
    dzl_ = saved_dzl_;
    dzu_ = saved_dzu_;
  }
  void printIteration(int iter, double f, const Errors& e, double alpha_du, double alpha_pr,
                      char kind) const;

  SparseNlp& nlp_;
  IpmOptions o_;
  StageLayout layout_;
  RiccatiKkt kkt_;
  int n_ = 0, m_ = 0;
  std::vector<int> jac_rows_, jac_cols_, hess_rows_, hess_cols_;
  // Primal-dual iterate (scaled problem).
  std::vector<double> w_, wt_, xl_, xu_, xl0_, xu0_, zl_, zu_, dzl_, dzu_, grad_, diag_,
      grad_scale_;
  std::vector<char> has_l_, has_u_;
  std::vector<Row> row_;
  std::vector<char> row_has_l_, row_has_u_;
  std::vector<double> c_, ct_, gl_, gu_, lam_, target_, gamma_, gamma0_, cs_;
  std::vector<double> s_, st_, sl_, su_, tl_, tu_, tlt_, tut_, zsl_, zsu_, ztl_, ztu_, ds_, dtl_,
      dtu_, sig_s_, sig_tl_, sig_tu_, rtil_s_, rtil_tl_, rtil_tu_, csoc_, row_scale_, resid_;
  std::vector<double> rhs_, sol_, res_, corr_, jac_, hess_, blocks_, lam_eval_;
  Step aff_, cen_;
  std::vector<double> saved_sol_, saved_ds_, saved_dtl_, saved_dtu_, saved_dzl_, saved_dzu_;
  std::vector<std::pair<double, double>> filter_;
  std::vector<std::pair<double, double>> progress_;  // (objective, violation) in free mode
  // The current average complementarity.
  double complementarity0() const {
    double sum = 0.0;
    int count = 0;
    const auto add = [&](double d, double z) {
      sum += d * z;
      ++count;
    };
    for (int i = 0; i < n_; ++i) {
      if (has_l_[i]) add(w_[i] - xl_[i], zl_[i]);
      if (has_u_[i]) add(xu_[i] - w_[i], zu_[i]);
    }
    for (int j = 0; j < m_; ++j) {
      const Row r = row_[j];
      if (r == Row::Inequality || r == Row::ElasticIneq) {
        if (row_has_l_[j]) add(s_[j] - sl_[j], zsl_[j]);
        if (row_has_u_[j]) add(su_[j] - s_[j], zsu_[j]);
      }
      if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j])) add(tl_[j], ztl_[j]);
      if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j])) add(tu_[j], ztu_[j]);
    }
    return count > 0 ? sum / count : 0.0;
  }
  std::vector<double> feasible_;
  bool has_feasible_ = false;
  // The linearisation point of a real-time iteration and its values there.
  std::vector<double> w0_, c0_, g0_, dw_work_, hd_work_;
  double f0_ = 0.0, model_delta_ = 0.0;
  bool scaling_valid_ = false;
  double gradient_obj_scale_ = 1.0;
  double obj_scale_ = 1.0, f_ = 0.0, ft_ = 0.0, mu_ = 0.1, delta_w_last_ = 0.0, delta_w_ = 0.0;
  double eval_s_ = 0.0, linear_s_ = 0.0, factor_s_ = 0.0, rho_ = 1e4;
  int inertia_fixes_ = 0, inaccurate_solves_ = 0, restorations_ = 0;
  bool jacobian_changed_ = true;
};

// ---- classification and scaling ------------------------------------------------------

void InteriorPoint::Run::classify() {
  nlp_.bounds(xl_.data(), xu_.data(), gl_.data(), gu_.data());
  xl0_ = xl_;
  xu0_ = xu_;
  const double relax = o_.bound_relax_factor;
  for (int i = 0; i < n_; ++i) {
    if (std::isnan(xl_[i]) || std::isnan(xu_[i]) || xl_[i] > xu_[i])
      throw Failure{SolveStatus::Failed, "riccati_ipm: the bounds of " + nlp_.variableName(i) +
                                             " are empty or not numbers"};
    has_l_[i] = xl_[i] > -kInf;
    has_u_[i] = xu_[i] < kInf;
    if (has_l_[i]) xl_[i] -= relax * std::max(1.0, std::abs(xl_[i]));
    if (has_u_[i]) xu_[i] += relax * std::max(1.0, std::abs(xu_[i]));
  }
  for (int j = 0; j < m_; ++j) {
    const double lo = gl_[j], hi = gu_[j];
    if (std::isnan(lo) || std::isnan(hi) || lo > hi)
      throw Failure{SolveStatus::Failed, "riccati_ipm: the bounds of " + nlp_.constraintName(j) +
                                             " are empty or not numbers"};
    const RowKind kind = layout_.rowKind(j);
    if (kind != RowKind::Path) {
      if (lo != hi)
        throw Failure{SolveStatus::Failed,
                      "riccati_ipm: " + nlp_.constraintName(j) +
                          " is an initial-state or defect row but its bounds differ"};
      row_[j] = Row::Hard;
      target_[j] = lo;
      continue;
    }
    row_has_l_[j] = lo > -kInf;
    row_has_u_[j] = hi < kInf;
    if (lo == hi) {
      row_[j] = o_.elastic_equalities ? Row::Elastic : Row::Hard;
      target_[j] = lo;
    } else if (!row_has_l_[j] && !row_has_u_[j]) {
      row_[j] = Row::Inactive;
    } else {
      row_[j] = o_.elastic_inequalities ? Row::ElasticIneq : Row::Inequality;
      sl_[j] = row_has_l_[j] ? lo - relax * std::max(1.0, std::abs(lo)) : -kInf;
      su_[j] = row_has_u_[j] ? hi + relax * std::max(1.0, std::abs(hi)) : kInf;
    }
  }
}

// Ipopt's gradient-based scaling: the objective and each row scaled down so
// that no gradient entry exceeds nlp_scaling_max_gradient at the start.
void InteriorPoint::Run::computeScaling() {
  // A real-time iteration keeps the scaling of the solve before it: two more
  // derivative evaluations per receding-horizon iteration otherwise.
  if (o_.real_time_iterations && scaling_valid_) {
    obj_scale_ = gradient_obj_scale_ * o_.obj_scaling_factor;
    return;
  }
  obj_scale_ = o_.obj_scaling_factor;
  std::fill(row_scale_.begin(), row_scale_.end(), 1.0);
  const double gmax = o_.nlp_scaling_max_gradient;
  if (!(gmax > 0.0)) return;
  obj_scale_ = 1.0;
  if (!nlp_.gradient(w_.data(), grad_.data())) throwEval(nlpError("the objective gradient"));
  if (!nlp_.jacobian(w_.data(), jac_.data())) throwEval(nlpError("the constraint Jacobian"));
  double g = 0.0;
  for (int i = 0; i < n_; ++i) g = std::max(g, std::abs(grad_[i]));
  if (g > gmax) obj_scale_ = gmax / g;
  gradient_obj_scale_ = obj_scale_;
  scaling_valid_ = true;
  obj_scale_ *= o_.obj_scaling_factor;
  std::vector<double>& rmax = resid_;  // work
  std::fill(rmax.begin(), rmax.end(), 0.0);
  for (size_t e = 0; e < jac_.size(); ++e)
    rmax[jac_rows_[e]] = std::max(rmax[jac_rows_[e]], std::abs(jac_[e]));
  for (int j = 0; j < m_; ++j)
    if (rmax[j] > gmax && layout_.rowKind(j) != RowKind::Initial) row_scale_[j] = gmax / rmax[j];
}

void InteriorPoint::Run::initialise(const PrimalDual* start) {
  const bool warm = start && start->hasMultipliers();
  if (start)
    w_ = start->x;
  else
    nlp_.initialGuess(w_.data());
  // Push the start into the interior of the bounds.
  const double push = o_.bound_push;
  const double frac = o_.bound_frac;
  for (int i = 0; i < n_; ++i) {
    const double l = xl_[i], u = xu_[i];
    double pl = has_l_[i] ? push * std::max(1.0, std::abs(l)) : 0.0;
    double pu = has_u_[i] ? push * std::max(1.0, std::abs(u)) : 0.0;
    if (has_l_[i] && has_u_[i]) {
      pl = std::min(pl, frac * (u - l));
      pu = std::min(pu, frac * (u - l));
    }
    if (has_l_[i] && w_[i] < l + pl) w_[i] = l + pl;
    if (has_u_[i] && w_[i] > u - pu) w_[i] = u - pu;
    if (has_l_[i] && has_u_[i] && l + pl > u - pu) w_[i] = 0.5 * (l + u);
  }
  computeScaling();
  for (int j = 0; j < m_; ++j) {
    target_[j] *= row_scale_[j];
    sl_[j] *= row_scale_[j];
    su_[j] *= row_scale_[j];
  }
  mu_ = o_.mu_init;
  rho_ = o_.elastic_penalty;
  // Multipliers (scaled: lambda_s = lambda sigma_f / sigma_j, z_s = z sigma_f).
  const double mpush = o_.bound_mult_init;
  for (int j = 0; j < m_; ++j)
    lam_[j] =
        warm && row_[j] != Row::Inactive ? start->lambda[j] * obj_scale_ / row_scale_[j] : 0.0;
  for (int i = 0; i < n_; ++i) {
    zl_[i] = zu_[i] = 0.0;
    if (warm && !start->z_lower.empty()) {
      if (has_l_[i]) zl_[i] = std::max(start->z_lower[i] * obj_scale_, mpush);
      if (has_u_[i]) zu_[i] = std::max(start->z_upper[i] * obj_scale_, mpush);
    } else {
      if (has_l_[i]) zl_[i] = warm ? std::max(mu_ / (w_[i] - xl_[i]), mpush) : o_.bound_mult_init;
      if (has_u_[i]) zu_[i] = warm ? std::max(mu_ / (xu_[i] - w_[i]), mpush) : o_.bound_mult_init;
    }
  }
  if (!evalC(w_.data(), c_.data())) throwEval(nlpError("the constraints at the start"));
  if (!evalF(w_.data(), f_)) throwEval(nlpError("the objective at the start"));
  // Slacks inside their bounds, elastic variables closing each row.
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      const double l = sl_[j], u = su_[j];
      double pl = row_has_l_[j] ? push * std::max(1.0, std::abs(l)) : 0.0;
      double pu = row_has_u_[j] ? push * std::max(1.0, std::abs(u)) : 0.0;
      if (row_has_l_[j] && row_has_u_[j]) {
        pl = std::min(pl, frac * (u - l));
        pu = std::min(pu, frac * (u - l));
      }
      double s = c_[j];
      if (row_has_l_[j]) s = std::max(s, l + pl);
      if (row_has_u_[j]) s = std::min(s, u - pu);
      s_[j] = s;
      const double lj = lam_[j];
      zsl_[j] =
          row_has_l_[j] ? std::max(warm ? std::max(-lj, 0.0) : o_.bound_mult_init, mpush) : 0.0;
      zsu_[j] =
          row_has_u_[j] ? std::max(warm ? std::max(lj, 0.0) : o_.bound_mult_init, mpush) : 0.0;
    }
    if (r == Row::Elastic || r == Row::ElasticIneq) {
      const double base = r == Row::Elastic ? target_[j] : s_[j];
      const double t0 = mu_ / rho_;
      tl_[j] = std::max(base - c_[j], 0.0) + t0;
      tu_[j] = std::max(c_[j] - base, 0.0) + t0;
      ztl_[j] = mu_ / tl_[j];
      ztu_[j] = mu_ / tu_[j];
    }
  }
  filter_.clear();
  delta_w_last_ = 0.0;
}

// ---- measures -----------------------------------------------------------------------

void InteriorPoint::Run::rowResiduals(const double* c, const double* s, const double* tl,
                                      const double* tu, double* out) const {
  for (int j = 0; j < m_; ++j) {
    switch (row_[j]) {
      case Row::Hard:
        out[j] = c[j] - target_[j];
        break;
      case Row::Elastic:
        out[j] = c[j] - target_[j] + tl[j] - tu[j];
        break;
      case Row::Inequality:
        out[j] = c[j] - s[j];
        break;
      case Row::ElasticIneq:
        out[j] = c[j] - s[j] + (row_has_l_[j] ? tl[j] : 0.0) - (row_has_u_[j] ? tu[j] : 0.0);
        break;
      case Row::Inactive:
        out[j] = 0.0;
        break;
    }
  }
}

double InteriorPoint::Run::theta(const double* c, const double* s, const double* tl,
                                 const double* tu) {
  rowResiduals(c, s, tl, tu, resid_.data());
  double t = 0.0;
  for (int j = 0; j < m_; ++j) t += std::abs(resid_[j]);
  return t;
}

double InteriorPoint::Run::barrierObjective(double f, const double* w, const double* s,
                                            const double* tl, const double* tu) const {
  double phi = f, logs = 0.0;
  for (int i = 0; i < n_; ++i) {
    if (has_l_[i]) logs += std::log(w[i] - xl_[i]);
    if (has_u_[i]) logs += std::log(xu_[i] - w[i]);
  }
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      if (row_has_l_[j]) logs += std::log(s[j] - sl_[j]);
      if (row_has_u_[j]) logs += std::log(su_[j] - s[j]);
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j])) {
      phi += rho_ * tl[j];
      logs += std::log(tl[j]);
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j])) {
      phi += rho_ * tu[j];
      logs += std::log(tu[j]);
    }
  }
  return phi - mu_ * logs;
}

// grad(phi)' d for the current step (sol_ holds dw; ds_, dtl_, dtu_ the rest).
double InteriorPoint::Run::barrierDirectional() const {
  double d = 0.0;
  for (int i = 0; i < n_; ++i) {
    double g = grad_[i];
    if (has_l_[i]) g -= mu_ / (w_[i] - xl_[i]);
    if (has_u_[i]) g += mu_ / (xu_[i] - w_[i]);
    d += g * sol_[i];
  }
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      double g = 0.0;
      if (row_has_l_[j]) g -= mu_ / (s_[j] - sl_[j]);
      if (row_has_u_[j]) g += mu_ / (su_[j] - s_[j]);
      d += g * ds_[j];
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j]))
      d += (rho_ - mu_ / tl_[j]) * dtl_[j];
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j]))
      d += (rho_ - mu_ / tu_[j]) * dtu_[j];
  }
  return d;
}

InteriorPoint::Run::Errors InteriorPoint::Run::errors(double mu) {
  Errors e;
  // Dual infeasibility: grad f + J' lambda - z_l + z_u, and the slacks' stationarity.
  std::fill(grad_scale_.begin(), grad_scale_.end(), 0.0);
  for (size_t k = 0; k < jac_.size(); ++k)
    grad_scale_[jac_cols_[k]] += jac_[k] * lam_[jac_rows_[k]];
  double znorm = 0.0, lnorm = 0.0;
  int nz = 0;
  for (int i = 0; i < n_; ++i) {
    const double r = grad_[i] + grad_scale_[i] - zl_[i] + zu_[i];
    e.dual = std::max(e.dual, std::abs(r));
    if (has_l_[i]) {
      e.compl_ = std::max(e.compl_, std::abs((w_[i] - xl_[i]) * zl_[i] - mu));
      znorm += zl_[i];
      ++nz;
    }
    if (has_u_[i]) {
      e.compl_ = std::max(e.compl_, std::abs((xu_[i] - w_[i]) * zu_[i] - mu));
      znorm += zu_[i];
      ++nz;
    }
  }
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inactive) continue;
    lnorm += std::abs(lam_[j]);
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      e.dual = std::max(e.dual, std::abs(-lam_[j] - zsl_[j] + zsu_[j]));
      if (row_has_l_[j]) {
        e.compl_ = std::max(e.compl_, std::abs((s_[j] - sl_[j]) * zsl_[j] - mu));
        znorm += zsl_[j];
        ++nz;
      }
      if (row_has_u_[j]) {
        e.compl_ = std::max(e.compl_, std::abs((su_[j] - s_[j]) * zsu_[j] - mu));
        znorm += zsu_[j];
        ++nz;
      }
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j])) {
      e.dual = std::max(e.dual, std::abs(rho_ + lam_[j] - ztl_[j]));
      e.compl_ = std::max(e.compl_, std::abs(tl_[j] * ztl_[j] - mu));
      znorm += ztl_[j];
      ++nz;
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j])) {
      e.dual = std::max(e.dual, std::abs(rho_ - lam_[j] - ztu_[j]));
      e.compl_ = std::max(e.compl_, std::abs(tu_[j] * ztu_[j] - mu));
      znorm += ztu_[j];
      ++nz;
    }
  }
  rowResiduals(c_.data(), s_.data(), tl_.data(), tu_.data(), resid_.data());
  double primal_unscaled = 0.0;
  for (int j = 0; j < m_; ++j) {
    e.primal = std::max(e.primal, std::abs(resid_[j]));
    primal_unscaled = std::max(primal_unscaled, std::abs(resid_[j]) / row_scale_[j]);
  }
  const double sd = std::max(kScaleMax, (lnorm + znorm) / std::max(1, m_ + nz)) / kScaleMax;
  const double sc = std::max(kScaleMax, znorm / std::max(1, nz)) / kScaleMax;
  e.scaled = std::max({e.dual / sd, e.primal, e.compl_ / sc});
  e.dual_unscaled = e.dual / obj_scale_;
  e.compl_unscaled = e.compl_ / obj_scale_;
  e.primal_unscaled = primal_unscaled;
  return e;
}

// ---- the Newton system ----------------------------------------------------------------

void InteriorPoint::Run::buildDiagonals(double delta_w) {
  for (int i = 0; i < n_; ++i) {
    double d = delta_w;
    if (has_l_[i]) d += zl_[i] / (w_[i] - xl_[i]);
    if (has_u_[i]) d += zu_[i] / (xu_[i] - w_[i]);
    diag_[i] = d;
  }
  const double dc = o_.equality_regularization;
  for (int j = 0; j < m_; ++j) {
    double g = 0.0, g0 = 0.0;
    sig_s_[j] = sig_tl_[j] = sig_tu_[j] = 0.0;
    const Row r = row_[j];
    if (r == Row::Inactive) {
      gamma_[j] = gamma0_[j] = kInf;
      continue;
    }
    if (layout_.rowKind(j) != RowKind::Path) {
      gamma_[j] = gamma0_[j] = 0.0;  // exact in the recursion
      continue;
    }
    if (r == Row::Hard) {
      g = dc;
      g0 = 0.0;
    }
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      double sg = delta_w;
      if (row_has_l_[j]) sg += zsl_[j] / (s_[j] - sl_[j]);
      if (row_has_u_[j]) sg += zsu_[j] / (su_[j] - s_[j]);
      sig_s_[j] = sg;
      g += 1.0 / sg;
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j])) {
      sig_tl_[j] = ztl_[j] / tl_[j] + delta_w;
      g += 1.0 / sig_tl_[j];
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j])) {
      sig_tu_[j] = ztu_[j] / tu_[j] + delta_w;
      g += 1.0 / sig_tu_[j];
    }
    if (r != Row::Hard) g0 = g;
    gamma_[j] = g;
    gamma0_[j] = g0;
  }
}

// rhs = -[grad phi + J' lambda; row residuals - slack terms]; `row_resid` is
// the rows' residual (the current one, or a second-order correction's).
void InteriorPoint::Run::buildRhs(const double* row_resid) {
  std::fill(rhs_.begin(), rhs_.begin() + n_, 0.0);
  for (size_t k = 0; k < jac_.size(); ++k) rhs_[jac_cols_[k]] -= jac_[k] * lam_[jac_rows_[k]];
  for (int i = 0; i < n_; ++i) {
    double g = grad_[i];
    if (has_l_[i]) g -= mu_ / (w_[i] - xl_[i]);
    if (has_u_[i]) g += mu_ / (xu_[i] - w_[i]);
    rhs_[i] -= g;
  }
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    double v = -row_resid[j];
    rtil_s_[j] = rtil_tl_[j] = rtil_tu_[j] = 0.0;
    if (r == Row::Inactive) {
      v = 0.0;
    } else {
      // Each row-local variable v with row coefficient a: Sigma dv + a dl = -rtil,
      // rtil = grad phi_v + a lambda; the row's rhs gains sum a rtil / Sigma.
      if (r == Row::Inequality || r == Row::ElasticIneq) {
        double g = 0.0;
        if (row_has_l_[j]) g -= mu_ / (s_[j] - sl_[j]);
        if (row_has_u_[j]) g += mu_ / (su_[j] - s_[j]);
        rtil_s_[j] = g - lam_[j];
        v += -rtil_s_[j] / sig_s_[j];
      }
      if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j])) {
        rtil_tl_[j] = rho_ - mu_ / tl_[j] + lam_[j];
        v += rtil_tl_[j] / sig_tl_[j];
      }
      if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j])) {
        rtil_tu_[j] = rho_ - mu_ / tu_[j] - lam_[j];
        v += -rtil_tu_[j] / sig_tu_[j];
      }
    }
    rhs_[n_ + j] = v;
  }
}

// Ipopt's inertia correction: the smallest delta_w (from the last one, scaled
// by 1/3 or up by 8, 100 the first time) for which the recursion succeeds.
bool InteriorPoint::Run::singularDefect(int interval) {
  throw Failure{SolveStatus::Failed,
                "riccati_ipm: interval " + std::to_string(interval) + " (knots " +
                    std::to_string(interval) + "-" + std::to_string(interval + 1) +
                    "): the defect's Jacobian with respect to the next knot's state is singular "
                    "(an implicit integrator with too large a step?)"};
}

bool InteriorPoint::Run::factorizeWithCorrection(IpmStatistics& stats, double at_least) {
  // With carry_perturbation, an iteration after a perturbed one starts from the
  // last perturbation decreased, instead of trying none first (which fails again
  // on a nonconvex problem and costs a factorisation).
  const bool knots = o_.inertia_correction == IpmOptions::InertiaCorrection::Knot;
  kkt_.setKnotRegularization(knots, o_.first_hessian_perturbation, o_.max_hessian_perturbation);
  if (knots && at_least == 0.0) kkt_.newKnotRegularization(o_.perturbation_decrease);
  const double carried = delta_w_last_ * o_.perturbation_decrease;
  double dw =
      !knots && o_.carry_perturbation && delta_w_ > 0.0 && carried >= o_.min_hessian_perturbation
          ? carried
          : 0.0;
  if (at_least > 0.0) dw = std::max(dw, at_least);
  if (jacobian_changed_) {
    const auto t0 = Clock::now();
    const FactorStatus f = kkt_.linearize(blocks_.data());
    linear_s_ += seconds(t0);
    factor_s_ += seconds(t0);
    stats.factor_flops += kkt_.linearizeFlops();
    if (f.kind == FactorStatus::SingularDefect) return singularDefect(f.stage);
    jacobian_changed_ = false;
  }
  for (int attempt = 0;; ++attempt) {
    buildDiagonals(dw);
    const auto t0 = Clock::now();
    const FactorStatus f = kkt_.factorize(diag_.data(), gamma_.data());
    linear_s_ += seconds(t0);
    factor_s_ += seconds(t0);
    ++stats.factorizations;
    stats.factor_flops += kkt_.factorFlops();
    if (f.ok()) {
      delta_w_ = dw;
      if (dw > 0.0) delta_w_last_ = dw;
      return true;
    }
    ++inertia_fixes_;
    if (dw == 0.0)
      dw = delta_w_last_ == 0.0
               ? o_.first_hessian_perturbation
               : std::max(o_.min_hessian_perturbation, delta_w_last_ * o_.perturbation_decrease);
    else
      dw *= (delta_w_last_ == 0.0 ? 100.0 : 8.0);
    if (dw > o_.max_hessian_perturbation) return false;
  }
}

// sol = K^-1 rhs, refined against the system without the equality regularisation.
// Returns Ipopt's residual ratio |K x - b| / (min(|x|, 1e6 |b|) + |b|) of the
// unregularised system at the end (max norms).
double InteriorPoint::Run::solveRefined(IpmStatistics& stats) {
  const auto t0 = Clock::now();
  kkt_.solve(rhs_.data(), sol_.data());
  double rhs_norm = 0.0;
  for (double v : rhs_) rhs_norm = std::max(rhs_norm, std::abs(v));
  const auto ratio = [&](double r) {
    double x = 0.0;
    for (double v : sol_) x = std::max(x, std::abs(v));
    return r / (std::min(x, 1e6 * rhs_norm) + rhs_norm + 1e-300);
  };
  double last = kInf, result = kInf;
  for (int it = 0;; ++it) {
    kkt_.multiply(gamma0_.data(), sol_.data(), res_.data());
    double r = 0.0;
    for (int i = 0; i < n_ + m_; ++i) {
      res_[i] = rhs_[i] - res_[i];
      r = std::max(r, std::abs(res_[i]));
    }
    if (o_.print_level >= 2)
      std::printf("  refinement %d: residual %.3e (rhs %.3e)\n", it, r, rhs_norm);
    if (it > 0 && !(r < last)) {
      // Diverging: back to the previous iterate, whose ratio is `result`.
      for (int i = 0; i < n_ + m_; ++i) sol_[i] -= corr_[i];
      break;
    }
    result = ratio(r);
    if (!(result > o_.refinement_tol) || it >= o_.max_refinement_steps || !(r < 0.5 * last)) break;
    last = r;
    kkt_.solve(res_.data(), corr_.data());
    for (int i = 0; i < n_ + m_; ++i) sol_[i] += corr_[i];
    ++stats.refinement_steps;
  }
  linear_s_ += seconds(t0);
  return result;
}

// Row-local steps (slacks, elastic variables) and the bound multipliers' steps.
void InteriorPoint::Run::recoverSteps() {
  recoverRowSteps();
  recoverBoundDuals();
}

void InteriorPoint::Run::recoverRowSteps() {
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    const double dl = sol_[n_ + j];
    ds_[j] = dtl_[j] = dtu_[j] = 0.0;
    if (r == Row::Inequality || r == Row::ElasticIneq) ds_[j] = -(rtil_s_[j] - dl) / sig_s_[j];
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j]))
      dtl_[j] = -(rtil_tl_[j] + dl) / sig_tl_[j];
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j]))
      dtu_[j] = -(rtil_tu_[j] - dl) / sig_tu_[j];
  }
}

void InteriorPoint::Run::recoverBoundDuals() {
  for (int i = 0; i < n_; ++i) {
    dzl_[i] =
        has_l_[i] ? mu_ / (w_[i] - xl_[i]) - zl_[i] - zl_[i] / (w_[i] - xl_[i]) * sol_[i] : 0.0;
    dzu_[i] =
        has_u_[i] ? mu_ / (xu_[i] - w_[i]) - zu_[i] + zu_[i] / (xu_[i] - w_[i]) * sol_[i] : 0.0;
  }
}

void InteriorPoint::Run::fractionToBoundary(double tau, double& ap, double& ad) const {
  ap = 1.0;
  ad = 1.0;
  const auto primal = [&](double dist, double step) {
    if (step < 0.0) ap = std::min(ap, -tau * dist / step);
  };
  const auto dual = [&](double z, double dz) {
    if (dz < 0.0) ad = std::min(ad, -tau * z / dz);
  };
  for (int i = 0; i < n_; ++i) {
    if (has_l_[i]) {
      primal(w_[i] - xl_[i], sol_[i]);
      dual(zl_[i], dzl_[i]);
    }
    if (has_u_[i]) {
      primal(xu_[i] - w_[i], -sol_[i]);
      dual(zu_[i], dzu_[i]);
    }
  }
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      if (row_has_l_[j]) {
        const double d = s_[j] - sl_[j];
        primal(d, ds_[j]);
        dual(zsl_[j], mu_ / d - zsl_[j] - zsl_[j] / d * ds_[j]);
      }
      if (row_has_u_[j]) {
        const double d = su_[j] - s_[j];
        primal(d, -ds_[j]);
        dual(zsu_[j], mu_ / d - zsu_[j] + zsu_[j] / d * ds_[j]);
      }
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j])) {
      primal(tl_[j], dtl_[j]);
      dual(ztl_[j], mu_ / tl_[j] - ztl_[j] - ztl_[j] / tl_[j] * dtl_[j]);
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j])) {
      primal(tu_[j], dtu_[j]);
      dual(ztu_[j], mu_ / tu_[j] - ztu_[j] - ztu_[j] / tu_[j] * dtu_[j]);
    }
  }
}

// The quality function q(sigma) of Ipopt's oracle: the squared 2-norms, per
// entry, of the dual and primal infeasibility scaled by (1 - alpha) and of the
// complementarity after the step, minimised by golden section over log sigma.
double InteriorPoint::Run::bestCentring(double mu_avg, double tau) {
  // The current dual and primal infeasibility (squared norms per entry).
  const Errors e = errors(0.0);
  (void)e;
  double dual2 = 0.0, primal2 = 0.0;
  int nd = 0, np = 0;
  for (int i = 0; i < n_; ++i) {
    const double r = grad_[i] + grad_scale_[i] - zl_[i] + zu_[i];  // grad_scale_ = J' lambda
    dual2 += r * r;
    ++nd;
  }
  for (int j = 0; j < m_; ++j) {
    if (row_[j] == Row::Inactive) continue;
    primal2 += resid_[j] * resid_[j];
    ++np;
  }
  dual2 /= std::max(1, nd);
  primal2 /= std::max(1, np);
  const auto quality = [&](double log_sigma) {
    const double sigma = std::pow(10.0, log_sigma);
    combineStep(sigma);
    mu_ = sigma * mu_avg;
    recoverBoundDuals();
    double ap = 1.0, ad = 1.0;
    fractionToBoundary(tau, ap, ad);
    // The complementarity after the step, squared per pair.
    double c2 = 0.0;
    int nc = 0;
    const auto pair = [&](double d, double dd, double z, double dz) {
      const double v = (d + ap * dd) * (z + ad * dz);
      c2 += v * v;
      ++nc;
    };
    for (int i = 0; i < n_; ++i) {
      if (has_l_[i]) pair(w_[i] - xl_[i], sol_[i], zl_[i], dzl_[i]);
      if (has_u_[i]) pair(xu_[i] - w_[i], -sol_[i], zu_[i], dzu_[i]);
    }
    for (int j = 0; j < m_; ++j) {
      const Row r = row_[j];
      if (r == Row::Inequality || r == Row::ElasticIneq) {
        if (row_has_l_[j]) {
          const double d = s_[j] - sl_[j];
          pair(d, ds_[j], zsl_[j], mu_ / d - zsl_[j] - zsl_[j] / d * ds_[j]);
        }
        if (row_has_u_[j]) {
          const double d = su_[j] - s_[j];
          pair(d, -ds_[j], zsu_[j], mu_ / d - zsu_[j] + zsu_[j] / d * ds_[j]);
        }
      }
      if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j]))
        pair(tl_[j], dtl_[j], ztl_[j], mu_ / tl_[j] - ztl_[j] - ztl_[j] / tl_[j] * dtl_[j]);
      if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j]))
        pair(tu_[j], dtu_[j], ztu_[j], mu_ / tu_[j] - ztu_[j] - ztu_[j] / tu_[j] * dtu_[j]);
    }
    return (1.0 - ad) * (1.0 - ad) * dual2 + (1.0 - ap) * (1.0 - ap) * primal2 +
           c2 / std::max(1, nc);
  };
  const double lo0 = std::log10(1e-6), hi0 = std::log10(o_.sigma_max);
  double lo = lo0, hi = hi0;
  constexpr double kGolden = 0.6180339887498949;
  double a = hi - kGolden * (hi - lo), b = lo + kGolden * (hi - lo);
  double qa = quality(a), qb = quality(b);
  for (int it = 0; it < 12 && hi - lo > 1e-2; ++it) {
    if (qa < qb) {
      hi = b;
      b = a;
      qb = qa;
      a = hi - kGolden * (hi - lo);
      qa = quality(a);
    } else {
      lo = a;
      a = b;
      qa = qb;
      b = lo + kGolden * (hi - lo);
      qb = quality(b);
    }
  }
  double best = qa < qb ? a : b, qbest = std::min(qa, qb);
  for (double end : {lo0, hi0}) {
    const double q = quality(end);
    if (q < qbest) {
      qbest = q;
      best = end;
    }
  }
  return std::pow(10.0, best);
}

double InteriorPoint::Run::complementarity(double ap, double ad) const {
  double sum = 0.0;
  int count = 0;
  const auto pair = [&](double d, double dd, double z, double dz) {
    sum += (d + ap * dd) * (z + ad * dz);
    ++count;
  };
  for (int i = 0; i < n_; ++i) {
    if (has_l_[i]) pair(w_[i] - xl_[i], sol_[i], zl_[i], dzl_[i]);
    if (has_u_[i]) pair(xu_[i] - w_[i], -sol_[i], zu_[i], dzu_[i]);
  }
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      if (row_has_l_[j]) {
        const double d = s_[j] - sl_[j];
        pair(d, ds_[j], zsl_[j], mu_ / d - zsl_[j] - zsl_[j] / d * ds_[j]);
      }
      if (row_has_u_[j]) {
        const double d = su_[j] - s_[j];
        pair(d, -ds_[j], zsu_[j], mu_ / d - zsu_[j] + zsu_[j] / d * ds_[j]);
      }
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j]))
      pair(tl_[j], dtl_[j], ztl_[j], mu_ / tl_[j] - ztl_[j] - ztl_[j] / tl_[j] * dtl_[j]);
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j]))
      pair(tu_[j], dtu_[j], ztu_[j], mu_ / tu_[j] - ztu_[j] - ztu_[j] / tu_[j] * dtu_[j]);
  }
  return count > 0 ? sum / count : 0.0;
}

void InteriorPoint::Run::trialPoint(double a, const double* dw, const double* ds, const double* dtl,
                                    const double* dtu) {
  for (int i = 0; i < n_; ++i) wt_[i] = w_[i] + a * dw[i];
  for (int j = 0; j < m_; ++j) {
    st_[j] = s_[j] + a * ds[j];
    tlt_[j] = tl_[j] + a * dtl[j];
    tut_[j] = tu_[j] + a * dtu[j];
  }
}

// Takes the trial point (wt_, st_, tlt_, tut_, ct_, ft_) with the step's
// multipliers: lambda by the primal step, bound multipliers by the dual one.
void InteriorPoint::Run::accept(double ap, double ad) {
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      if (row_has_l_[j]) {
        const double d = s_[j] - sl_[j];
        zsl_[j] += ad * (mu_ / d - zsl_[j] - zsl_[j] / d * ds_[j]);
      }
      if (row_has_u_[j]) {
        const double d = su_[j] - s_[j];
        zsu_[j] += ad * (mu_ / d - zsu_[j] + zsu_[j] / d * ds_[j]);
      }
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j]))
      ztl_[j] += ad * (mu_ / tl_[j] - ztl_[j] - ztl_[j] / tl_[j] * dtl_[j]);
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j]))
      ztu_[j] += ad * (mu_ / tu_[j] - ztu_[j] - ztu_[j] / tu_[j] * dtu_[j]);
  }
  (void)ap;
  for (int i = 0; i < n_; ++i) {
    zl_[i] += ad * dzl_[i];
    zu_[i] += ad * dzu_[i];
  }
  std::swap(w_, wt_);
  std::swap(s_, st_);
  std::swap(tl_, tlt_);
  std::swap(tu_, tut_);
  std::swap(c_, ct_);
  f_ = ft_;
  // Keep each bound multiplier within a factor kKappaSigma of mu / distance.
  const auto clamp = [&](double& z, double d) {
    const double c = mu_ / d;
    z = std::max(std::min(z, kKappaSigma * c), c / kKappaSigma);
  };
  for (int i = 0; i < n_; ++i) {
    if (has_l_[i]) clamp(zl_[i], w_[i] - xl_[i]);
    if (has_u_[i]) clamp(zu_[i], xu_[i] - w_[i]);
  }
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inequality || r == Row::ElasticIneq) {
      if (row_has_l_[j]) clamp(zsl_[j], s_[j] - sl_[j]);
      if (row_has_u_[j]) clamp(zsu_[j], su_[j] - s_[j]);
    }
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j])) clamp(ztl_[j], tl_[j]);
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j])) clamp(ztu_[j], tu_[j]);
  }
}

void InteriorPoint::Run::printIteration(int iter, double f, const Errors& e, double ad, double ap,
                                        char kind) const {
  if (o_.print_level < 1) return;
  const double reg = std::max(delta_w_, kkt_.maxKnotRegularization());
  if (iter % 10 == 0)
    std::printf("iter    objective    inf_pr   inf_du lg(mu)  lg(rg) alpha_du alpha_pr ls\n");
  std::printf("%4d %14.7e %8.2e %8.2e %6.1f %7s %8.2e %8.2e %c\n", iter, f / obj_scale_,
              e.primal_unscaled, e.dual_unscaled, std::log10(mu_),
              reg > 0 ? std::to_string(static_cast<int>(std::round(std::log10(reg)))).c_str() : "-",
              ad, ap, kind);
  std::fflush(stdout);
}

// ---- the result ------------------------------------------------------------------------

void InteriorPoint::Run::fillResult(SolveResult& r, bool every_path_row) {
  // Back inside the NLP's own bounds (they were relaxed by bound_relax_factor);
  // not a real-time plan, whose states the forward simulation set.
  r.solution.x = w_;
  if (!every_path_row)
    for (int i = 0; i < n_; ++i)
      r.solution.x[i] = std::min(std::max(r.solution.x[i], xl0_[i]), xu0_[i]);
  r.solution.lambda.assign(m_, 0.0);
  for (int j = 0; j < m_; ++j) r.solution.lambda[j] = lam_[j] * row_scale_[j] / obj_scale_;
  r.solution.z_lower.assign(n_, 0.0);
  r.solution.z_upper.assign(n_, 0.0);
  for (int i = 0; i < n_; ++i) {
    r.solution.z_lower[i] = zl_[i] / obj_scale_;
    r.solution.z_upper[i] = zu_[i] / obj_scale_;
  }
  r.objective = f_ / obj_scale_;
  // Softened rows: the NLP's own bounds, unscaled, at the returned point.
  r.softened_rows.clear();
  for (int j = 0; j < m_; ++j) {
    const Row t = row_[j];
    const bool softened = t == Row::Elastic || t == Row::ElasticIneq;
    if (!softened && !(every_path_row && layout_.rowKind(j) == RowKind::Path && t != Row::Inactive))
      continue;
    const double cj = c_[j] / row_scale_[j];
    const bool equality = t == Row::Elastic || t == Row::Hard;
    const double lo = equality ? target_[j] / row_scale_[j] : gl_[j];
    const double hi = equality ? target_[j] / row_scale_[j] : gu_[j];
    const double v = std::max({lo - cj, cj - hi, 0.0});
    if (v > o_.constr_viol_tol) r.softened_rows.push_back({j, v});
  }
  std::sort(r.softened_rows.begin(), r.softened_rows.end(),
            [](const SoftenedRow& a, const SoftenedRow& b) { return a.violation > b.violation; });
}

SolveResult InteriorPoint::Run::solve(const PrimalDual* start, const IpmOptions& options,
                                      const std::atomic<bool>& stop, IpmStatistics& stats) {
  o_ = options;
  if (o_.real_time_iterations && start && start->hasMultipliers())
    return solveRealTime(start, stop, stats);
  const auto t_start = Clock::now();
  SolveResult result;
  eval_s_ = linear_s_ = factor_s_ = 0.0;
  inertia_fixes_ = inaccurate_solves_ = restorations_ = 0;
  has_feasible_ = false;
  int iter = 0;
  try {
    classify();
    initialise(start);
    if (!evalFirstDerivatives()) throwEval(nlpError("a derivative at the start"));
    if (!(start && start->hasMultipliers()) && o_.least_square_init_multipliers)
      leastSquareMultipliers(stats);
    if (!evalHessian()) throwEval(nlpError("the Hessian at the start"));
    double theta0 = theta(c_.data(), s_.data(), tl_.data(), tu_.data());
    const double theta_max = 1e4 * std::max(1.0, theta0);
    const double theta_min = 1e-4 * std::max(1.0, theta0);
    int acceptable_count = 0;
    bool free_mode = o_.adaptive_mu;
    progress_.clear();
    const double mu_max = o_.mu_max_factor * std::max(complementarity0(), 1e-300);
    const double mu_floor =
        std::max(o_.mu_min, std::min(o_.tol, o_.compl_inf_tol) / (o_.barrier_tol_factor + 1.0));
    double tau = std::max(o_.tau_min, 1.0 - mu_);
    double alpha_du = 0.0, alpha_pr = 0.0;
    char kind = ' ';
    for (;; ++iter) {
      Errors e = errors(0.0);
      if (e.primal_unscaled <= o_.constr_viol_tol) {
        std::copy(w_.begin(), w_.end(), feasible_.begin());
        has_feasible_ = true;
      }
      printIteration(iter, f_, e, alpha_du, alpha_pr, kind);
      const bool converged = e.scaled <= o_.tol && e.dual_unscaled <= o_.dual_inf_tol &&
                             e.primal_unscaled <= o_.constr_viol_tol &&
                             e.compl_unscaled <= o_.compl_inf_tol;
      if (converged) {
        result.status = SolveStatus::Success;
        break;
      }
      const bool acceptable = e.scaled <= o_.acceptable_tol &&
                              e.dual_unscaled <= o_.acceptable_dual_inf_tol &&
                              e.primal_unscaled <= o_.acceptable_constr_viol_tol &&
                              e.compl_unscaled <= o_.acceptable_compl_inf_tol;
      acceptable_count = acceptable ? acceptable_count + 1 : 0;
      if (acceptable && acceptable_count >= o_.acceptable_iter) {
        result.status = SolveStatus::Acceptable;
        break;
      }
      if (iter >= o_.max_iterations) {
        result.status = SolveStatus::MaxIterations;
        result.message = "riccati_ipm: stopped at the iteration limit (" +
                         std::to_string(o_.max_iterations) + ")";
        break;
      }
      if (stop.load(std::memory_order_relaxed)) {
        result.status = SolveStatus::Interrupted;
        result.message = "riccati_ipm: interrupted";
        break;
      }
      // Monotone barrier updates (monotone strategy, or the adaptive one's fixed
      // mode): decrease mu as long as the barrier problem is solved well enough;
      // in fixed mode a solved barrier problem returns to free mode instead.
      if (!free_mode) {
        for (;;) {
          if (mu_ <= mu_floor) break;
          const Errors em = errors(mu_);
          if (!(em.scaled <= o_.barrier_tol_factor * mu_)) break;
          if (o_.adaptive_mu) {
            free_mode = true;
            progress_.clear();
            break;
          }
          mu_ = std::max(mu_floor, std::min(o_.mu_linear_decrease * mu_,
                                            std::pow(mu_, o_.mu_superlinear_power)));
          tau = std::max(o_.tau_min, 1.0 - mu_);
          filter_.clear();
        }
      }
      // Newton step: inertia-correct, and accurate enough, else more regularised
      // (Ipopt's residual_ratio_singular: the system is treated as singular).
      bool factorized = factorizeWithCorrection(stats);
      for (;;) {
        if (!factorized) break;
        double worst = 0.0;
        rowResiduals(c_.data(), s_.data(), tl_.data(), tu_.data(), resid_.data());
        if (free_mode) {
          // The quality-function oracle (Nocedal, Waechter and Waltz): the step for
          // mu = sigma avg(compl) is d_aff + sigma d_cen, by linearity; sigma
          // minimises a model of the KKT error after the step with its step sizes.
          const double mu_avg = complementarity0();
          mu_ = 0.0;
          buildRhs(resid_.data());
          worst = std::max(worst, solveRefined(stats));
          recoverRowSteps();
          keepStep(aff_);
          mu_ = mu_avg;
          buildRhs(resid_.data());
          worst = std::max(worst, solveRefined(stats));
          recoverRowSteps();
          keepStep(cen_);
          for (size_t i = 0; i < cen_.sol.size(); ++i) cen_.sol[i] -= aff_.sol[i];
          for (int j = 0; j < m_; ++j) {
            cen_.ds[j] -= aff_.ds[j];
            cen_.dtl[j] -= aff_.dtl[j];
            cen_.dtu[j] -= aff_.dtu[j];
          }
          if (worst <= o_.residual_ratio_singular) {
            const double sigma = bestCentring(mu_avg, tau);
            mu_ = std::min(mu_max, std::max(mu_floor, sigma * mu_avg));
            combineStep((mu_ / std::max(mu_avg, 1e-300)));
            tau = std::max(o_.tau_min, 1.0 - mu_);
            filter_.clear();
          } else {
            mu_ = mu_avg;
          }
        } else {
          buildRhs(resid_.data());
          worst = solveRefined(stats);
          recoverRowSteps();
        }
        if (worst <= o_.residual_ratio_singular) break;
        ++inaccurate_solves_;
        factorized = factorizeWithCorrection(
            stats, delta_w_ > 0.0 ? 8.0 * delta_w_ : o_.first_hessian_perturbation);
      }
      if (!factorized) {
        result.status = SolveStatus::Failed;
        result.message = "riccati_ipm: no Hessian regularisation up to " +
                         std::to_string(o_.max_hessian_perturbation) +
                         " made the Newton system positive definite and solvable";
        break;
      }
      recoverBoundDuals();
      double ap = 1.0, ad = 1.0;
      fractionToBoundary(tau, ap, ad);
      // Filter line search.
      const double th = theta(c_.data(), s_.data(), tl_.data(), tu_.data());
      const double phi = barrierObjective(f_, w_.data(), s_.data(), tl_.data(), tu_.data());
      const double dphi = barrierDirectional();
      const double alpha_min =
          kAlphaMinFactor *
          (dphi < 0.0 ? std::min({kGammaTheta, kGammaPhi * th / -dphi,
                                  kDelta * std::pow(th, kSTheta) / std::pow(-dphi, kSPhi)})
                      : kGammaTheta);
      bool accepted = false, f_type = false;
      double alpha = ap;
      (void)ad;
      kind = 'f';
      int trials = 0;
      const auto inFilter = [&](double t, double p) {
        for (const auto& [ft, fp] : filter_)
          if (t >= ft && p >= fp) return true;
        return false;
      };
      const auto acceptable_trial = [&](double a, double th_t, double phi_t, bool& ftype) {
        if (!(th_t <= theta_max) || inFilter(th_t, phi_t)) return false;
        const bool switching =
            dphi < 0.0 && a * std::pow(-dphi, kSPhi) > kDelta * std::pow(th, kSTheta);
        if (th <= theta_min && switching) {
          ftype = true;
          return phi_t <= phi + kEta * a * dphi;
        }
        ftype = false;
        return th_t <= (1.0 - kGammaTheta) * th || phi_t <= phi - kGammaPhi * th;
      };
      while (!accepted) {
        ++trials;
        trialPoint(alpha, sol_.data(), ds_.data(), dtl_.data(), dtu_.data());
        bool ok = evalC(wt_.data(), ct_.data()) && evalF(wt_.data(), ft_);
        double th_t = kInf, phi_t = kInf;
        if (ok) {
          th_t = theta(ct_.data(), st_.data(), tlt_.data(), tut_.data());
          phi_t = barrierObjective(ft_, wt_.data(), st_.data(), tlt_.data(), tut_.data());
          ok = std::isfinite(phi_t) && std::isfinite(th_t);
        }
        if (o_.print_level >= 2)
          std::printf("  trial alpha %.3e: theta %.6e -> %.6e, phi %.10e -> %.10e (dphi %.3e)%s\n",
                      alpha, th, th_t, phi, phi_t, dphi, ok ? "" : " evaluation failed");
        if (ok && acceptable_trial(alpha, th_t, phi_t, f_type)) {
          accepted = true;
          if (!f_type) filter_.push_back({(1.0 - kGammaTheta) * th, phi - kGammaPhi * th});
          break;
        }
        // Second-order corrections on the first trial, when the violation grew:
        // c_soc = alpha c(w) + c(w + alpha d), then alpha_soc c_soc + c(trial).
        if (ok && trials == 1 && th_t >= th && o_.max_soc > 0) {
          saveStep();
          rowResiduals(c_.data(), s_.data(), tl_.data(), tu_.data(), cs_.data());
          rowResiduals(ct_.data(), st_.data(), tlt_.data(), tut_.data(), csoc_.data());
          for (int j = 0; j < m_; ++j) csoc_[j] += alpha * cs_[j];
          double th_old = th_t;
          for (int p = 0; p < o_.max_soc && !accepted; ++p) {
            buildRhs(csoc_.data());
            solveRefined(stats);
            recoverSteps();
            double ap_soc = 1.0, ad_soc = 1.0;
            fractionToBoundary(tau, ap_soc, ad_soc);
            trialPoint(ap_soc, sol_.data(), ds_.data(), dtl_.data(), dtu_.data());
            if (!evalC(wt_.data(), ct_.data()) || !evalF(wt_.data(), ft_)) break;
            const double th_s = theta(ct_.data(), st_.data(), tlt_.data(), tut_.data());
            const double phi_s =
                barrierObjective(ft_, wt_.data(), st_.data(), tlt_.data(), tut_.data());
            if (!std::isfinite(phi_s) || !std::isfinite(th_s)) break;
            if (acceptable_trial(alpha, th_s, phi_s, f_type)) {
              accepted = true;
              alpha = ap_soc;
              ad = ad_soc;
              kind = 'S';
              if (!f_type) filter_.push_back({(1.0 - kGammaTheta) * th, phi - kGammaPhi * th});
              break;
            }
            if (th_s > kKappaSoc * th_old) break;
            th_old = th_s;
            rowResiduals(ct_.data(), st_.data(), tlt_.data(), tut_.data(), resid_.data());
            for (int j = 0; j < m_; ++j) csoc_[j] = ap_soc * csoc_[j] + resid_[j];
          }
          if (accepted) break;
          restoreStep();
        }
        alpha *= 0.5;
        if (alpha < alpha_min) break;
      }
      if (!accepted) {
        // No acceptable step: the feasibility restoration phase, until a point
        // the filter accepts, else the solve stops.
        ++restorations_;
        if (!restore(stats, tau, th, phi)) {
          result.status = SolveStatus::RestorationFailed;
          result.message =
              "riccati_ipm: the line search found no acceptable step and the restoration phase "
              "could not reduce the constraint violation (the problem may be locally infeasible "
              "in its hard constraints)";
          break;
        }
        kind = 'r';
        alpha_pr = alpha_du = 0.0;
        continue;
      }
      alpha_pr = alpha;
      alpha_du = ad;
      accept(alpha, ad);
      if (!evalFirstDerivatives()) {
        result.status = SolveStatus::EvaluationError;
        result.message = nlpError("a derivative");
        break;
      }
      const double alpha_y = o_.alpha_for_y == IpmOptions::AlphaForY::Primal ? alpha
                             : o_.alpha_for_y == IpmOptions::AlphaForY::Full
                                 ? 1.0
                                 : minDualInfeasibilityStep();
      for (int j = 0; j < m_; ++j) lam_[j] += alpha_y * sol_[n_ + j];
      if (!evalHessian()) {
        result.status = SolveStatus::EvaluationError;
        result.message = nlpError("a derivative");
        break;
      }
      if (free_mode) {
        // Progress in free mode: the new (objective, violation) must be acceptable
        // to a filter of the previous free-mode iterates, else fixed mode.
        const double th_new = theta(c_.data(), s_.data(), tl_.data(), tu_.data());
        bool progress = true;
        for (const auto& [pf, pt] : progress_)
          if (!(f_ <= pf - kGammaPhi * pt || th_new <= (1.0 - kGammaTheta) * pt)) progress = false;
        if (progress) {
          progress_.push_back({f_, th_new});
        } else {
          free_mode = false;
          mu_ = std::max(mu_floor, o_.adaptive_mu_monotone_init_factor * complementarity0());
          tau = std::max(o_.tau_min, 1.0 - mu_);
          filter_.clear();
        }
      }
    }
  } catch (const Failure& f) {
    result.status = f.status;
    result.message = f.message;
  }
  result.iterations = iter;
  fillResult(result);
  if (result.status == SolveStatus::Success && !result.softened_rows.empty()) {
    result.status = SolveStatus::Infeasible;
    const SoftenedRow& worst = result.softened_rows.front();
    result.message = "riccati_ipm: converged with " + std::to_string(result.softened_rows.size()) +
                     " softened row(s) still violated; the largest, " +
                     nlp_.constraintName(worst.row) + ", by " + std::to_string(worst.violation);
  }
  if (has_feasible_ && result.status != SolveStatus::Success) result.last_feasible_x = feasible_;
  result.eval_time_s = eval_s_;
  result.linear_solver_time_s = linear_s_;
  result.factorization_time_s = factor_s_;
  result.factorizations = stats.factorizations;
  result.linearizations = iter + 1;
  result.qp_iterations = iter;
  result.solve_time_s = seconds(t_start);
  if (o_.print_level >= 1)
    std::printf(
        "riccati_ipm: %d iterations, %.3f s: evaluation %.3f s, linear algebra %.3f s "
        "(%d factorisations, %.1f Mflop each, %d refinement steps, %d inertia corrections, %d "
        "inaccurate solves, %d restorations)\n",
        iter, result.solve_time_s, eval_s_, linear_s_, stats.factorizations,
        stats.factorizations ? 1e-6 * stats.factor_flops / stats.factorizations : 0.0,
        stats.refinement_steps, inertia_fixes_ + kkt_.knotRegularizations(), inaccurate_solves_,
        restorations_);
  return result;
}

// ---- least-squares multipliers -------------------------------------------------------------

// Ipopt's start for a cold solve: the multipliers that minimise the dual
// infeasibility, from [I J'; J -Gamma][d; l] = [-(grad f - z_l + z_u); 0] with
// identities for the slacks and elastic variables; kept when their largest is
// at most constr_mult_init_max, else zero.
void InteriorPoint::Run::leastSquareMultipliers(IpmStatistics& stats) {
  std::fill(lam_.begin(), lam_.end(), 0.0);
  layout_.zeroHessian(blocks_.data());
  for (int i = 0; i < n_; ++i) diag_[i] = 1.0;
  for (int j = 0; j < m_; ++j) {
    const Row r = row_[j];
    if (r == Row::Inactive) {
      gamma_[j] = gamma0_[j] = kInf;
      continue;
    }
    if (layout_.rowKind(j) != RowKind::Path) {
      gamma_[j] = gamma0_[j] = 0.0;
      continue;
    }
    double g = 0.0;
    if (r == Row::Hard) g = o_.equality_regularization;
    if (r == Row::Inequality || r == Row::ElasticIneq) g += 1.0;
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_l_[j])) g += 1.0;
    if (r == Row::Elastic || (r == Row::ElasticIneq && row_has_u_[j])) g += 1.0;
    gamma_[j] = g;
    gamma0_[j] = r == Row::Hard ? 0.0 : g;
  }
  const auto t0 = Clock::now();
  FactorStatus f = kkt_.linearize(blocks_.data());
  if (f.ok()) f = kkt_.factorize(diag_.data(), gamma_.data());
  linear_s_ += seconds(t0);
  factor_s_ += seconds(t0);
  ++stats.factorizations;
  jacobian_changed_ = false;
  if (!f.ok()) return;
  for (int i = 0; i < n_; ++i) rhs_[i] = -(grad_[i] - zl_[i] + zu_[i]);
  for (int j = 0; j < m_; ++j) {
    // The slacks' stationarity (-l - z_sl + z_su = 0) puts -(z_su - z_sl) on their rows.
    const Row r = row_[j];
    rhs_[n_ + j] = (r == Row::Inequality || r == Row::ElasticIneq) ? -(zsu_[j] - zsl_[j]) : 0.0;
  }
  solveRefined(stats);
  double largest = 0.0;
  for (int j = 0; j < m_; ++j) largest = std::max(largest, std::abs(sol_[n_ + j]));
  if (largest <= o_.constr_mult_init_max)
    for (int j = 0; j < m_; ++j) lam_[j] = row_[j] == Row::Inactive ? 0.0 : sol_[n_ + j];
}

// ---- feasibility restoration -------------------------------------------------------------

// Steps of min zeta/2 |w - w_R|^2 + barrier s.t. the linearised rows (the
// objective and its curvature dropped, the multipliers held), each with a
// backtracking search on the violation alone, until the violation is down to
// 90% of where it started and the filter accepts the point.
bool InteriorPoint::Run::restore(IpmStatistics& stats, double tau, double theta_r, double phi_r) {
  (void)phi_r;
  std::copy(w_.begin(), w_.end(), w0_.begin());  // w_R
  std::copy(lam_.begin(), lam_.end(), c0_.begin());
  std::copy(grad_.begin(), grad_.end(), g0_.begin());
  const auto inFilter = [&](double t, double p) {
    for (const auto& [ft, fp] : filter_)
      if (t >= ft && p >= fp) return true;
    return false;
  };
  double theta = theta_r;
  bool done = false;
  for (int it = 0; it < o_.max_restoration_iterations && !done; ++it) {
    const double zeta = std::sqrt(std::max(mu_, 1e-16));
    // The restoration problem's gradient and Hessian: zeta (w - w_R), zeta I.
    for (int i = 0; i < n_; ++i) grad_[i] = zeta * (w_[i] - w0_[i]);
    std::fill(lam_.begin(), lam_.end(), 0.0);
    layout_.zeroHessian(blocks_.data());
    buildDiagonals(zeta);
    const auto t0 = Clock::now();
    FactorStatus f = kkt_.factorize(diag_.data(), gamma_.data());
    linear_s_ += seconds(t0);
    factor_s_ += seconds(t0);
    ++stats.factorizations;
    if (!f.ok()) break;
    rowResiduals(c_.data(), s_.data(), tl_.data(), tu_.data(), resid_.data());
    buildRhs(resid_.data());
    solveRefined(stats);
    recoverSteps();
    double ap = 1.0, ad = 1.0;
    fractionToBoundary(tau, ap, ad);
    bool moved = false;
    for (double a = ap; a > 1e-10; a *= 0.5) {
      trialPoint(a, sol_.data(), ds_.data(), dtl_.data(), dtu_.data());
      if (!evalC(wt_.data(), ct_.data()) || !evalF(wt_.data(), ft_)) continue;
      const double th_t = theta_(ct_, st_, tlt_, tut_);
      if (std::isfinite(th_t) && th_t <= (1.0 - 1e-4 * a) * theta) {
        accept(a, ad);  // bound multipliers follow; lam_ (zero here) is restored below
        theta = th_t;
        moved = true;
        break;
      }
    }
    std::copy(c0_.begin(), c0_.end(), lam_.begin());
    if (!moved) break;
    const double phi = barrierObjective(f_, w_.data(), s_.data(), tl_.data(), tu_.data());
    done = theta <= 0.9 * theta_r && !inFilter(theta, phi);
  }
  std::copy(c0_.begin(), c0_.end(), lam_.begin());
  if (!evalDerivatives()) throwEval(nlpError("a derivative after the restoration phase"));
  if (done) filter_.clear();
  return done;
}

// ---- real-time iterations ---------------------------------------------------------------

void InteriorPoint::Run::modelAt(const std::vector<double>& w, double& f, double* c, double* grad) {
  for (int i = 0; i < n_; ++i) dw_work_[i] = w[i] - w0_[i];
  std::fill(hd_work_.begin(), hd_work_.end(), 0.0);
  for (size_t e = 0; e < hess_.size(); ++e) {
    const int r = hess_rows_[e], col = hess_cols_[e];
    hd_work_[r] += hess_[e] * dw_work_[col];
    if (r != col) hd_work_[col] += hess_[e] * dw_work_[r];
  }
  // The model's Hessian includes the regularisation that made it convex.
  for (int i = 0; i < n_; ++i) hd_work_[i] += model_delta_ * dw_work_[i];
  f = f0_;
  for (int i = 0; i < n_; ++i) {
    f += (g0_[i] + 0.5 * hd_work_[i]) * dw_work_[i];
    if (grad) grad[i] = g0_[i] + hd_work_[i];
  }
  std::copy(c0_.begin(), c0_.end(), c);
  for (size_t e = 0; e < jac_.size(); ++e) c[jac_rows_[e]] += jac_[e] * dw_work_[jac_cols_[e]];
}

// The RTI scheme (Diehl, Bock and Schloeder 2005; acados, OCS2): linearise at
// the shifted plan, take at most rti_qp_iterations interior-point iterations
// on the quadratic model (no line search: the model is convex once the
// inertia is corrected), optionally linearise again, then restore the
// dynamics and the initial state by chord steps of a forward simulation with
// the controls held. Counted in iterations, never in time.
SolveResult InteriorPoint::Run::solveRealTime(const PrimalDual* start,
                                              const std::atomic<bool>& stop, IpmStatistics& stats) {
  const auto t_start = Clock::now();
  SolveResult result;
  eval_s_ = linear_s_ = factor_s_ = 0.0;
  inertia_fixes_ = inaccurate_solves_ = restorations_ = 0;
  has_feasible_ = false;
  int qp_iterations = 0, linearizations = 0;
  try {
    classify();
    initialise(start);
    // Centre the start (a QP solver's cold start at the shifted plan): every
    // bound multiplier z = mu0 / distance, elastic variables at least mu0 / rho.
    // The shifted duals are off the central path, and an interior-point method
    // started there takes tiny steps.
    {
      const double mu0 = o_.rti_mu_init;
      for (int i = 0; i < n_; ++i) {
        if (has_l_[i]) zl_[i] = mu0 / (w_[i] - xl_[i]);
        if (has_u_[i]) zu_[i] = mu0 / (xu_[i] - w_[i]);
      }
      for (int j = 0; j < m_; ++j) {
        const Row r = row_[j];
        if (r == Row::Inequality || r == Row::ElasticIneq) {
          if (row_has_l_[j]) zsl_[j] = mu0 / (s_[j] - sl_[j]);
          if (row_has_u_[j]) zsu_[j] = mu0 / (su_[j] - s_[j]);
        }
        if (r == Row::Elastic || r == Row::ElasticIneq) {
          const double t_min = mu0 / rho_;
          const double base = r == Row::Elastic ? target_[j] : s_[j];
          tl_[j] = std::max(base - c_[j], 0.0) + t_min;
          tu_[j] = std::max(c_[j] - base, 0.0) + t_min;
          ztl_[j] = mu0 / tl_[j];
          ztu_[j] = mu0 / tu_[j];
        }
      }
      mu_ = mu0;
    }
    for (int lin = 0; lin < o_.rti_linearizations; ++lin) {
      // Linearise at w_.
      if (lin > 0 && !evalC(w_.data(), c_.data())) throwEval(nlpError("the constraints"));
      if (lin > 0 && !evalF(w_.data(), f_)) throwEval(nlpError("the objective"));
      if (!evalDerivatives()) throwEval(nlpError("a derivative"));
      ++linearizations;
      w0_ = w_;
      c0_ = c_;
      g0_ = grad_;
      f0_ = f_;
      model_delta_ = 0.0;
      for (int it = 0; it < o_.rti_qp_iterations; ++it) {
        if (stop.load(std::memory_order_relaxed)) break;
        // The model's error: stop early when the quadratic model is solved.
        const Errors e = errors(0.0);
        if (e.scaled <= o_.tol && e.primal_unscaled <= o_.constr_viol_tol) break;
        // The first factorisation decides the regularisation; it then belongs to
        // the model (W + delta I), so that every QP iteration is a Newton step
        // of the same convex QP. It only grows if a later one needs more.
        if (!factorizeWithCorrection(stats, model_delta_))
          throw Failure{SolveStatus::Failed,
                        "riccati_ipm: no regularisation made the real-time iteration's model "
                        "convex"};
        if (delta_w_ > model_delta_) {
          model_delta_ = delta_w_;
          modelAt(w_, f_, c_.data(), grad_.data());
        }
        // Probing: the affine step decides sigma; then the step for sigma mu.
        rowResiduals(c_.data(), s_.data(), tl_.data(), tu_.data(), resid_.data());
        const double mu_avg = complementarity0();
        mu_ = 0.0;
        buildRhs(resid_.data());
        solveRefined(stats);
        recoverSteps();
        double ap_aff = 1.0, ad_aff = 1.0;
        fractionToBoundary(1.0, ap_aff, ad_aff);
        const double mu_aff = complementarity(ap_aff, ad_aff);
        const double sigma = mu_avg > 0.0 ? std::min(1.0, std::pow(mu_aff / mu_avg, 3.0)) : 0.0;
        mu_ = std::max(o_.mu_min, sigma * mu_avg);
        buildRhs(resid_.data());
        solveRefined(stats);
        recoverSteps();
        double ap = 1.0, ad = 1.0;
        fractionToBoundary(std::max(o_.tau_min, 1.0 - mu_), ap, ad);
        trialPoint(ap, sol_.data(), ds_.data(), dtl_.data(), dtu_.data());
        modelAt(wt_, ft_, ct_.data(), nullptr);
        accept(ap, ad);
        for (int j = 0; j < m_; ++j) lam_[j] += ap * sol_[n_ + j];
        modelAt(w_, f_, c_.data(), grad_.data());
        ++qp_iterations;
        if (o_.print_level >= 1) {
          const Errors em = errors(0.0);
          std::printf(
              "  rti %d.%d: mu %.2e alpha %.2e/%.2e model inf_pr %.2e inf_du %.2e "
              "compl %.2e\n",
              lin, it, mu_, ap, ad, em.primal_unscaled, em.dual_unscaled, em.compl_unscaled);
        }
      }
    }
    // Restore the dynamics and the initial state: chord steps with the last
    // linearisation's E_k, controls held.
    if (!evalC(w_.data(), c_.data())) throwEval(nlpError("the constraints"));
    for (int sweep = 0; sweep < o_.rti_projection_sweeps; ++sweep) {
      double worst = 0.0;
      for (int j = 0; j < m_; ++j) {
        const RowKind kind = layout_.rowKind(j);
        if (kind == RowKind::Path) continue;
        resid_[j] = -(c_[j] - target_[j]);
        worst = std::max(worst, std::abs(resid_[j]) / row_scale_[j]);
      }
      if (worst <= o_.rti_dynamics_tol) break;
      kkt_.stateCorrection(resid_.data(), dw_work_.data());
      if (o_.print_level >= 1) {
        double step = 0.0;
        for (double v : dw_work_) step = std::max(step, std::abs(v));
        std::printf("  rti projection %d: dynamics %.2e, state step %.2e\n", sweep, worst, step);
      }
      for (int i = 0; i < n_; ++i) w_[i] += dw_work_[i];
      if (!evalC(w_.data(), c_.data())) throwEval(nlpError("the constraints"));
    }
    if (!evalF(w_.data(), f_)) throwEval(nlpError("the objective"));
    result.status = SolveStatus::RealTimeIteration;
    double dyn = 0.0;
    for (int j = 0; j < m_; ++j)
      if (layout_.rowKind(j) != RowKind::Path)
        dyn = std::max(dyn, std::abs(c_[j] - target_[j]) / row_scale_[j]);
    if (dyn > std::max(o_.rti_dynamics_tol, o_.constr_viol_tol)) {
      result.status = SolveStatus::Failed;
      result.message =
          "riccati_ipm: the real-time iteration's plan misses the dynamics or "
          "the initial state by " +
          std::to_string(dyn) + " after the forward simulation";
    }
    if (stop.load(std::memory_order_relaxed)) {
      result.status = SolveStatus::Interrupted;
      result.message = "riccati_ipm: interrupted";
    }
  } catch (const Failure& f) {
    result.status = f.status;
    result.message = f.message;
  }
  result.iterations = qp_iterations;
  fillResult(result, true);
  if (result.status == SolveStatus::RealTimeIteration && !result.softened_rows.empty())
    result.message = std::to_string(result.softened_rows.size()) +
                     " path row(s) violated; the largest, " +
                     nlp_.constraintName(result.softened_rows.front().row) + ", by " +
                     std::to_string(result.softened_rows.front().violation);
  result.eval_time_s = eval_s_;
  result.linear_solver_time_s = linear_s_;
  result.factorization_time_s = factor_s_;
  result.factorizations = stats.factorizations;
  result.linearizations = linearizations;
  result.qp_iterations = qp_iterations;
  result.solve_time_s = seconds(t_start);
  return result;
}

// ---- the public wrapper ------------------------------------------------------------------

InteriorPoint::InteriorPoint() = default;
InteriorPoint::~InteriorPoint() = default;

SolveResult InteriorPoint::solve(SparseNlp& nlp, const PrimalDual* start, const IpmOptions& options,
                                 const std::atomic<bool>& stop) {
  stats_ = {};
  SolveResult r;
  const NlpStructure& s = nlp.structure();
  if (start) {
    const size_t n = static_cast<size_t>(s.num_variables),
                 m = static_cast<size_t>(s.num_constraints);
    if (start->x.size() != n || (start->hasMultipliers() && start->lambda.size() != m) ||
        (!start->z_lower.empty() && start->z_lower.size() != n) ||
        (!start->z_upper.empty() && start->z_upper.size() != n)) {
      r.status = SolveStatus::Failed;
      r.message = "riccati_ipm: the warm start has the wrong size (expected " + std::to_string(n) +
                  " variables and " + std::to_string(m) + " multipliers)";
      return r;
    }
  }
  try {
    if (!run_ || !run_->matches(nlp)) {
      run_.reset();
      run_ = std::make_unique<Run>(nlp);
    }
  } catch (const Error& e) {
    r.status = SolveStatus::Failed;
    r.message = e.what();
    return r;
  }
  nlp.setEvaluationThreads(options.threads);
  r = run_->solve(start, options, stop, stats_);
  r.linear_solver_flops = stats_.factor_flops;
  return r;
}

}  // namespace ocelot::riccati
