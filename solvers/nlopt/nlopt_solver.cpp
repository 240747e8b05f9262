// The `nlopt` solver plugin: NLopt 2.7's SLSQP, or its augmented Lagrangian
// around a local gradient optimizer, over a SparseNlp.
//
// NLopt's vector constraints take a DENSE m x n gradient, so this backend is for
// small problems: capabilities() declares max_variables (2000 by default) and
// the core refuses a larger NLP before solving; solve() refuses it too.
//
// Rows g_l <= g(x) <= g_u become NLopt constraints:
//   g_l == g_u           ->  equality      g(x) - g_l  = 0
//   finite g_u           ->  inequality    g(x) - g_u <= 0
//   finite g_l (< g_u)   ->  inequality    g_l - g(x) <= 0
// so a two-sided row gives two inequalities, and a free row none.
//
// NLopt reports no multipliers (warm starts use the primal point only) and never
// needs the Hessian. `iterations` in the result counts objective evaluations.
// NLopt cannot detect infeasibility: a point that violates the constraints by
// more than `constraint_tolerance` at the end is reported as Infeasible.
#include <nlopt.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstring>
#include <exception>
#include <memory>
#include <string>
#include <vector>

#include "common/example_config.hpp"
#include "common/solver_support.hpp"
#include "ocelot/error.hpp"
#include "ocelot/params.hpp"
#include "ocelot/plugin.hpp"

namespace ocelot {
namespace {

struct OptDeleter {
  void operator()(nlopt_opt opt) const { nlopt_destroy(opt); }
};
using OptPtr = std::unique_ptr<std::remove_pointer_t<nlopt_opt>, OptDeleter>;

nlopt_algorithm algorithmFromName(const std::string& name) {
  if (name == "slsqp") return NLOPT_LD_SLSQP;
  if (name == "auglag") return NLOPT_AUGLAG;
  if (name == "lbfgs") return NLOPT_LD_LBFGS;
  if (name == "mma") return NLOPT_LD_MMA;
  return NLOPT_LD_SLSQP;
}

class NloptSolver final : public NlpSolver {
 public:
  explicit NloptSolver(const Params& p)
      : algorithm_(p.getString("algorithm")),
        local_algorithm_(p.getString("local_algorithm")),
        xtol_rel_(p.getDouble("xtol_rel")),
        ftol_rel_(p.getDouble("ftol_rel")),
        constraint_tol_(p.getDouble("constraint_tolerance")),
        max_evaluations_(p.getInt("max_evaluations")),
        max_time_(p.getDouble("max_time")),
        max_variables_(p.getInt("max_variables")) {}

  SolverCapabilities capabilities() const override {
    SolverCapabilities c;
    c.uses_exact_hessian = false;
    c.warm_start_multipliers = false;
    c.max_variables = max_variables_;
    return c;
  }

  SolveResult solve(SparseNlp& nlp, const PrimalDual* start) override {
    stop_.clear();
    const auto t0 = std::chrono::steady_clock::now();
    SolveResult result;
    result.message = prepare(nlp, start);
    if (!result.message.empty()) {
      result.status = SolveStatus::Failed;
      return result;
    }
    OptPtr opt = createOptimizer();
    std::vector<double>& x = result.solution.x;
    x.resize(n_);
    if (start && !start->x.empty())
      std::copy(start->x.begin(), start->x.end(), x.begin());
    else
      nlp.initialGuess(x.data());
    for (size_t i = 0; i < n_; ++i) x[i] = std::min(std::max(x[i], x_lower_[i]), x_upper_[i]);

    double f = 0.0;
    const nlopt_result code = nlopt_optimize(opt.get(), x.data(), &f);
    opt_ = nullptr;
    result.objective = f;
    result.iterations = evaluations_;
    classify(code, opt.get(), result);
    result.eval_time_s = guard_.timeSeconds();
    result.solve_time_s = solvers::secondsSince(t0);
    nlp_ = nullptr;
    return result;
  }

