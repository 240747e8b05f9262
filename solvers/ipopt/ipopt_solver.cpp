// The `ipopt` solver plugin: Debian's Ipopt 3.11 (MUMPS) behind an Ipopt::TNLP
// that forwards to a SparseNlp.
//
// - Every Ipopt option can be given under `options`; each value is converted to
//   the type Ipopt registered for that option and checked against its range or
//   its valid strings when the solver is built, so a typo fails at config time
//   with "did you mean ...", never in the middle of a run.
// - The adapter forwards Ipopt's arrays straight to the SparseNlp (Ipopt's Index
//   is int and Number is double, as in SparseNlp), so the iteration loop does
//   not allocate; the only buffers (result vectors, error text) are sized before
//   Ipopt starts.
// - Multipliers follow Ipopt's convention: grad f + J^T lambda - z_L + z_U = 0,
//   with z_L, z_U >= 0.
#include <dlfcn.h>
#include <malloc.h>

#include <IpIpoptApplication.hpp>
#include <IpIpoptCalculatedQuantities.hpp>
#include <IpIpoptData.hpp>
#include <IpOrigIpoptNLP.hpp>
#include <IpRegOptions.hpp>
#include <IpTNLP.hpp>
#include <IpTNLPAdapter.hpp>
#include <IpTimingStatistics.hpp>
#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <limits>
#include <numeric>
#include <string>
#include <utility>
#include <vector>

#include "common/example_config.hpp"
#include "common/solver_support.hpp"
#include "mumps_analysis_reuse.hpp"
#include "ocelot/error.hpp"
#include "ocelot/params.hpp"
#include "ocelot/plugin.hpp"

