// The `riccati_ipm` solver plugin: a primal-dual interior-point method whose
// Newton steps come from a stage-wise Riccati recursion (interior_point.hpp,
// riccati_kkt.hpp). It needs the NLP's stage structure (multiple_shooting
// provides it) and exact Hessians.
//
// Options are typed schema keys, so the config reference lists them and a typo
// fails at config time with "did you mean ..."; `warm_start` overrides any of
// them for solves started from multipliers (receding-horizon iterations).
#include "ocelot/plugin.hpp"

#include <algorithm>
#include <atomic>
#include <thread>

#include "common/example_config.hpp"
#include "common/solver_support.hpp"
#include "interior_point.hpp"
#include "ocelot/error.hpp"
#include "ocelot/params.hpp"

namespace ocelot {
namespace {

using riccati::IpmOptions;

// One option: its schema entry and how it sets IpmOptions from Params.
struct OptionSpec {
  ParamSpec spec;
  void (*apply)(const Params&, const std::string&, IpmOptions&);
};

template <double IpmOptions::*Field>
void setDouble(const Params& p, const std::string& key, IpmOptions& o) {
  o.*Field = p.getDouble(key);
}
template <int IpmOptions::*Field>
void setInt(const Params& p, const std::string& key, IpmOptions& o) {
  o.*Field = p.getInt(key);
}
template <bool IpmOptions::*Field>
void setBool(const Params& p, const std::string& key, IpmOptions& o) {
  o.*Field = p.getBool(key);
}

ParamSpec number(const char* name, const char* def, const char* doc, double lo, double hi,
                 bool lo_exclusive = false) {
  ParamSpec s;
  s.name = name;
  s.type = ParamType::Double;
  s.default_value = def;
  s.doc = doc;
  s.min = lo;
  s.max = hi;
  s.min_exclusive = lo_exclusive;
  return s;
}
ParamSpec integer(const char* name, const char* def, const char* doc, double lo, double hi) {
  ParamSpec s = number(name, def, doc, lo, hi);
  s.type = ParamType::Int;
  return s;
}
void setMuStrategy(const Params& p, const std::string& key, IpmOptions& o) {
  o.adaptive_mu = p.getString(key) == "adaptive";
}
void setInertiaCorrection(const Params& p, const std::string& key, IpmOptions& o) {
  o.inertia_correction = p.getString(key) == "knot" ? IpmOptions::InertiaCorrection::Knot
                                                    : IpmOptions::InertiaCorrection::Global;
}
void setAlphaForY(const Params& p, const std::string& key, IpmOptions& o) {
  const std::string v = p.getString(key);
  o.alpha_for_y = v == "primal" ? IpmOptions::AlphaForY::Primal
                  : v == "full" ? IpmOptions::AlphaForY::Full
                                : IpmOptions::AlphaForY::MinDualInfeasibility;
}
ParamSpec choice(const char* name, const char* def, const char* doc,
                 std::vector<std::string> choices) {
  ParamSpec s;
  s.name = name;
  s.type = ParamType::String;
  s.default_value = def;
  s.doc = doc;
  s.choices = std::move(choices);
  return s;
}
ParamSpec boolean(const char* name, const char* def, const char* doc) {
  ParamSpec s;
  s.name = name;
  s.type = ParamType::Bool;
  s.default_value = def;
  s.doc = doc;
  return s;
}

const std::vector<OptionSpec>& optionSpecs() {
  using O = IpmOptions;
  static const std::vector<OptionSpec> specs = {
      {integer("max_iterations", "3000",
               "Interior-point iterations before the solve stops "
               "(status max_iterations)",
               0, 1e6),
       setInt<&O::max_iterations>},
      {number("tol", "1e-8", "Convergence: the scaled NLP error (Ipopt's `tol`)", 0, 1, true),
       setDouble<&O::tol>},
      {number("constr_viol_tol", "1e-4",
              "Convergence: the largest constraint violation, in the rows' own units", 0, 1e10,
              true),
       setDouble<&O::constr_viol_tol>},
      {number("dual_inf_tol", "1", "Convergence: the largest unscaled dual infeasibility", 0, 1e20,
              true),
       setDouble<&O::dual_inf_tol>},
      {number("compl_inf_tol", "1e-4", "Convergence: the largest complementarity", 0, 1e20, true),
       setDouble<&O::compl_inf_tol>},
      {number("acceptable_tol", "1e-6",
              "Acceptable level of the scaled NLP error: acceptable_iter iterates in a row at "
              "this level (and the acceptable_* limits) end the solve as acceptable",
              0, 1e20, true),
       setDouble<&O::acceptable_tol>},
      {integer("acceptable_iter", "15",
               "Acceptable iterates in a row that end a solve; 0 never stops at acceptable "
               "level",
               0, 1e6),
       setInt<&O::acceptable_iter>},
      {number("acceptable_constr_viol_tol", "1e-2", "Acceptable constraint violation", 0, 1e20,
              true),
       setDouble<&O::acceptable_constr_viol_tol>},
      {number("acceptable_dual_inf_tol", "1e10", "Acceptable unscaled dual infeasibility", 0, 1e30,
              true),
       setDouble<&O::acceptable_dual_inf_tol>},
      {number("acceptable_compl_inf_tol", "1e-2", "Acceptable complementarity", 0, 1e20, true),
       setDouble<&O::acceptable_compl_inf_tol>},
      {choice("mu_strategy", "monotone",
              "Barrier parameter: adaptive (Mehrotra's probing at each iteration, the monotone "
              "rule while the objective-violation filter sees no progress; Ipopt's "
              "mu_strategy adaptive) or monotone (Fiacco-McCormick from mu_init)",
              {"adaptive", "monotone"}),
       setMuStrategy},
      {number("mu_init", "0.1", "First barrier parameter of the monotone strategy", 0, 1e6, true),
       setDouble<&O::mu_init>},
      {number("mu_max_factor", "1000",
              "Adaptive strategy: mu stays below this times the start's average "
              "complementarity",
              0, 1e20, true),
       setDouble<&O::mu_max_factor>},
      {number("adaptive_mu_monotone_init_factor", "0.8",
              "Adaptive strategy: on entering the monotone mode, mu is this times the average "
              "complementarity",
              0, 1e6, true),
       setDouble<&O::adaptive_mu_monotone_init_factor>},
      {number("sigma_max", "100", "Adaptive strategy: the largest centring factor", 0, 1e6, true),
       setDouble<&O::sigma_max>},
      {number("mu_min", "1e-11", "Smallest barrier parameter", 0, 1e6, true),
       setDouble<&O::mu_min>},
      {number("mu_linear_decrease", "0.2",
              "Barrier update: mu <- max(mu_min, min(mu_linear_decrease mu, "
              "mu^mu_superlinear_power))",
              0, 1, true),
       setDouble<&O::mu_linear_decrease>},
      {number("mu_superlinear_power", "1.5", "Barrier update exponent", 1, 2, true),
       setDouble<&O::mu_superlinear_power>},
      {number("barrier_tol_factor", "10",
              "The barrier parameter decreases once the barrier problem's error is below this "
              "factor times mu",
              0, 1e6, true),
       setDouble<&O::barrier_tol_factor>},
      {number("tau_min", "0.99", "Fraction-to-the-boundary floor", 0, 1, true),
       setDouble<&O::tau_min>},
      {number("bound_push", "1e-2",
              "Start: distance from a bound, relative to max(1, |bound|), the start is moved to", 0,
              0.5, true),
       setDouble<&O::bound_push>},
      {number("bound_frac", "1e-2",
              "Start: distance from a bound, relative to the gap of a two-sided bound", 0, 0.5,
              true),
       setDouble<&O::bound_frac>},
      {number("bound_relax_factor", "1e-8",
              "Bounds are relaxed by this, relative to max(1, |bound|), so that fixed variables "
              "keep an interior",
              0, 1),
       setDouble<&O::bound_relax_factor>},
      {number("bound_mult_init", "1",
              "Bound multipliers of a cold start; the floor of a warm start's", 0, 1e10, true),
       setDouble<&O::bound_mult_init>},
      {boolean("least_square_init_multipliers", "true",
               "A cold start's constraint multipliers minimise the dual infeasibility (least "
               "squares, as Ipopt), kept when their largest is at most constr_mult_init_max; "
               "false: zero"),
       setBool<&O::least_square_init_multipliers>},
      {number("constr_mult_init_max", "1000",
              "The largest least-squares multiplier a cold start keeps", 0, 1e30),
       setDouble<&O::constr_mult_init_max>},
      {boolean("elastic_inequalities", "true",
               "Soften the path inequality rows with elastic variables at a cost "
               "elastic_penalty per unit of violation (L1), so that every subproblem is "
               "feasible; rows still violated at the end are reported"),
       setBool<&O::elastic_inequalities>},
      {boolean("elastic_equalities", "false",
               "Soften the path equality rows too (defects and the initial state are always "
               "hard)"),
       setBool<&O::elastic_equalities>},
      {number("elastic_penalty", "1e4",
              "Cost of one unit of a softened row's violation (in the scaled problem); above "
              "the rows' multipliers the L1 penalty is exact",
              0, 1e20, true),
       setDouble<&O::elastic_penalty>},
      {number("equality_regularization", "1e-8",
              "Dual regularisation of the hard path equality rows in the factorisation "
              "(condensed as J' J / this); iterative refinement removes it from the step",
              0, 1, true),
       setDouble<&O::equality_regularization>},
      {integer("max_refinement_steps", "10", "Iterative refinement steps per Newton step", 0, 100),
       setInt<&O::max_refinement_steps>},
      {number("refinement_tol", "1e-10",
              "Refinement stops when the residual ratio |K x - b| / (|x| + |b|) of the "
              "unregularised system is below this",
              0, 1, true),
       setDouble<&O::refinement_tol>},
      {number("residual_ratio_singular", "1e-5",
              "A Newton step whose residual ratio stays above this after refinement is treated "
              "as singular: the Hessian regularisation grows and the system is factorised again",
              0, 1, true),
       setDouble<&O::residual_ratio_singular>},
      {choice("inertia_correction", "global",
              "When a knot's reduced Hessian is not positive definite: knot (add a multiple "
              "of the identity to that knot's control Hessian and redo only that knot; the next "
              "iteration tries none first, then the last one decreased) or global (Ipopt's: "
              "a multiple of the identity on the whole Hessian, everything factorised again)",
              {"knot", "global"}),
       setInertiaCorrection},
      {number("first_hessian_perturbation", "1e-4",
              "Inertia correction: the first multiple of the identity added to the Hessian "
              "when a stage's reduced Hessian is not positive definite",
              0, 1e10, true),
       setDouble<&O::first_hessian_perturbation>},
      {number("perturbation_decrease", "0.333333",
              "Inertia correction: the factor applied to the last perturbation for the next "
              "iteration",
              1e-6, 0.999),
       setDouble<&O::perturbation_decrease>},
      {boolean("carry_perturbation", "true",
               "Inertia correction: after a perturbed iteration, start from the last "
               "perturbation decreased instead of trying none first (one factorisation less "
               "per iteration on nonconvex problems)"),
       setBool<&O::carry_perturbation>},
      {number("max_hessian_perturbation", "1e40",
              "Inertia correction: the largest perturbation before the solve fails", 0, 1e300,
              true),
       setDouble<&O::max_hessian_perturbation>},
      {integer("max_soc", "4", "Second-order corrections per line search", 0, 100),
       setInt<&O::max_soc>},
      {integer("max_restoration_iterations", "50",
               "Feasibility restoration, when the line search finds no acceptable step: the "
               "most steps on the constraint violation alone (the objective dropped, a "
               "proximity term to where it started) before the solve fails",
               0, 10000),
       setInt<&O::max_restoration_iterations>},
      {number("nlp_scaling_max_gradient", "100",
              "Objective and rows are scaled so that no gradient entry at the start exceeds "
              "this (Ipopt's gradient-based scaling); 0 turns scaling off",
              0, 1e20),
       setDouble<&O::nlp_scaling_max_gradient>},
      {number("obj_scaling_factor", "1",
              "The objective is multiplied by this, on top of the gradient-based scaling", 0, 1e20,
              true),
       setDouble<&O::obj_scaling_factor>},
      {choice("alpha_for_y", "primal",
              "Step of the constraint multipliers: primal (the primal step), full (1), or "
              "min_dual_infeasibility (the step that minimises the dual infeasibility at the "
              "new point)",
              {"primal", "full", "min_dual_infeasibility"}),
       setAlphaForY},
      {boolean("real_time_iterations", "false",
               "For solves started from multipliers (receding-horizon iterations): a real-time "
               "iteration instead of a solve to convergence (rti_linearizations linearisations, "
               "each with at most rti_qp_iterations interior-point iterations on its quadratic "
               "model, then the dynamics restored by a forward simulation); set it in "
               "warm_start. See docs/riccati-ipm.md"),
       setBool<&O::real_time_iterations>},
      {integer("rti_linearizations", "1", "Real-time iterations: linearisations per solve", 1, 10),
       setInt<&O::rti_linearizations>},
      {integer("rti_qp_iterations", "10",
               "Real-time iterations: the most interior-point iterations on each linearisation "
               "(fewer when the model is solved to tol)",
               1, 1000),
       setInt<&O::rti_qp_iterations>},
      {integer("rti_projection_sweeps", "5",
               "Real-time iterations: the most forward-simulation sweeps that restore the "
               "dynamics and the initial state",
               1, 100),
       setInt<&O::rti_projection_sweeps>},
      {number("rti_dynamics_tol", "1e-8",
              "Real-time iterations: the largest defect or initial-state violation the plan may "
              "keep (in the rows' units); a plan that misses it ends the solve as failed",
              0, 1, true),
       setDouble<&O::rti_dynamics_tol>},
      {number("rti_mu_init", "0.1",
              "Real-time iterations: each bound multiplier starts at this over its distance "
              "to the bound (a centred start at the shifted plan)",
              0, 1e6, true),
       setDouble<&O::rti_mu_init>},
      {integer("print_level", "0",
               "0: silent; 1: a line per iteration; 2: also the refinement residuals", 0, 2),
       setInt<&O::print_level>},
  };
  return specs;
}

constexpr const char* kWarmDefaults =
    "mu_init: 1e-3, bound_push: 1e-3, bound_frac: 1e-3, "
    "bound_mult_init: 1e-3";

Schema riccatiSchema() {
  Schema s;
  for (const OptionSpec& o : optionSpecs()) s.add(o.spec);
  s.withDefault("threads", ParamType::Int, "0",
                "Threads for evaluating the knots and building the stage blocks; 0: the "
                "machine's cores. The iterates do not depend on it")
      .range(0, 1024);
  s.withDefault("warm_start", ParamType::Map, "{}",
                std::string("Options for solves started from multipliers (receding-horizon "
                            "iterations), on top of these defaults, which a key given here "
                            "overrides: ") +
                    kWarmDefaults);
  return s;
}

// The options present in `node` (a mapping of this solver's option keys),
// validated against the same ranges, applied on top of `base`.
IpmOptions overrides(const Params& params, const std::string& key, IpmOptions base) {
  const YAML::Node node = params.node(key);
  if (!node || node.IsNull()) return base;
  if (!node.IsMap()) params.fail(key, "expected a mapping of riccati_ipm options");
  Schema s;
  std::vector<std::string> names;
  for (const OptionSpec& o : optionSpecs()) {
    ParamSpec spec = o.spec;
    spec.default_value.clear();
    spec.optional = true;
    s.add(spec);
    names.push_back(spec.name);
  }
  const Params p =
      validateParams(s, node, params.file(), params.context() + ", key '" + key + "'", {});
  for (const OptionSpec& o : optionSpecs())
    if (p.has(o.spec.name)) o.apply(p, o.spec.name, base);
  return base;
}

class RiccatiIpmSolver final : public NlpSolver {
 public:
  explicit RiccatiIpmSolver(const Params& params) {
    for (const OptionSpec& o : optionSpecs()) o.apply(params, o.spec.name, cold_);
    int threads = params.getInt("threads");
    if (threads == 0) threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
    cold_.threads = threads;
    IpmOptions warm = cold_;
    warm.mu_init = 1e-3;
    warm.bound_push = 1e-3;
    warm.bound_frac = 1e-3;
    warm.bound_mult_init = 1e-3;
    warm_ = overrides(params, "warm_start", warm);
    warm_.threads = threads;
  }