  // Only sets a flag: the callbacks (in the solving thread) then call
  // nlopt_force_stop, which also stops AUGLAG's subsidiary optimizer.
  void requestStop() override { stop_.request(); }

 private:
  // Sizes every buffer and maps rows to NLopt constraints. Empty on success,
  // else the reason the problem cannot be solved.
  std::string prepare(SparseNlp& nlp, const PrimalDual* start) {
    const NlpStructure& s = nlp.structure();
    n_ = static_cast<size_t>(s.num_variables);
    m_ = static_cast<size_t>(s.num_constraints);
    if (max_variables_ >= 0 && s.num_variables > max_variables_)
      return "nlopt: " + std::to_string(n_) +
             " variables exceed max_variables = " + std::to_string(max_variables_) +
             ": NLopt's constraint callback needs a dense m x n Jacobian (" + std::to_string(m_) +
             " x " + std::to_string(n_) + " here); use the ipopt solver";
    if (s.jac_rows.size() != s.jac_cols.size())
      return "nlopt: the NLP's Jacobian pattern has rows and columns of different lengths";
    if (start && !start->x.empty() && start->x.size() != n_)
      return "nlopt: warm start x has " + std::to_string(start->x.size()) + " entries, expected " +
             std::to_string(n_);
    nlp_ = &nlp;
    x_lower_.resize(n_);
    x_upper_.resize(n_);
    g_lower_.resize(m_);
    g_upper_.resize(m_);
    nlp.bounds(x_lower_.data(), x_upper_.data(), g_lower_.data(), g_upper_.data());
    for (size_t i = 0; i < n_; ++i)
      if (x_lower_[i] > x_upper_[i])
        return "nlopt: bounds of " + nlp.variableName(static_cast<int>(i)) + " are inverted";

    eq_index_.assign(m_, -1);
    upper_index_.assign(m_, -1);
    lower_index_.assign(m_, -1);
    eq_rows_.clear();
    ineq_rows_.clear();
    ineq_sign_.clear();
    for (size_t j = 0; j < m_; ++j) {
      const double lo = g_lower_[j], up = g_upper_[j];
      const int row = static_cast<int>(j);
      if (lo > up) return "nlopt: bounds of " + nlp.constraintName(row) + " are inverted";
      if (lo == up) {
        if (!std::isfinite(lo)) return "nlopt: " + nlp.constraintName(row) + " equals infinity";
        eq_index_[j] = static_cast<int>(eq_rows_.size());
        eq_rows_.push_back(row);
        continue;
      }
      if (std::isfinite(up)) {
        upper_index_[j] = static_cast<int>(ineq_rows_.size());
        ineq_rows_.push_back(row);
        ineq_sign_.push_back(1.0);
      }
      if (std::isfinite(lo)) {
        lower_index_[j] = static_cast<int>(ineq_rows_.size());
        ineq_rows_.push_back(row);
        ineq_sign_.push_back(-1.0);
      }
    }
    tolerances_.assign(std::max(eq_rows_.size(), ineq_rows_.size()), constraint_tol_);
    g_.resize(m_);
    jac_values_.resize(s.jac_rows.size());
    cached_x_.assign(n_, std::nan(""));
    g_valid_ = jac_valid_ = false;
    evaluations_ = 0;
    guard_.reset();
    bad_iterate_ = false;
    return "";
  }