namespace ocelot {
namespace {

using Ipopt::Index;
using Ipopt::Number;

// ---- option handling ----------------------------------------------------------

std::string describeOption(const Ipopt::RegisteredOption& opt) {
  switch (opt.Type()) {
    case Ipopt::OT_Integer: {
      std::string d = "an integer";
      if (opt.HasLower()) d += " >= " + std::to_string(opt.LowerInteger());
      if (opt.HasUpper())
        d += (opt.HasLower() ? " and <= " : " <= ") + std::to_string(opt.UpperInteger());
      return d;
    }
    case Ipopt::OT_Number: {
      std::string d = "a number";
      if (opt.HasLower())
        d += (opt.LowerStrict() ? " > " : " >= ") + solvers::formatNumber(opt.LowerNumber());
      if (opt.HasUpper())
        d += std::string(opt.HasLower() ? " and" : "") + (opt.UpperStrict() ? " < " : " <= ") +
             solvers::formatNumber(opt.UpperNumber());
      return d;
    }
    case Ipopt::OT_String: {
      std::string d;
      for (const auto& entry : opt.GetValidStrings()) {
        if (entry.value_ == "*") return "any string";
        d += (d.empty() ? "" : ", ") + entry.value_;
      }
      return "one of: " + d;
    }
    default:
      return "of unknown type";
  }
}

bool parseInteger(const std::string& text, Index& value) {
  errno = 0;
  char* end = nullptr;
  const long v = std::strtol(text.c_str(), &end, 10);
  if (text.empty() || *end != '\0' || errno == ERANGE || v < std::numeric_limits<Index>::min() ||
      v > std::numeric_limits<Index>::max())
    return false;
  value = static_cast<Index>(v);
  return true;
}

bool parseNumber(const std::string& text, Number& value) {
  std::string t = text;
  // YAML spellings of infinity.
  if (t == ".inf" || t == "+.inf" || t == ".Inf" || t == "+.Inf") t = "inf";
  if (t == "-.inf" || t == "-.Inf") t = "-inf";
  errno = 0;
  char* end = nullptr;
  value = std::strtod(t.c_str(), &end);
  return !t.empty() && *end == '\0' && errno != ERANGE && !std::isnan(value);
}

std::vector<std::string> registeredOptionNames(const Ipopt::RegisteredOptions& reg) {
  std::vector<std::string> names;
  for (const auto& entry : reg.RegisteredOptionsList()) names.push_back(entry.first);
  return names;
}

// Ipopt 3.14's wall-clock limit, which 3.11 lacks: the plugin enforces it.
constexpr const char* kWallTimeOption = "max_wall_time";

// Sets every entry of the `options` map on the application, typed as Ipopt
// registered it; `max_wall_time` goes to `max_wall_time_s` instead. Throws
// ConfigError naming the key.
void applyOptions(Ipopt::IpoptApplication& app, const Params& params, const std::string& key,
                  const YAML::Node& options, double& max_wall_time_s) {
  if (!options || options.IsNull()) return;
  if (!options.IsMap())
    params.fail(key,
                "expected a mapping from Ipopt option names to values, e.g. "
                "{max_iter: 200, tol: 1e-6, mu_strategy: adaptive}");
  // Errors point at the `options` key: Params keeps no locations for nested keys.
  Ipopt::SmartPtr<Ipopt::RegisteredOptions> reg = app.RegOptions();
  for (const auto& item : options) {
    const std::string name = item.first.as<std::string>();
    if (name == kWallTimeOption) {
      double v = 0.0;
      if (!item.second.IsScalar() || !parseNumber(item.second.Scalar(), v) || !(v > 0.0))
        params.fail(key, std::string(kWallTimeOption) +
                             " takes a number of seconds above 0 (.inf for no limit), got '" +
                             (item.second.IsScalar() ? item.second.Scalar() : "a list") + "'");
      max_wall_time_s = v;
      continue;
    }
    const Ipopt::SmartPtr<const Ipopt::RegisteredOption> opt = reg->GetOption(name);
    if (Ipopt::IsNull(opt)) {
      const std::string close = closestMatch(name, registeredOptionNames(*reg));
      params.fail(key, "unknown Ipopt option '" + name + "'" +
                           (close.empty() ? "" : "; did you mean '" + close + "'?") +
                           " (Ipopt 3.11 registers " +
                           std::to_string(reg->RegisteredOptionsList().size()) + " options)");
    }
    if (!item.second.IsScalar())
      params.fail(key, "Ipopt option '" + name + "' takes " + describeOption(*opt) +
                           ", not a list or mapping");
    const std::string text = item.second.Scalar();
    const auto wrong = [&]() {
      params.fail(key, "Ipopt option '" + name + "' takes " + describeOption(*opt) + ", got '" +
                           text + "'");
    };
    bool ok = false;
    switch (opt->Type()) {
      case Ipopt::OT_Integer: {
        Index v = 0;
        if (!parseInteger(text, v) || !opt->IsValidIntegerSetting(v)) wrong();
        ok = app.Options()->SetIntegerValue(name, v);
        break;
      }
      case Ipopt::OT_Number: {
        Number v = 0.0;
        if (!parseNumber(text, v) || !opt->IsValidNumberSetting(v)) wrong();
        ok = app.Options()->SetNumericValue(name, v);
        break;
      }
      case Ipopt::OT_String:
        if (!opt->IsValidStringSetting(text)) wrong();
        ok = app.Options()->SetStringValue(name, text);
        break;
      default:
        break;
    }
    if (!ok) params.fail(key, "Ipopt refused option '" + name + "' = '" + text + "'");
  }
}

// Debian's Ipopt 3.11 is built with MUMPS only; HSL (ma27, ma57, ma77, ma86,
// ma97, mc19) and Pardiso are loaded at run time from libhsl.so / libpardiso.so
// when present. Without them Ipopt fails every solve, and for ma97 (seen here)
// aborts the process, so refuse such a setting when the solver is built.
void checkRuntimeLibraries(Ipopt::IpoptApplication& app, const Params& params) {
  const auto loadable = [](const char* library, std::string& error) {
    void* handle = dlopen(library, RTLD_LAZY | RTLD_LOCAL);
    if (handle) {
      dlclose(handle);
      return true;
    }
    const char* e = dlerror();
    error = e ? e : "unknown error";
    return false;
  };
  const auto check = [&](const char* option, const std::vector<std::string>& builtin) {
    std::string value;
    app.Options()->GetStringValue(option, value, "");
    if (value.empty() || std::find(builtin.begin(), builtin.end(), value) != builtin.end()) return;
    const char* library = value == "pardiso" ? "libpardiso.so" : "libhsl.so";
    std::string error;
    if ((value == "pardiso" || value.rfind("ma", 0) == 0 || value == "mc19") &&
        loadable(library, error))
      return;
    params.fail("options", std::string(option) + " '" + value +
                               "' is not available: this Ipopt 3.11 build has only MUMPS" +
                               (error.empty() ? std::string()
                                              : " and " + std::string(library) +
                                                    " cannot be loaded (" + error + ")") +
                               "; use " + option + ": " + builtin.front());
  };
  check("linear_solver", {"mumps"});
  check("linear_system_scaling", {"none", "slack-based"});
}

void applyOptions(Ipopt::IpoptApplication& app, const Params& params, const std::string& key,
                  double& max_wall_time_s) {
  applyOptions(app, params, key, params.node(key), max_wall_time_s);
}

bool userSetOption(const Params& params, const std::string& name) {
  const YAML::Node options = params.node("options");
  return options && options.IsMap() && options[name];
}

// ---- the TNLP -----------------------------------------------------------------------

class NlpAdapter final : public Ipopt::TNLP {
 public:
  // Called before each solve, outside Ipopt's loop: binds the NLP and the
  // result whose vectors were sized by the caller.
  // `carry_decrease` > 0 turns on the carried Hessian regularization (see
  // carryRegularization).
  void bind(SparseNlp& nlp, const PrimalDual* start, bool warm_duals, bool exact_hessian,
            double carry_decrease, const solvers::StopFlag& stop, SolveResult& result) {
    carry_decrease_ = exact_hessian ? carry_decrease : 0.0;
    carried_ = 0.0;
    if (carry_decrease_ > 0.0) locateDiagonal(nlp.structure());
    nlp_ = &nlp;
    start_ = start;
    warm_duals_ = warm_duals;
    exact_hessian_ = exact_hessian;
    stop_ = &stop;
    result_ = &result;
    iterations_ = 0;
    finalized_ = false;
    guard_.reset();
  }

  bool get_nlp_info(Index& n, Index& m, Index& nnz_jac_g, Index& nnz_h_lag,
                    IndexStyleEnum& index_style) override {
    const NlpStructure& s = nlp_->structure();
    n = s.num_variables;
    m = s.num_constraints;
    nnz_jac_g = static_cast<Index>(s.jac_rows.size());
    nnz_h_lag = exact_hessian_ ? static_cast<Index>(s.hess_rows.size() + appendedDiagonal()) : 0;
    index_style = C_STYLE;
    return true;
  }

  bool get_bounds_info(Index, Number* x_l, Number* x_u, Index, Number* g_l, Number* g_u) override {
    return guard_(*nlp_, [&] {
      nlp_->bounds(x_l, x_u, g_l, g_u);
      return true;
    });
  }

