#include "ocelot/mpc.hpp"

#include <chrono>
#include <cmath>
#include <map>
#include <sstream>

#include "ocelot/error.hpp"

namespace ocelot {

namespace {

class Context final : public MpcContext {
 public:
  explicit Context(TranscribedNlp& nlp) : nlp_(nlp) {}
  const OcpProblem& problem() const override { return nlp_.problem(); }
  TranscribedNlp& nlp() override { return nlp_; }
  const std::vector<double>& solution() const override { return solution_; }
  double time() const override { return time_; }
  int iteration() const override { return iteration_; }
  void setParameter(const std::string& instance, const std::string& parameter,
                    const std::vector<double>& value) override {
    nlp_.problem().component(instance).setRuntimeParameter(parameter, value);
  }
  std::vector<double> parameter(const std::string& instance,
                                const std::string& parameter) const override {
    return nlp_.problem().component(instance).runtimeParameter(parameter);
  }
  void publish(const std::string& key, const std::string& json_value) override {
    published_[key] = json_value;
  }
  std::vector<std::pair<std::string, std::string>> published() const override {
    return {published_.begin(), published_.end()};
  }

  TranscribedNlp& nlp_;
  std::vector<double> solution_;
  double time_ = 0.0;
  int iteration_ = 0;
  std::map<std::string, std::string> published_;
};

// The initial guess as a plan that holds the robot still (first_plan_fallback: rest).
PrimalDual restPlan(TranscribedNlp& nlp) {
  PrimalDual rest;
  rest.x.resize(static_cast<size_t>(nlp.structure().num_variables));
  nlp.initialGuess(rest.x.data());
  const int nx = nlp.problem().layout.numStates();
  std::vector<double> z0(static_cast<size_t>(nlp.problem().layout.knotSize())), z(z0.size());
  nlp.knotVector(rest.x.data(), 0, z0.data());
  const double tol = MpcSettings::kRestTolerance;
  for (int k = 1; k < nlp.numKnots(); ++k) {
    nlp.knotVector(rest.x.data(), k, z.data());
    for (int i = 0; i < nx; ++i)
      if (std::abs(z[size_t(i)] - z0[size_t(i)]) > tol)
        throw ConfigError(
            "mpc: first_plan_fallback: rest needs an initial guess at rest, but state '" +
            nlp.problem().layout.componentName(i) + "' moves from " +
            std::to_string(z0[size_t(i)]) + " at knot 0 to " + std::to_string(z[size_t(i)]) +
            " at knot " + std::to_string(k) + " (a guess translation, or a moving guess)");
  }
  const TranscribedNlp::Violation v = nlp.maxViolation(rest.x.data());
  if (v.value > tol)
    throw ConfigError(
        "mpc: first_plan_fallback: rest needs an initial guess that is a feasible rest, "
        "but it violates " +
        v.where + " by " + std::to_string(v.value) + " (more than " + std::to_string(tol) + ")");
  return rest;
}

std::string number(double v) {
  std::ostringstream os;
  os << v;
  return os.str();
}

}  // namespace

int mpcIterationCount(const MpcSettings& settings, double dt) {
  const int limit = MpcSettings::kMaxRunIterations;
  if (settings.max_iterations > 0) {
    if (settings.max_iterations > limit)
      throw ConfigError("mpc: max_iterations " + std::to_string(settings.max_iterations) +
                        " is more than the limit of " + std::to_string(limit) + " iterations");
    return settings.max_iterations;
  }
  const double step = settings.apply_intervals * dt;  // simulated seconds per iteration
  if (!(step > 0) || !std::isfinite(step))
    throw ConfigError("mpc: apply_intervals * dt must be a positive time, not " + number(step) +
                      " s");
  if (!std::isfinite(settings.duration))
    throw ConfigError("mpc: duration must be a finite number of seconds, not " +
                      number(settings.duration));
  // In double: an int would wrap for a long duration and give a silent run of 0 iterations.
  const double count = std::round(settings.duration / step);
  if (!(count >= 1))
    throw ConfigError(
        "mpc: duration " + number(settings.duration) +
        " s gives no iteration (one iteration runs apply_intervals * dt = " + number(step) + " s)");
  if (!(count <= limit))
    throw ConfigError("mpc: duration " + number(settings.duration) + " s gives " + number(count) +
                      " iterations of " + number(step) + " s, more than the limit of " +
                      std::to_string(limit));
  return static_cast<int>(count);
}

MpcResult runMpc(TranscribedNlp& nlp, NlpSolver& solver, const MpcSettings& settings,
                 const std::vector<std::shared_ptr<MpcHook>>& hooks, const MpcObserver& observer,
                 const std::atomic<bool>* stop_flag) {
  const OcpProblem& problem = nlp.problem();
  const double dt = problem.horizon.dt;
  const int apply = settings.apply_intervals;
  const int iterations = mpcIterationCount(settings, dt);
  auto ctx = std::make_unique<Context>(nlp);
  for (auto& h : hooks) h->onStart(*ctx);

  MpcResult result;
  PrimalDual warm, fallback;  // the next start, and the shifted last good plan
  bool have_warm = false;
  int fallback_streak = 0;  // consecutive iterations run on the last good plan
  const int nz = problem.layout.knotSize();
  const int nx = problem.layout.numStates();
  std::vector<std::vector<double>> executed(apply, std::vector<double>(nz));
  std::vector<double> times(apply), x_next(nx), z(nz), residual;
  const std::vector<TranscribedNlp::InitialStateRow> initial_rows = nlp.initialStateRows();
  using FirstPlan = MpcSettings::FirstPlanFallback;
  const bool hold = settings.first_plan_fallback == FirstPlan::Rest;
  const bool feasible_mode = settings.first_plan_fallback == FirstPlan::FeasibleIterate;
  PrimalDual rest;      // the held initial guess (first_plan_fallback: rest)
  PrimalDual feasible;  // a failed solve's feasible iterate (feasible_iterate, before a plan)
  bool have_plan = false;
  if (hold) {
    rest = restPlan(nlp);
    fallback = rest;
  }

  for (int it = 0; it < iterations; ++it) {
    if (stop_flag && stop_flag->load()) {
      result.interrupted = true;
      break;
    }
    MpcIterationRecord rec;
    rec.index = it;
    rec.t = nlp.startTime();
    const auto t0 = std::chrono::steady_clock::now();
    SolveResult sol = solver.solve(nlp, have_warm ? &warm : nullptr);
    rec.solve_time_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    rec.solver_iterations = sol.iterations;
    rec.eval_time_s = sol.eval_time_s;
    rec.linear_solver_time_s = sol.linear_solver_time_s;
    rec.linearizations = sol.linearizations;
    rec.qp_iterations = sol.qp_iterations;
    rec.factorization_time_s = sol.factorization_time_s;
    rec.softened_rows = static_cast<int>(sol.softened_rows.size());
    if (!sol.softened_rows.empty()) {
      rec.softened_violation = sol.softened_rows.front().violation;
      rec.softened_worst = nlp.constraintName(sol.softened_rows.front().row);
    }
    rec.status = sol.status;
    rec.message = sol.message;
    rec.objective = sol.objective;
    if (sol.status == SolveStatus::Interrupted) {
      result.interrupted = true;
      result.iterations.push_back(rec);
      break;
    }
    // A failed solve does not end the run: continue on the shifted last good plan.
    const PrimalDual* plan = &sol.solution;
    const bool failed = !solveSucceeded(sol.status);
    // When a failed solve may run its freshest feasible iterate: until a solve
    // succeeds, or when the failures in a row would otherwise run the fallback down.
    const int after_failures = settings.feasible_iterate_after_failures;
    const bool feasible_iterate_allowed =
        have_plan ? after_failures > 0 && fallback_streak + 1 >= after_failures : feasible_mode;
    if (sol.status == SolveStatus::MaxIterations && settings.accept_unconverged_violation >= 0 &&
        !sol.solution.x.empty() &&
        nlp.maxViolation(sol.solution.x.data()).value <= settings.accept_unconverged_violation) {
      rec.applied_unconverged = true;
    } else if (failed && feasible_iterate_allowed &&
               sol.last_feasible_x.size() == sol.solution.x.size() &&
               nlp.maxViolation(sol.last_feasible_x.data()).value <=
                   MpcSettings::kFeasibleTolerance) {
      feasible.x = sol.last_feasible_x;
      plan = &feasible;
      rec.applied_unconverged = true;
    } else if (failed && (have_warm || hold)) {
      plan = &fallback;
      rec.used_fallback = true;
    } else if (failed) {
      // Nothing to run: the failed iterate may violate the dynamics.
      result.plan_exhausted = true;
      result.message =
          "MPC iteration " + std::to_string(it) + ": the solve failed (" +
          solveStatusName(sol.status) + ")" + (feasible_mode ? " with no feasible iterate" : "") +
          " and there is no plan to fall back on; the run stops (allow the first solve more "
          "iterations" +
          (feasible_mode ? "" : ", or set mpc.first_plan_fallback: rest or feasible_iterate") + ")";
      result.iterations.push_back(rec);
      break;
    }
    const bool holding = rec.used_fallback && !have_plan && hold;
    // A plan of the solver's own: a converged one, or one accepted unconverged.
    have_plan = have_plan || (!rec.used_fallback && plan != &feasible);
    const bool resume = (rec.used_fallback || plan == &feasible) && settings.resume_unconverged &&
                        sol.status == SolveStatus::MaxIterations &&
                        sol.solution.x.size() == plan->x.size();
    if (plan->x.empty())
      throw Error("MPC iteration " + std::to_string(it) + ": the solver returned no point");
    // Holding the rest plan never runs out of knots.
    fallback_streak = rec.used_fallback && !holding ? fallback_streak + 1 : 0;
    // The good plan has N intervals; after s fallbacks this iteration would run
    // its knots s*apply .. and start the next from knot (s+1)*apply.
    if ((fallback_streak + 1) * apply > problem.horizon.intervals) {
      result.plan_exhausted = true;
      result.message = "MPC iteration " + std::to_string(it) + ": " +
                       std::to_string(fallback_streak) +
                       " solves in a row failed and the last good plan (" +
                       std::to_string(problem.horizon.intervals) +
                       " intervals) has no planned knots left; the run stops";
      result.iterations.push_back(rec);
      break;
    }
    for (int k = 0; k < apply; ++k) {
      nlp.knotVector(plan->x.data(), k, executed[k].data());
      times[k] = nlp.knotTime(plan->x.data(), k);
    }
    ctx->solution_ = plan->x;
    ctx->iteration_ = it;
    ctx->time_ = rec.t + apply * dt;
    result.iterations.push_back(rec);
    for (auto& h : hooks) h->onIteration(*ctx, rec);
    if (observer) observer(executed, times, rec, *ctx);

    nlp.knotVector(plan->x.data(), apply, z.data());
    std::copy(z.begin(), z.begin() + nx, x_next.begin());
    fallback = holding ? rest : nlp.shift(*plan, apply);
    // While the robot is held its state is the one the stopped search started
    // from: continue that search as it is.
    warm = resume ? (holding ? sol.solution : nlp.shift(sol.solution, apply)) : fallback;
    have_warm = true;
    nlp.setStartTime(rec.t + apply * dt);
    nlp.setInitialState(x_next.data());
    // The shifted initial-state multipliers are the old first knot's costate;
    // stationarity at the new first knot fixes them (the rows are g = x_i).
    if (warm.hasMultipliers() && stationarityResidual(nlp, warm, &residual) >= 0)
      for (const auto& r : initial_rows)
        warm.lambda[static_cast<size_t>(r.row)] -= residual[static_cast<size_t>(r.variable)];
  }
  return result;
}

}  // namespace ocelot