  OptPtr createOptimizer() {
    const unsigned n = static_cast<unsigned>(n_);
    OptPtr opt(nlopt_create(algorithmFromName(algorithm_), n));
    if (algorithm_ == "auglag") {
      OptPtr local(nlopt_create(algorithmFromName(local_algorithm_), n));
      setStopping(local.get());
      nlopt_set_local_optimizer(opt.get(), local.get());  // copies `local`
    }
    setStopping(opt.get());
    nlopt_set_min_objective(opt.get(), &NloptSolver::objectiveCallback, this);
    nlopt_set_lower_bounds(opt.get(), x_lower_.data());
    nlopt_set_upper_bounds(opt.get(), x_upper_.data());
    if (!eq_rows_.empty())
      nlopt_add_equality_mconstraint(opt.get(), static_cast<unsigned>(eq_rows_.size()),
                                     &NloptSolver::equalityCallback, this, tolerances_.data());
    if (!ineq_rows_.empty())
      nlopt_add_inequality_mconstraint(opt.get(), static_cast<unsigned>(ineq_rows_.size()),
                                       &NloptSolver::inequalityCallback, this, tolerances_.data());
    opt_ = opt.get();
    return opt;
  }

  void setStopping(nlopt_opt opt) const {
    nlopt_set_xtol_rel(opt, xtol_rel_);
    nlopt_set_ftol_rel(opt, ftol_rel_);
    nlopt_set_maxeval(opt, max_evaluations_);
    if (max_time_ > 0.0) nlopt_set_maxtime(opt, max_time_);
  }

  // ---- callbacks (no allocation) ------------------------------------------------------

  static double objectiveCallback(unsigned, const double* x, double* grad, void* data) {
    return static_cast<NloptSolver*>(data)->evalObjective(x, grad);
  }
  static void equalityCallback(unsigned, double* result, unsigned, const double* x, double* grad,
                               void* data) {
    static_cast<NloptSolver*>(data)->evalConstraints(true, result, x, grad);
  }
  static void inequalityCallback(unsigned, double* result, unsigned, const double* x, double* grad,
                                 void* data) {
    static_cast<NloptSolver*>(data)->evalConstraints(false, result, x, grad);
  }

  // False (and stops NLopt) when a stop was requested, an evaluation failed or
  // NLopt proposed a non-finite point (e.g. AUGLAG's penalty diverging).
  bool keepGoing(const double* x) {
    if (!bad_iterate_ && !std::all_of(x, x + n_, [](double v) { return std::isfinite(v); }))
      bad_iterate_ = true;
    if (stop_.requested() || evalFailed() || bad_iterate_) {
      nlopt_force_stop(opt_);
      return false;
    }
    return true;
  }

  bool evalFailed() const { return guard_.failures() > 0; }

  double evalObjective(const double* x, double* grad) {
    if (!keepGoing(x)) return HUGE_VAL;
    ++evaluations_;
    double f = 0.0;
    if (!guard_(*nlp_,
                [&] { return nlp_->objective(x, f) && (!grad || nlp_->gradient(x, grad)); })) {
      keepGoing(x);
      return HUGE_VAL;
    }
    return f;
  }

  // Evaluates g (and the Jacobian values when needed) once per point; the
  // equality and inequality callbacks both read this cache.
  bool updateCache(const double* x, bool need_jacobian) {
    if (std::memcmp(x, cached_x_.data(), n_ * sizeof(double)) != 0) {
      std::copy_n(x, n_, cached_x_.data());
      g_valid_ = jac_valid_ = false;
    }
    if (!g_valid_) g_valid_ = guard_(*nlp_, [&] { return nlp_->constraints(x, g_.data()); });
    if (!g_valid_) return false;
    if (need_jacobian && !jac_valid_)
      jac_valid_ = guard_(*nlp_, [&] { return nlp_->jacobian(x, jac_values_.data()); });
    return !need_jacobian || jac_valid_;
  }