  bool get_starting_point(Index n, bool init_x, Number* x, bool init_z, Number* z_L, Number* z_U,
                          Index m, bool init_lambda, Number* lambda) override {
    if (init_x) {
      if (start_ && !start_->x.empty()) {
        std::copy_n(start_->x.data(), n, x);
      } else if (!guard_(*nlp_, [&] {
                   nlp_->initialGuess(x);
                   return true;
                 })) {
        return false;
      }
    }
    if (init_z) {
      if (!warm_duals_) return false;
      copyOrZero(start_->z_lower, n, z_L);
      copyOrZero(start_->z_upper, n, z_U);
    }
    if (init_lambda) {
      if (!warm_duals_) return false;
      copyOrZero(start_->lambda, m, lambda);
    }
    return true;
  }

  bool eval_f(Index, const Number* x, bool, Number& obj_value) override {
    return guard_(*nlp_, [&] { return nlp_->objective(x, obj_value); });
  }
  bool eval_grad_f(Index, const Number* x, bool, Number* grad_f) override {
    return guard_(*nlp_, [&] { return nlp_->gradient(x, grad_f); });
  }
  bool eval_g(Index, const Number* x, bool, Index, Number* g) override {
    return guard_(*nlp_, [&] { return nlp_->constraints(x, g); });
  }
  bool eval_jac_g(Index, const Number* x, bool, Index, Index, Index* iRow, Index* jCol,
                  Number* values) override {
    if (!values) {
      const NlpStructure& s = nlp_->structure();
      std::copy(s.jac_rows.begin(), s.jac_rows.end(), iRow);
      std::copy(s.jac_cols.begin(), s.jac_cols.end(), jCol);
      return true;
    }
    return guard_(*nlp_, [&] { return nlp_->jacobian(x, values); });
  }
  bool eval_h(Index, const Number* x, bool, Number obj_factor, Index, const Number* lambda, bool,
              Index, Index* iRow, Index* jCol, Number* values) override {
    if (!exact_hessian_) return false;  // never asked for with a limited-memory Hessian
    if (!values) {
      const NlpStructure& s = nlp_->structure();
      std::copy(s.hess_rows.begin(), s.hess_rows.end(), iRow);
      std::copy(s.hess_cols.begin(), s.hess_cols.end(), jCol);
      const size_t nnz = s.hess_rows.size();
      for (size_t k = 0; k < appendedDiagonal(); ++k)
        iRow[nnz + k] = jCol[nnz + k] = appended_diagonal_[k];
      return true;
    }
    if (!guard_(*nlp_, [&] { return nlp_->hessian(x, obj_factor, lambda, values); })) return false;
    std::fill_n(values + nlp_->structure().hess_rows.size(), appendedDiagonal(), 0.0);
    // Restoration evaluates the Hessian with obj_factor 0 and has its own
    // regularization: leave its matrix alone.
    if (carried_ > 0.0 && obj_factor != 0.0)
      for (const Index k : diagonal_entry_) values[k] += carried_;
    return true;
  }

  void finalize_solution(Ipopt::SolverReturn, Index n, const Number* x, const Number* z_L,
                         const Number* z_U, Index m, const Number*, const Number* lambda,
                         Number obj_value, const Ipopt::IpoptData*,
                         Ipopt::IpoptCalculatedQuantities*) override {
    PrimalDual& s = result_->solution;
    std::copy_n(x, n, s.x.data());
    std::copy_n(z_L, n, s.z_lower.data());
    std::copy_n(z_U, n, s.z_upper.data());
    std::copy_n(lambda, m, s.lambda.data());
    result_->objective = obj_value;
    finalized_ = true;
  }

  bool intermediate_callback(Ipopt::AlgorithmMode mode, Index iter, Number, Number, Number, Number,
                             Number, Number, Number, Number, Index, const Ipopt::IpoptData* ip_data,
                             Ipopt::IpoptCalculatedQuantities* ip_cq) override {
    iterations_ = iter;
    if (carry_decrease_ > 0.0 && mode == Ipopt::RegularMode && ip_data)
      carryRegularization(ip_data->info_regu_x());
    // Not inf_pr: Ipopt 3.11 passes the scaled violation of its slack
    // formulation, which counts a slack pushed off its bound as infeasible
    // (1e-2 at a feasible start) while the NLP's own constraints hold.
    if (mode == Ipopt::RegularMode && ip_data && ip_cq) {
      keepIfFeasible(*ip_data, *ip_cq);
      if (report_multipliers_ > 0) reportMultipliers(iter, *ip_data, *ip_cq);
    }
    if (std::chrono::steady_clock::now() > deadline_) timed_out_ = true;
    return !(guard_.threw() || stop_->requested() || timed_out_);
  }

  // Print the `rows` largest multipliers after every iteration (0: off).
  void setMultiplierReport(int rows) { report_multipliers_ = rows; }
  // Ipopt's feasibility tolerance for this solve (constr_viol_tol).
  void setFeasibilityTolerance(double tol) { feasibility_tol_ = tol; }
  // Stops the solve after the first iteration that ends `seconds` after `start`.
  void setWallTimeLimit(std::chrono::steady_clock::time_point start, double seconds) {
    wall_time_limit_s_ = seconds;
    deadline_ = std::isfinite(seconds)
                    ? start + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                  std::chrono::duration<double>(seconds))
                    : std::chrono::steady_clock::time_point::max();
    timed_out_ = false;
  }
  bool timedOut() const { return timed_out_; }
  double wallTimeLimit() const { return wall_time_limit_s_; }

  const solvers::GuardedEvaluation& evaluations() const { return guard_; }
  int iterations() const { return iterations_; }
  bool finalized() const { return finalized_; }

