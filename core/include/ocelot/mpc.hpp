#pragma once
// Receding-horizon driver: solve, apply the first interval(s) as the new
// initial state, shift, warm-start, repeat. Hooks update references and
// weights between iterations.
#include <atomic>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ocelot/problem.hpp"
#include "ocelot/solver.hpp"

namespace ocelot {

struct MpcIterationRecord {
  int index = 0;
  double t = 0.0;  // simulated time at the start of the iteration
  double solve_time_s = 0.0;
  double eval_time_s = 0.0;  // of solve_time_s: NLP function evaluations
  double linear_solver_time_s =
      -1.0;  // of solve_time_s: KKT factorisations and solves (-1: unknown)
  int solver_iterations = 0;
  // Linearisations and iterations on their subproblems (a real-time iteration:
  // one or two, and a budget of QP iterations), and of solve_time_s the
  // factorisations; negative when the solver does not report them.
  int linearizations = -1;
  int qp_iterations = -1;
  double factorization_time_s = -1.0;
  // Path rows the plan violates that the solver softened (a real-time plan
  // meets only the dynamics and the initial state exactly); the worst by name.
  int softened_rows = 0;
  double softened_violation = 0.0;
  std::string softened_worst;
  SolveStatus status = SolveStatus::Failed;
  std::string message;
  double objective = 0.0;
  bool used_fallback = false;        // the solve failed; the shifted last good solution was applied
  bool applied_unconverged = false;  // iteration limit, but feasible enough: its plan was applied
};

// What a hook sees after each iteration and may change before the next.
class MpcContext {
 public:
  virtual ~MpcContext() = default;
  virtual const OcpProblem& problem() const = 0;
  virtual TranscribedNlp& nlp() = 0;
  virtual const std::vector<double>& solution() const = 0;  // NLP primal of this iteration
  virtual double time() const = 0;  // simulated time at the start of the next iteration
  virtual int iteration() const = 0;
  // Set a runtime parameter of a component: instance name, parameter name.
  virtual void setParameter(const std::string& instance, const std::string& parameter,
                            const std::vector<double>& value) = 0;
  virtual std::vector<double> parameter(const std::string& instance,
                                        const std::string& parameter) const = 0;
  // Extra key/values that hooks publish into summary.json (e.g. "steps").
  virtual void publish(const std::string& key, const std::string& json_value) = 0;
  virtual std::vector<std::pair<std::string, std::string>> published() const = 0;
};

class MpcHook {
 public:
  virtual ~MpcHook() = default;
  virtual void onStart(MpcContext& ctx) { (void)ctx; }
  // After each solve, before shifting; ctx.solution() is the applied plan.
  virtual void onIteration(MpcContext& ctx, const MpcIterationRecord& record) = 0;
  virtual std::string progress() const { return ""; }  // shown in the progress line
};

struct MpcSettings {
  double duration = 1.0;    // simulated seconds
  int apply_intervals = 1;  // intervals applied per iteration
  int max_iterations = -1;  // -1: duration / (apply_intervals * dt)
  // A solve stopped by its iteration limit is applied when its largest constraint
  // violation is at most this (a bounded-time MPC iteration); negative: never,
  // such a solve falls back to the shifted last good plan like any failure.
  double accept_unconverged_violation = -1.0;
  // A solve stopped by its iteration limit whose plan was not applied (the
  // fallback ran) still warm-starts the next iteration from its own iterate, so
  // that a search spread over several bounded iterations is not thrown away.
  // The fallback of the next iteration stays the last good plan.
  bool resume_unconverged = false;
  // What runs when a solve fails before there is a plan to fall back on:
  //  - None: nothing; the run stops (plan_exhausted), since the failed iterate
  //    may violate the dynamics;
  //  - Rest: until a solve succeeds, the NLP's initial guess, which must then be
  //    at rest (every knot's state the initial state) and feasible to
  //    kRestTolerance; with resume_unconverged the stopped search continues
  //    unshifted, since the state it started from is held (the robot waits);
  //  - FeasibleIterate: until a solve succeeds, the failed solve's last iterate
  //    within the solver's feasibility tolerance (SolveResult::last_feasible_x),
  //    checked to kFeasibleTolerance and applied like an unconverged plan; a
  //    solve without one falls back on the last applied plan, and with none at
  //    all the run stops and says so. With resume_unconverged the search goes
  //    on from the stopped iterate while the robot runs its freshest feasible plan.
  // Either lets a long cold first solve be bounded like the warm ones.
  enum class FirstPlanFallback { None, Rest, FeasibleIterate };
  FirstPlanFallback first_plan_fallback = FirstPlanFallback::None;
  // After this many failed solves in a row (0: never), a failed solve whose
  // search passed a feasible iterate (SolveResult::last_feasible_x, checked to
  // kFeasibleTolerance) applies that plan instead of the last good one, so that
  // a chain of resumed searches does not run the fallback plan out.
  int feasible_iterate_after_failures = 0;
  static constexpr double kRestTolerance = 1e-6;
  static constexpr double kFeasibleTolerance = 1e-4;
  // More iterations than this in one run is a setting error, not a run.
  static constexpr int kMaxRunIterations = 1000000;
};

// The iterations a run makes: max_iterations when positive, else duration / (apply_intervals *
// dt) rounded. Throws ConfigError naming mpc.duration when that is not a count from 1 to
// MpcSettings::kMaxRunIterations (a duration of .inf, 1e12 or 0.001 s).
int mpcIterationCount(const MpcSettings& settings, double dt);

// Called after each iteration (after the hooks) with the executed knot vectors
// (each a full knot vector z), their times, and the record.
using MpcObserver = std::function<void(const std::vector<std::vector<double>>& knots,
                                       const std::vector<double>& times,
                                       const MpcIterationRecord& record, const MpcContext& ctx)>;

struct MpcResult {
  std::vector<MpcIterationRecord> iterations;
  bool interrupted = false;
  // So many solves in a row failed that the last good plan has no planned knots
  // left to run: the run stops rather than execute held, inconsistent states.
  // Also set when a failed first solve left no plan at all.
  bool plan_exhausted = false;
  std::string message;
};

MpcResult runMpc(TranscribedNlp& nlp, NlpSolver& solver, const MpcSettings& settings,
                 const std::vector<std::shared_ptr<MpcHook>>& hooks, const MpcObserver& observer,
                 const std::atomic<bool>* stop_flag);

}  // namespace ocelot