  void evalConstraints(bool equality, double* result, const double* x, double* grad) {
    const std::vector<int>& rows = equality ? eq_rows_ : ineq_rows_;
    const size_t count = rows.size();
    if (!keepGoing(x) || !updateCache(x, grad != nullptr)) {
      std::fill_n(result, count, 0.0);
      if (grad) std::fill_n(grad, count * n_, 0.0);
      keepGoing(x);
      return;
    }
    for (size_t k = 0; k < count; ++k) {
      const int j = rows[k];
      result[k] = equality
                      ? g_[j] - g_lower_[j]
                      : ineq_sign_[k] * (g_[j] - (ineq_sign_[k] > 0 ? g_upper_[j] : g_lower_[j]));
    }
    if (!grad) return;
    // Scatter the coordinate-format Jacobian into NLopt's dense row-major
    // count x n buffer (duplicate entries add up).
    std::fill_n(grad, count * n_, 0.0);
    const NlpStructure& s = nlp_->structure();
    for (size_t k = 0; k < jac_values_.size(); ++k) {
      const int j = s.jac_rows[k];
      const size_t col = static_cast<size_t>(s.jac_cols[k]);
      const double v = jac_values_[k];
      if (equality) {
        if (eq_index_[j] >= 0) grad[static_cast<size_t>(eq_index_[j]) * n_ + col] += v;
      } else {
        if (upper_index_[j] >= 0) grad[static_cast<size_t>(upper_index_[j]) * n_ + col] += v;
        if (lower_index_[j] >= 0) grad[static_cast<size_t>(lower_index_[j]) * n_ + col] -= v;
      }
    }
  }

  // ---- result ---------------------------------------------------------------------------

  // Largest violation of the constraint rows at x (bounds hold: NLopt keeps x
  // inside them). Sets `where` to the row's name.
  double maxViolation(const double* x, std::string& where) {
    if (!std::all_of(x, x + n_, [](double v) { return std::isfinite(v); })) {
      where = "the final point, which is not finite,";
      return HUGE_VAL;
    }
    if (m_ == 0) return 0.0;
    if (!updateCache(x, false)) return HUGE_VAL;
    double worst = 0.0;
    size_t worst_row = 0;
    for (size_t j = 0; j < m_; ++j) {
      const double v = std::max({g_lower_[j] - g_[j], g_[j] - g_upper_[j], 0.0});
      if (v > worst) {
        worst = v;
        worst_row = j;
      }
    }
    if (worst > 0.0) where = nlp_->constraintName(static_cast<int>(worst_row));
    return worst;
  }

  void classify(nlopt_result code, nlopt_opt opt, SolveResult& result) {
    const std::string name =
        algorithm_ == "auglag" ? "NLopt AUGLAG/" + local_algorithm_ : std::string("NLopt SLSQP");
    std::string text = name + ": " + nlopt_result_to_string(code);
    if (const char* err = nlopt_get_errmsg(opt)) text += std::string(" (") + err + ")";
    text += ", " + std::to_string(evaluations_) + " objective evaluations";
    if (evalFailed()) {
      result.status = SolveStatus::EvaluationError;
      result.message = text + "; NLP evaluation failed: " + guard_.lastError();
      return;
    }
    // A stop request makes some local optimizers (LBFGS inside AUGLAG) report
    // FAILURE rather than FORCED_STOP: any request during the solve counts.
    if (stop_.requested()) {
      result.status = SolveStatus::Interrupted;
      result.message = text + "; stopped on request (requestStop)";
      return;
    }
    if (bad_iterate_) {
      // Keep the best point NLopt returned; the feasibility check below decides.
      code = NLOPT_FAILURE;
      text += "; NLopt proposed a non-finite point and was stopped";
    } else if (code == NLOPT_FORCED_STOP) {
      result.status = SolveStatus::Failed;
      result.message = text;
      return;
    }
    std::string where;
    const double violation = maxViolation(result.solution.x.data(), where);
    if (evalFailed()) {
      result.status = SolveStatus::EvaluationError;
      result.message = text + "; NLP evaluation failed at the final point: " + guard_.lastError();
      return;
    }
    const bool feasible = violation <= constraint_tol_;
    if (!feasible)
      text += "; final point violates " + where + " by " + solvers::formatNumber(violation) +
              " (constraint_tolerance " + solvers::formatNumber(constraint_tol_) + ")";
    switch (code) {
      case NLOPT_SUCCESS:
      case NLOPT_STOPVAL_REACHED:
      case NLOPT_FTOL_REACHED:
      case NLOPT_XTOL_REACHED:
        result.status = feasible ? SolveStatus::Success : SolveStatus::Infeasible;
        break;
      case NLOPT_ROUNDOFF_LIMITED:
        result.status = feasible ? SolveStatus::Acceptable : SolveStatus::Infeasible;
        break;
      case NLOPT_MAXEVAL_REACHED:
      case NLOPT_MAXTIME_REACHED:
        result.status = SolveStatus::MaxIterations;
        break;
      case NLOPT_FAILURE:
        result.status = feasible ? SolveStatus::Failed : SolveStatus::Infeasible;
        break;
      default:
        result.status = SolveStatus::Failed;
        break;
    }
    if (result.status == SolveStatus::Infeasible)
      text += "; NLopt cannot prove infeasibility: the problem may be locally infeasible";
    result.message = text;
  }