 private:
  // Ipopt factorises each new KKT matrix first without a Hessian perturbation,
  // and on a nonconvex problem the inertia is then usually wrong, so most
  // iterations factorise twice. Carrying the perturbation that worked into the
  // next Hessian (and decreasing it while no more is needed, as Ipopt decreases
  // its own) makes that first factorisation the one that is kept. Only the step
  // changes, never the gradient, so the solution is the same.
  void carryRegularization(double ipopt_added) {
    constexpr double kNegligible = 1e-20;  // Ipopt's min_hessian_perturbation
    carried_ = ipopt_added > 0.0 ? carried_ + ipopt_added : carried_ * carry_decrease_;
    if (carried_ < kNegligible) carried_ = 0.0;
  }

  // Positions of the diagonal entries in Ipopt's Hessian values: the NLP's own,
  // and entries appended after them for the variables whose diagonal the NLP's
  // pattern lacks. Rebuilt at each solve (O(nnz), into the same buffers).
  void locateDiagonal(const NlpStructure& s) {
    const Index n = s.num_variables;
    const Index none = -1;
    diagonal_entry_.assign(static_cast<size_t>(n), none);
    for (size_t k = 0; k < s.hess_rows.size(); ++k)
      if (s.hess_rows[k] == s.hess_cols[k] && diagonal_entry_[s.hess_rows[k]] == none)
        diagonal_entry_[s.hess_rows[k]] = static_cast<Index>(k);
    appended_diagonal_.clear();
    for (Index i = 0; i < n; ++i)
      if (diagonal_entry_[i] == none) {
        diagonal_entry_[i] = static_cast<Index>(s.hess_rows.size() + appended_diagonal_.size());
        appended_diagonal_.push_back(i);
      }
  }
  size_t appendedDiagonal() const { return carry_decrease_ > 0.0 ? appended_diagonal_.size() : 0; }

  // The TNLPAdapter that maps Ipopt's internal vectors back to the NLP's order.
  static Ipopt::TNLPAdapter* tnlpAdapter(Ipopt::IpoptCalculatedQuantities& cq,
                                         Ipopt::OrigIpoptNLP** orig_out = nullptr) {
    auto* orig = dynamic_cast<Ipopt::OrigIpoptNLP*>(Ipopt::GetRawPtr(cq.GetIpoptNLP()));
    if (orig_out) *orig_out = orig;
    return orig ? dynamic_cast<Ipopt::TNLPAdapter*>(Ipopt::GetRawPtr(orig->nlp())) : nullptr;
  }

  // Copies the current iterate into result_->last_feasible_x when its unscaled
  // constraint violation (from the constraint values Ipopt has cached) is within
  // constr_viol_tol. Ipopt 3.11 has no GetCurrentIterate: its TNLPAdapter
  // maps the internal x (free variables) back to the TNLP's, fixed ones included.
  void keepIfFeasible(const Ipopt::IpoptData& data, Ipopt::IpoptCalculatedQuantities& cq) {
    if (cq.unscaled_curr_nlp_constraint_violation(Ipopt::NORM_MAX) > feasibility_tol_) return;
    Ipopt::TNLPAdapter* adapter = tnlpAdapter(cq);
    if (!adapter) return;
    result_->last_feasible_x.resize(result_->solution.x.size());  // sized once per solve
    adapter->ResortX(*data.curr()->x(), result_->last_feasible_x.data());
  }

  // Multipliers that grow without bound mark nearly dependent rows, or rows whose
  // gradient vanishes where they are active: the usual cause of tiny steps under
  // large Hessian perturbations. Naming the rows (plugin, knot, row) says which.
  // Unscaled as finalize_solution reports them. A diagnostic: it allocates.
  void reportMultipliers(Index iter, const Ipopt::IpoptData& data,
                         Ipopt::IpoptCalculatedQuantities& cq) {
    Ipopt::OrigIpoptNLP* orig = nullptr;
    Ipopt::TNLPAdapter* adapter = tnlpAdapter(cq, &orig);
    const int m = nlp_->structure().num_constraints;
    if (!adapter || m == 0) return;
    Ipopt::NLPScalingObject& scaling = *orig->NLP_scaling();
    const Ipopt::SmartPtr<const Ipopt::Vector> y_c =
        scaling.apply_vector_scaling_c(data.curr()->y_c());
    const Ipopt::SmartPtr<const Ipopt::Vector> y_d =
        scaling.apply_vector_scaling_d(data.curr()->y_d());
    std::vector<double> lambda(static_cast<size_t>(m));
    adapter->ResortG(*y_c, *y_d, lambda.data());
    const double unscale = scaling.unapply_obj_scaling(1.0);
    for (double& y : lambda) y *= unscale;
    std::vector<int> rows(static_cast<size_t>(m));
    std::iota(rows.begin(), rows.end(), 0);
    const int shown = std::min(report_multipliers_, m);
    std::partial_sort(rows.begin(), rows.begin() + shown, rows.end(),
                      [&](int a, int b) { return std::abs(lambda[a]) > std::abs(lambda[b]); });
    std::printf("ipopt iteration %d, largest multipliers:\n", static_cast<int>(iter));
    for (int k = 0; k < shown; ++k)
      std::printf("  %12.4e  %s\n", lambda[rows[k]], nlp_->constraintName(rows[k]).c_str());
    std::fflush(stdout);
  }

  static void copyOrZero(const std::vector<double>& v, Index size, Number* out) {
    if (static_cast<Index>(v.size()) == size)
      std::copy_n(v.data(), size, out);
    else
      std::fill_n(out, size, 0.0);
  }