  SolverCapabilities capabilities() const override {
    SolverCapabilities c;
    c.uses_exact_hessian = true;
    c.warm_start_multipliers = true;
    c.needs_stage_structure = true;
    return c;
  }

  SolveResult solve(SparseNlp& nlp, const PrimalDual* start) override {
    stop_.store(false);
    if (!nlp.hasExactHessian()) {
      SolveResult r;
      r.status = SolveStatus::Failed;
      r.message =
          "riccati_ipm needs exact second derivatives, which this NLP does not provide (an "
          "integrator without an exact Hessian, such as cvodes?)";
      return r;
    }
    const bool warm = start && start->hasMultipliers();
    return ipm_.solve(nlp, start, warm ? warm_ : cold_, stop_);
  }

  void requestStop() override { stop_.store(true); }

 private:
  IpmOptions cold_, warm_;
  riccati::InteriorPoint ipm_;
  std::atomic<bool> stop_{false};
};

}  // namespace
}  // namespace ocelot

OCELOT_PLUGIN(registrar) {
  ocelot::solvers::addSolverClass<ocelot::RiccatiIpmSolver>(
      registrar, "riccati_ipm",
      "Primal-dual interior point with a stage-wise Riccati recursion for each Newton step "
      "(needs a stage-structured transcription); filter line search, elastic path rows",
      ocelot::riccatiSchema(), ocelot::solvers::exampleConfig("{plugin: riccati_ipm}"));
}