  // Settings.
  std::string algorithm_;
  std::string local_algorithm_;
  double xtol_rel_, ftol_rel_, constraint_tol_;
  int max_evaluations_;
  double max_time_;
  int max_variables_;

  // Per-solve state, sized in prepare().
  SparseNlp* nlp_ = nullptr;
  nlopt_opt opt_ = nullptr;
  size_t n_ = 0, m_ = 0;
  std::vector<double> x_lower_, x_upper_, g_lower_, g_upper_;
  std::vector<int> eq_rows_, ineq_rows_;                   // NLopt constraint -> NLP row
  std::vector<double> ineq_sign_;                          // +1: g - g_u <= 0, -1: g_l - g <= 0
  std::vector<int> eq_index_, upper_index_, lower_index_;  // NLP row -> NLopt constraint
  std::vector<double> tolerances_;
  std::vector<double> g_, jac_values_, cached_x_;
  bool g_valid_ = false, jac_valid_ = false;
  int evaluations_ = 0;
  solvers::GuardedEvaluation guard_;
  bool bad_iterate_ = false;
  solvers::StopFlag stop_;
};

Schema nloptSchema() {
  Schema s;
  s.withDefault("algorithm", ParamType::String, "slsqp",
                "'slsqp' (sequential quadratic programming, dense BFGS) or 'auglag' (augmented "
                "Lagrangian around `local_algorithm`)")
      .choices({"slsqp", "auglag"});
  s.withDefault("local_algorithm", ParamType::String, "lbfgs",
                "Bound-constrained gradient optimizer inside auglag: lbfgs, slsqp or mma")
      .choices({"lbfgs", "slsqp", "mma"});
  s.withDefault("xtol_rel", ParamType::Double, "1e-8", "Relative step tolerance on x")
      .nonNegative();
  s.withDefault("ftol_rel", ParamType::Double, "1e-10", "Relative tolerance on the objective")
      .nonNegative();
  s.withDefault("constraint_tolerance", ParamType::Double, "1e-6",
                "Allowed violation of each constraint row (absolute, in the row's unit); a final "
                "point violating a row by more is reported as Infeasible")
      .positive();
  s.withDefault("max_evaluations", ParamType::Int, "10000",
                "Limit on objective evaluations (reported as `iterations`)")
      .positive();
  s.withDefault("max_time", ParamType::Double, "0", "Wall-time limit in seconds; 0: none")
      .nonNegative();
  s.withDefault("max_variables", ParamType::Int, "2000",
                "Largest NLP accepted: the constraint gradient is a dense m x n matrix")
      .positive();
  return s;
}

}  // namespace
}  // namespace ocelot

OCELOT_PLUGIN(registrar) {
  ocelot::solvers::addSolverClass<ocelot::NloptSolver>(
      registrar, "nlopt",
      "NLopt 2.7 SLSQP or augmented Lagrangian for SMALL NLPs: dense m x n constraint Jacobian "
      "(max_variables 2000), no Hessian, primal-only warm start",
      ocelot::nloptSchema(), ocelot::solvers::exampleConfig("{plugin: nlopt, algorithm: slsqp}"));
}