  SparseNlp* nlp_ = nullptr;
  const PrimalDual* start_ = nullptr;
  bool warm_duals_ = false;
  bool exact_hessian_ = true;
  const solvers::StopFlag* stop_ = nullptr;
  SolveResult* result_ = nullptr;
  solvers::GuardedEvaluation guard_;
  int iterations_ = 0;
  bool finalized_ = false;
  double carry_decrease_ = 0.0;  // 0: Ipopt's own regularization only
  double carried_ = 0.0;         // added to the Hessian diagonal at the next evaluation
  double feasibility_tol_ = 1e-4;
  bool timed_out_ = false;
  double wall_time_limit_s_ = 0.0;
  int report_multipliers_ = 0;
  std::chrono::steady_clock::time_point deadline_ = std::chrono::steady_clock::time_point::max();
  std::vector<Index> diagonal_entry_, appended_diagonal_;
};

// ---- status mapping -----------------------------------------------------------------

struct StatusInfo {
  SolveStatus status;
  const char* text;
};

StatusInfo mapStatus(Ipopt::ApplicationReturnStatus s) {
  using namespace Ipopt;
  switch (s) {
    case Solve_Succeeded:
      return {SolveStatus::Success, "Optimal Solution Found"};
    case Solved_To_Acceptable_Level:
      return {SolveStatus::Acceptable, "Solved To Acceptable Level"};
    case Feasible_Point_Found:
      return {SolveStatus::Acceptable, "Feasible Point Found"};
    case Infeasible_Problem_Detected:
      return {SolveStatus::Infeasible, "Converged to a point of local infeasibility"};
    case Search_Direction_Becomes_Too_Small:
      return {SolveStatus::Failed, "Search Direction Becomes Too Small"};
    case Diverging_Iterates:
      return {SolveStatus::Failed, "Iterates diverging (problem may be unbounded)"};
    case User_Requested_Stop:
      return {SolveStatus::Interrupted, "Stopping optimization at current point as requested"};
    case Maximum_Iterations_Exceeded:
      return {SolveStatus::MaxIterations, "Maximum Number of Iterations Exceeded"};
    case Maximum_CpuTime_Exceeded:
      return {SolveStatus::MaxIterations, "Maximum CPU time exceeded"};
    case Restoration_Failed:
      return {SolveStatus::RestorationFailed, "Restoration Phase Failed"};
    case Error_In_Step_Computation:
      return {SolveStatus::Failed, "Error in step computation (regularization becomes too large)"};
    case Not_Enough_Degrees_Of_Freedom:
      return {SolveStatus::Failed,
              "Problem has too few degrees of freedom (more equality constraints than "
              "free variables)"};
    case Invalid_Problem_Definition:
      return {SolveStatus::Failed, "Invalid problem definition (e.g. lower bound above upper)"};
    case Invalid_Option:
      return {SolveStatus::Failed,
              "Invalid option (e.g. a linear solver other than MUMPS: only MUMPS is available "
              "in this Ipopt build)"};
    case Invalid_Number_Detected:
      return {SolveStatus::EvaluationError,
              "Invalid number (NaN or Inf) in NLP function or "
              "derivative"};
    case Insufficient_Memory:
      return {SolveStatus::Failed, "Not enough memory"};
    case Unrecoverable_Exception:
    case NonIpopt_Exception_Thrown:
    case Internal_Error:
    default:
      return {SolveStatus::Failed, "Ipopt internal error or unrecoverable exception"};
  }
}

// MUMPS allocates and frees its multi-megabyte factor workspace at every
// factorisation. glibc serves such blocks with mmap and returns them with munmap,
// so every factorisation page-faults and zeroes fresh pages: on the walking
// problem that was half of the solve time. Serving them from the heap and never
// trimming it keeps the pages mapped (measured: 15 iterations 6.9 s -> 3.1 s).
// Process-wide, hence a parameter.
// Warm-start defaults; `warm_start_options` keys override them one by one.
constexpr const char* kWarmStartDefaults =
    "{mu_init: 1.0e-4, warm_start_bound_push: 1.0e-6, warm_start_bound_frac: 1.0e-6, "
    "warm_start_slack_bound_push: 1.0e-6, warm_start_slack_bound_frac: 1.0e-6, "
    "warm_start_mult_bound_push: 1.0e-6}";

void retainAllocatorMemory() {
  mallopt(M_MMAP_MAX, 0);
  mallopt(M_TRIM_THRESHOLD, std::numeric_limits<int>::max());
}

// SCOTCH 7 orders with several threads by default, and its result then depends on
// their timing: the same walking config ran 598 and 597 Ipopt iterations to different
// optima. One thread makes the ordering, hence the run, reproducible (measured: same
// objective to 10 digits after 1000 iterations) and costs ~15% of a 20-iteration solve.
void setOrderingThreads(int threads) {
  if (threads > 0) setenv("SCOTCH_PTHREAD_NUMBER", std::to_string(threads).c_str(), 1);
}

// MUMPS analyses from the pattern alone (so an analysis can be kept) unless
// Ipopt asks it to permute or scale from the values: mumps_permuting_scaling
// other than 0, or mumps_scaling 77 (chosen during the analysis).
bool analysisReadsPatternOnly(const Ipopt::OptionsList& options) {
  Ipopt::Index permuting = 7, scaling = 77;
  options.GetIntegerValue("mumps_permuting_scaling", permuting, "");
  options.GetIntegerValue("mumps_scaling", scaling, "");
  return permuting == 0 && scaling != 77;
}

// ---- the solver -----------------------------------------------------------------------

class IpoptSolver final : public NlpSolver {
 public:
  explicit IpoptSolver(const Params& params)
      : context_(params.context()),
        carry_(params.getString("carry_regularization")),
        carry_decrease_(params.getDouble("carry_regularization_decrease")),
        reuse_analysis_(params.getString("reuse_analysis")) {
    if (params.getBool("retain_memory")) retainAllocatorMemory();
    setOrderingThreads(params.getInt("ordering_threads"));
    app_ = new Ipopt::IpoptApplication();
    Ipopt::OptionsList& o = *app_->Options();
    o.SetIntegerValue("print_level", params.getInt("print_level"));
    o.SetStringValue("hessian_approximation", params.getString("hessian"));
    o.SetStringValue("sb", "yes");             // no banner
    o.SetStringValue("option_file_name", "");  // never read ./ipopt.opt behind the config's back
    double wall_time = std::numeric_limits<double>::infinity();
    applyOptions(*app_, params, "options", wall_time);  // override the keys above
    checkRuntimeLibraries(*app_, params);
    std::string hessian;
    o.GetStringValue("hessian_approximation", hessian, "");
    exact_hessian_ = hessian == "exact";
    std::string warm;
    allow_warm_start_ = !(userSetOption(params, "warm_start_init_point") &&
                          o.GetStringValue("warm_start_init_point", warm, "") && warm == "no");
    const Ipopt::ApplicationReturnStatus init = app_->Initialize();
    if (init != Ipopt::Solve_Succeeded)
      params.fail("options", "Ipopt could not be initialised with these options (status " +
                                 std::to_string(static_cast<int>(init)) + ")");
    // Options for warm-started solves: the cold set, the warm defaults, then the
    // user's `warm_start_options` on top (setting one key keeps the other defaults).
    cold_options_ = *app_->Options();
    cold_wall_time_ = wall_time;
    applyOptions(*app_, params, "warm_start_options", YAML::Load(kWarmStartDefaults), wall_time);
    applyOptions(*app_, params, "warm_start_options", wall_time);
    warm_options_ = *app_->Options();
    warm_wall_time_ = wall_time;
    *app_->Options() = cold_options_;
    cold_keeps_analysis_ = analysisReadsPatternOnly(cold_options_);
    warm_keeps_analysis_ = analysisReadsPatternOnly(warm_options_);
    adapter_ = new NlpAdapter();
    adapter_->setMultiplierReport(params.getInt("report_multipliers"));
  }

  SolverCapabilities capabilities() const override {
    SolverCapabilities c;
    c.uses_exact_hessian = exact_hessian_;
    c.warm_start_multipliers = allow_warm_start_;
    return c;
  }

  SolveResult solve(SparseNlp& nlp, const PrimalDual* start) override {
    stop_.clear();
    const auto t0 = std::chrono::steady_clock::now();
    SolveResult result;
    const NlpStructure& s = nlp.structure();
    const size_t n = static_cast<size_t>(s.num_variables);
    const size_t m = static_cast<size_t>(s.num_constraints);
    const std::string problem = checkProblem(nlp, start);
    if (!problem.empty()) {
      result.status = SolveStatus::Failed;
      result.message = problem;
      return result;
    }
    const bool warm =
        allow_warm_start_ && start &&
        (start->hasMultipliers() || !start->z_lower.empty() || !start->z_upper.empty());
    *app_->Options() = warm ? warm_options_ : cold_options_;
    app_->Options()->SetStringValue("warm_start_init_point", warm ? "yes" : "no");

    result.solution.x.assign(n, 0.0);
    result.solution.lambda.assign(m, 0.0);
    result.solution.z_lower.assign(n, 0.0);
    result.solution.z_upper.assign(n, 0.0);
    double feasibility_tol = 1e-4;  // Ipopt's default constr_viol_tol
    app_->Options()->GetNumericValue("constr_viol_tol", feasibility_tol, "");
    adapter_->setFeasibilityTolerance(feasibility_tol);
    result.last_feasible_x.reserve(n);
    const bool carry = carry_ == "always" || (carry_ == "warm_starts" && warm);
    adapter_->bind(nlp, start, warm, exact_hessian_, carry ? carry_decrease_ : 0.0, stop_, result);
    adapter_->setWallTimeLimit(t0, warm ? warm_wall_time_ : cold_wall_time_);

    Ipopt::ApplicationReturnStatus status;
    const double mumps_seconds_before = ipopt::mumpsSeconds();
    const ipopt::MumpsFactorizations factorizations_before = ipopt::mumpsFactorizations();
    try {
      // Ipopt's objects, and with them MUMPS's instance whose analysis the
      // plugin keeps, survive only a re-optimisation. It re-reads the options,
      // the structure and the NLP scaling as a first solve does (measured: the
      // same trajectory to the byte when MUMPS re-analyses), but not the
      // options that choose the algorithm's parts (mu_strategy, ...), hence
      // only between solves with the same option set (cold or warm).
      const bool keep = (warm ? warm_keeps_analysis_ : cold_keeps_analysis_) &&
                        (reuse_analysis_ == "always" || (reuse_analysis_ == "warm_starts" && warm));
      const bool again = keep && previous_.matches(nlp) && previous_.warm == warm;
      previous_.nlp = nullptr;
      const ipopt::MumpsAnalysisReuse keep_analysis(keep);
      const Ipopt::SmartPtr<Ipopt::TNLP> tnlp(GetRawPtr(adapter_));
      status = again ? app_->ReOptimizeTNLP(tnlp) : app_->OptimizeTNLP(tnlp);
      if (adapter_->finalized()) previous_.remember(nlp, warm);
    } catch (const std::exception& e) {
      status = Ipopt::NonIpopt_Exception_Thrown;
      result.message = std::string("exception: ") + e.what();
    }
    result.solve_time_s = solvers::secondsSince(t0);
    result.eval_time_s = adapter_->evaluations().timeSeconds();
    // Every MUMPS call of the solve, timed at the plugin's dmumps_c: both
    // phases (Ipopt 3.11 times the restoration phase on another IpoptData) and
    // the multiplier initialisation, which PDSystemSolverTotal misses.
    result.linear_solver_time_s = ipopt::mumpsSeconds() - mumps_seconds_before;
    const ipopt::MumpsFactorizations factorizations = ipopt::mumpsFactorizations();
    result.factorizations = static_cast<int>(factorizations.count - factorizations_before.count);
    result.factorization_time_s = factorizations.seconds - factorizations_before.seconds;
    result.linear_solver_flops = factorizations.flops - factorizations_before.flops;
    result.linearizations = adapter_->iterations() + 1;
    result.qp_iterations = adapter_->iterations();
    result.iterations = adapter_->iterations();
    describeOutcome(status, nlp, start, result);
    return result;
  }

  void requestStop() override { stop_.request(); }

 private:
  // Empty when the NLP and the start are usable; otherwise the reason.
  std::string checkProblem(const SparseNlp& nlp, const PrimalDual* start) const {
    const NlpStructure& s = nlp.structure();
    const size_t n = static_cast<size_t>(s.num_variables);
    const size_t m = static_cast<size_t>(s.num_constraints);
    if (s.jac_rows.size() != s.jac_cols.size() || s.hess_rows.size() != s.hess_cols.size())
      return "ipopt: the NLP's sparsity patterns have rows and columns of different lengths";
    if (exact_hessian_ && !nlp.hasExactHessian())
      return "ipopt: hessian is 'exact' but this NLP provides no exact Hessian; set the solver's "
             "`hessian: limited-memory`";
    if (!start) return "";
    const auto bad = [](const char* what, size_t got, size_t expected) {
      return "ipopt: warm start " + std::string(what) + " has " + std::to_string(got) +
             " entries, expected " + std::to_string(expected) + " (or none)";
    };
    if (!start->x.empty() && start->x.size() != n) return bad("x", start->x.size(), n);
    if (!start->lambda.empty() && start->lambda.size() != m)
      return bad("lambda", start->lambda.size(), m);
    if (!start->z_lower.empty() && start->z_lower.size() != n)
      return bad("z_lower", start->z_lower.size(), n);
    if (!start->z_upper.empty() && start->z_upper.size() != n)
      return bad("z_upper", start->z_upper.size(), n);
    return "";
  }

  void describeOutcome(Ipopt::ApplicationReturnStatus status, SparseNlp& nlp,
                       const PrimalDual* start, SolveResult& result) const {
    const StatusInfo info = mapStatus(status);
    result.status = info.status;
    std::string msg = std::string("Ipopt: ") + info.text;
    if (!result.message.empty()) msg += "; " + result.message;
    const bool failed = !solveSucceeded(info.status) && info.status != SolveStatus::MaxIterations;
    if (adapter_->evaluations().threw()) {
      result.status = SolveStatus::EvaluationError;
      msg = "Ipopt stopped: an NLP evaluation threw an " + adapter_->evaluations().lastError();
    } else if (info.status == SolveStatus::Interrupted && adapter_->timedOut()) {
      // Like a bound on iterations: the driver may resume from this iterate.
      result.status = SolveStatus::MaxIterations;
      msg = "Ipopt stopped at max_wall_time (" + solvers::formatNumber(adapter_->wallTimeLimit()) +
            " s) after " + std::to_string(result.iterations) + " iterations";
    } else if (info.status == SolveStatus::Interrupted) {
      msg = "Ipopt stopped on request (requestStop) after " + std::to_string(result.iterations) +
            " iterations";
    } else if (adapter_->evaluations().failures() > 0) {
      if (failed) result.status = SolveStatus::EvaluationError;
      msg += "; " + std::to_string(adapter_->evaluations().failures()) +
             " NLP evaluation(s) failed, last: " + adapter_->evaluations().lastError();
    }
    result.message = msg;
    if (!adapter_->finalized()) {
      // Ipopt stopped before it had an iterate: report the starting point.
      result.solution = PrimalDual();
      result.solution.x.resize(static_cast<size_t>(nlp.structure().num_variables));
      if (start && !start->x.empty())
        result.solution.x = start->x;
      else
        nlp.initialGuess(result.solution.x.data());
      result.message += " (no iterate: the solution is the starting point)";
    }
  }

  std::string context_;
  Ipopt::SmartPtr<Ipopt::IpoptApplication> app_;
  Ipopt::SmartPtr<NlpAdapter> adapter_;
  bool exact_hessian_ = true;
  bool allow_warm_start_ = true;
  std::string carry_;  // carry_regularization: off, warm_starts or always
  double carry_decrease_ = 0.0;
  Ipopt::OptionsList cold_options_, warm_options_;
  double cold_wall_time_ = 0.0, warm_wall_time_ = 0.0;  // max_wall_time, seconds
  solvers::StopFlag stop_;
  // The NLP and sparsity of the last solve that ran Ipopt's algorithm to its
  // end: a solve of the same may re-optimise. Copied into the same buffers.
  struct SolvedStructure {
    void remember(const SparseNlp& solved, bool warm_options) {
      const NlpStructure& s = solved.structure();
      nlp = &solved;
      warm = warm_options;
      structure.num_variables = s.num_variables;
      structure.num_constraints = s.num_constraints;
      structure.jac_rows.assign(s.jac_rows.begin(), s.jac_rows.end());
      structure.jac_cols.assign(s.jac_cols.begin(), s.jac_cols.end());
      structure.hess_rows.assign(s.hess_rows.begin(), s.hess_rows.end());
      structure.hess_cols.assign(s.hess_cols.begin(), s.hess_cols.end());
    }
    bool matches(const SparseNlp& other) const {
      const NlpStructure& s = other.structure();
      return nlp == &other && s.num_variables == structure.num_variables &&
             s.num_constraints == structure.num_constraints && s.jac_rows == structure.jac_rows &&
             s.jac_cols == structure.jac_cols && s.hess_rows == structure.hess_rows &&
             s.hess_cols == structure.hess_cols;
    }
    const SparseNlp* nlp = nullptr;  // null: no solve to re-optimise
    bool warm = false;               // solved with the warm-start options
    NlpStructure structure;
  };
  std::string reuse_analysis_;  // reuse_analysis: off, warm_starts or always
  // Whether MUMPS's analysis under each option set reads the matrix pattern
  // only; otherwise solves are never re-optimised (nothing to keep).
  bool cold_keeps_analysis_ = false, warm_keeps_analysis_ = false;
  SolvedStructure previous_;
};

Schema ipoptSchema() {
  Schema s;
  s.withDefault("hessian", ParamType::String, "exact",
                "Lagrangian Hessian: 'exact' (from the NLP) or 'limited-memory' (L-BFGS, the "
                "NLP's Hessian is never evaluated)")
      .choices({"exact", "limited-memory"});
  s.withDefault("print_level", ParamType::Int, "0",
                "Ipopt console verbosity, 0 (silent) to 12; 5 is Ipopt's usual iteration log")
      .range(0, 12);
  s.withDefault("retain_memory", ParamType::Bool, "true",
                "Keep freed memory in the process heap (glibc mallopt: no mmap, no trim) so that "
                "MUMPS's per-factorisation workspace is not unmapped and page-faulted again each "
                "time; halves the walking solve time. Process-wide");
  s.withDefault("ordering_threads", ParamType::Int, "1",
                "Threads SCOTCH may use to order the KKT matrix (mumps_pivot_order 3); more than "
                "one makes the ordering, and so the whole run, depend on thread timing. 0 leaves "
                "SCOTCH_PTHREAD_NUMBER as the environment has it. Process-wide")
      .range(0, 256);
  s.withDefault("carry_regularization", ParamType::String, "off",
                "Carry Ipopt's Hessian perturbation from one iteration into the next Hessian, so "
                "that a nonconvex problem is factorised about once per iteration instead of "
                "twice (Ipopt 3.11 first tries every new matrix unperturbed): off, warm_starts "
                "(solves started from multipliers, e.g. receding-horizon iterations) or always. "
                "Changes the steps, not the solution; exact Hessian only")
      .choices({"off", "warm_starts", "always"});
  s.withDefault("carry_regularization_decrease", ParamType::Double, "0.333333",
                "Factor applied to the carried perturbation after an iteration that needed no "
                "more (Ipopt's own perturb_dec_fact is 1/3)")
      .range(1e-3, 0.999);
  s.withDefault("reuse_analysis", ParamType::String, "warm_starts",
                "Keep MUMPS's analysis (ordering, symbolic factorisation) from one solve to the "
                "next of the same NLP with the same sparsity and option set, when the analysis "
                "reads the pattern only (mumps_permuting_scaling 0, mumps_scaling not 77): off, "
                "warm_starts (from the second solve started from multipliers on, e.g. "
                "receding-horizon iterations) or always (cold solves too). Ipopt 3.11 redoes it "
                "at every solve: ~0.15 s of a 1 s walking iteration. SCOTCH orders the same "
                "pattern a little differently at each analysis, so keeping one changes the "
                "rounding of the steps. With other MUMPS options nothing changes")
      .choices({"off", "warm_starts", "always"});
  s.withDefault("report_multipliers", ParamType::Int, "0",
                "Diagnostics: after every iteration, print the N constraint rows with the "
                "largest |multiplier| (the NLP's own, unscaled), each named by its plugin, knot "
                "and row. Multipliers that grow without bound mark nearly dependent rows, or "
                "rows whose gradient vanishes where they are active: the usual cause of tiny "
                "steps under large Hessian perturbations (the lg(rg) column of print_level 5). "
                "0: off. Allocates while on")
      .range(0, 1000);
  s.withDefault("options", ParamType::Map, "{}",
                "Any Ipopt 3.11 option by name, e.g. {tol: 1e-6, max_iter: 500, mu_strategy: "
                "adaptive}; each value is checked against the type and range Ipopt registered. "
                "These override `hessian` and `print_level`. warm_start_init_point is set per "
                "solve (yes when the start carries multipliers); set it to 'no' to never warm "
                "start the duals. max_wall_time (seconds, Ipopt 3.14's name; 3.11 has only "
                "max_cpu_time) is enforced by the plugin: checked after each iteration, it "
                "stops the solve as max_iterations does");
  s.withDefault("warm_start_options", ParamType::Map, "{}",
                std::string("Ipopt options added for warm-started solves only (a start with "
                            "multipliers, e.g. receding-horizon iterations), on top of these "
                            "defaults, which a key given here overrides one by one: ") +
                    kWarmStartDefaults +
                    ". The small pushes keep the shifted point instead of moving it into the "
                    "interior; mu_init only acts with mu_strategy: monotone (the adaptive "
                    "strategy picks its own first barrier)");
  return s;
}

}  // namespace
}  // namespace ocelot

OCELOT_PLUGIN(registrar) {
  ocelot::solvers::addSolverClass<ocelot::IpoptSolver>(
      registrar, "ipopt",
      "Interior-point NLP solver Ipopt 3.11 with MUMPS; exact or limited-memory Hessian, "
      "primal-dual warm start, every Ipopt option settable",
      ocelot::ipoptSchema(), ocelot::solvers::exampleConfig("{plugin: ipopt}"));
}
