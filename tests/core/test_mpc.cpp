// Warm starts, the receding-horizon driver, failures during a run, and
// evaluation faults.
#include <cmath>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "test_support.hpp"

using namespace ocelot;

namespace {

PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry;
    reg->loadAll();
    return reg;
  }();
  return *r;
}

ocelot::Setup load(const std::string& file, const std::vector<std::string>& sets = {}) {
  Config c = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/" + file);
  for (const auto& s : sets) applyOverride(c, s);
  return buildSetup(c, registry());
}

// Delegates to a real solver but reports a failure at chosen calls.
class FailingSolver final : public NlpSolver {
 public:
  FailingSolver(std::shared_ptr<NlpSolver> inner, std::vector<int> fail_at)
      : inner_(std::move(inner)), fail_at_(std::move(fail_at)) {}
  SolverCapabilities capabilities() const override { return inner_->capabilities(); }
  SolveResult solve(SparseNlp& nlp, const PrimalDual* start) override {
    SolveResult r = inner_->solve(nlp, start);
    if (std::find(fail_at_.begin(), fail_at_.end(), calls_++) != fail_at_.end()) {
      r.status = SolveStatus::RestorationFailed;
      r.message = "injected failure";
      for (double& v : r.solution.x) v += 1e3;  // a useless point
    }
    return r;
  }
  void requestStop() override { inner_->requestStop(); }

 private:
  std::shared_ptr<NlpSolver> inner_;
  std::vector<int> fail_at_;
  int calls_ = 0;
};

// Delegates to a real solver and records the stationarity residual of every
// warm start at the first knot's states.
class StartRecordingSolver final : public NlpSolver {
 public:
  explicit StartRecordingSolver(std::shared_ptr<NlpSolver> inner) : inner_(std::move(inner)) {}
  SolverCapabilities capabilities() const override { return inner_->capabilities(); }
  SolveResult solve(SparseNlp& nlp, const PrimalDual* start) override {
    if (start && start->hasMultipliers()) {
      std::vector<double> r;
      EXPECT_GE(stationarityResidual(nlp, *start, &r), 0);
      double first_knot = 0.0, elsewhere = 0.0;
      auto& tn = dynamic_cast<TranscribedNlp&>(nlp);
      for (const auto& row : tn.initialStateRows())
        first_knot = std::max(first_knot, std::abs(r[static_cast<size_t>(row.variable)]));
      for (double v : r) elsewhere = std::max(elsewhere, std::abs(v));
      first_knot_residual.push_back(first_knot);
      max_residual.push_back(elsewhere);
    }
    return inner_->solve(nlp, start);
  }
  void requestStop() override { inner_->requestStop(); }
  std::vector<double> first_knot_residual, max_residual;

 private:
  std::shared_ptr<NlpSolver> inner_;
};

// Runs the driver with the setup's settings and hooks; `executed` counts the
// iterations whose plan was run.
MpcResult runCountingExecuted(TranscribedNlp& nlp, NlpSolver& solver, const ocelot::Setup& s,
                              int& executed) {
  auto observer = [&](const std::vector<std::vector<double>>&, const std::vector<double>&,
                      const MpcIterationRecord&, const MpcContext&) { ++executed; };
  return runMpc(nlp, solver, s.mpc, s.hooks, observer, nullptr);
}

}  // namespace

TEST(WarmStart, InitialStateMultipliersAreReSolvedAfterTheShift) {
  // Without the re-solve the shifted multipliers of the initial-state rows are
  // the old first knot's costate: a stationarity error of about 5 there.
  ocelot::Setup s = load("double_integrator_mpc.yaml", {"mpc.duration=0.25"});
  auto nlp = s.transcription->transcribe(s.problem);
  StartRecordingSolver solver(s.solver);
  MpcResult r = runMpc(*nlp, solver, s.mpc, s.hooks, nullptr, nullptr);
  ASSERT_EQ(r.iterations.size(), 5u);
  ASSERT_EQ(solver.first_knot_residual.size(), 4u);
  for (size_t i = 0; i < solver.first_knot_residual.size(); ++i) {
    EXPECT_LT(solver.first_knot_residual[i], 1e-6) << "warm start " << i;
    // The rest of the shifted point is close to stationary too (the last knot
    // is extrapolated, which the tolerance allows).
    EXPECT_LT(solver.max_residual[i], 1.0) << "warm start " << i;
  }
}

TEST(WarmStart, ShiftedReSolveTakesFewerIterationsThanCold) {
  ocelot::Setup s = load("double_integrator_mpc.yaml");
  auto nlp = s.transcription->transcribe(s.problem);
  SolveResult first = s.solver->solve(*nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(first.status)) << first.message;
  // Shift the problem by one knot: the new initial state is the planned knot 1.
  const auto& L = s.problem->layout;
  std::vector<double> z(L.knotSize());
  nlp->knotVector(first.solution.x.data(), 1, z.data());
  nlp->setStartTime(s.problem->horizon.dt);
  nlp->setInitialState(z.data());
  PrimalDual warm = nlp->shift(first.solution, 1);
  SolveResult warm_solve = s.solver->solve(*nlp, &warm);
  SolveResult cold_solve = s.solver->solve(*nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(warm_solve.status));
  ASSERT_TRUE(solveSucceeded(cold_solve.status));
  std::cout << "cold " << cold_solve.iterations << " iterations, warm " << warm_solve.iterations
            << "\n";
  EXPECT_LT(warm_solve.iterations, cold_solve.iterations);
  EXPECT_NEAR(warm_solve.objective, cold_solve.objective,
              1e-6 * std::max(1.0, std::abs(cold_solve.objective)));
}

TEST(WarmStart, ShiftMovesKnotsAndHoldsTheLast) {
  ocelot::Setup s = load("double_integrator_mpc.yaml");
  auto nlp = s.transcription->transcribe(s.problem);
  const int n = nlp->structure().num_variables;
  PrimalDual p;
  p.x.resize(n);
  for (int i = 0; i < n; ++i) p.x[i] = i;
  PrimalDual q = nlp->shift(p, 2);
  const int stride = s.problem->layout.numStates() + s.problem->layout.numControls();
  const int K = nlp->numKnots();
  // Knot vector: [position, velocity, acceleration (bounded by 5)].
  EXPECT_EQ(q.x[0], p.x[2 * stride]);
  EXPECT_EQ(q.x[1], p.x[2 * stride + 1]);
  EXPECT_EQ(q.x[2], 5.0);  // shifted value clamped to the acceleration bound
  EXPECT_EQ(q.x[(K - 1) * stride + 1], p.x[(K - 1) * stride + 1]);  // last knot held
  EXPECT_EQ(q.x[(K - 2) * stride + 1], p.x[(K - 1) * stride + 1]);
}

TEST(Mpc, RunsTheRecedingHorizonAndConverges) {
  ocelot::Setup s = load("double_integrator_mpc.yaml");
  auto nlp = s.transcription->transcribe(s.problem);
  std::vector<double> times, positions;
  const int pos = s.problem->layout.get("position").offset;
  auto observer = [&](const std::vector<std::vector<double>>& knots, const std::vector<double>& t,
                      const MpcIterationRecord&, const MpcContext&) {
    for (size_t k = 0; k < knots.size(); ++k) {
      times.push_back(t[k]);
      positions.push_back(knots[k][pos]);
    }
  };
  MpcResult r = runMpc(*nlp, *s.solver, s.mpc, s.hooks, observer, nullptr);
  ASSERT_EQ(r.iterations.size(), 40u);
  for (size_t i = 0; i < times.size(); ++i) EXPECT_NEAR(times[i], 0.05 * i, 1e-12);
  EXPECT_NEAR(positions.back(), 1.0, 0.05);  // regulated to the reference
  int warm_iters = 0;
  for (size_t i = 1; i < r.iterations.size(); ++i)
    warm_iters = std::max(warm_iters, r.iterations[i].solver_iterations);
  EXPECT_LE(warm_iters, r.iterations[0].solver_iterations + 5);
}

TEST(Mpc, AFailedIterationIsReportedAndTheRunGoesOnFromTheLastGoodPlan) {
  ocelot::Setup s = load("double_integrator_mpc.yaml", {"mpc.duration=0.5"});
  auto nlp = s.transcription->transcribe(s.problem);
  FailingSolver solver(s.solver, {3});
  const int pos = s.problem->layout.get("position").offset;
  std::vector<double> positions;
  auto observer = [&](const std::vector<std::vector<double>>& knots, const std::vector<double>&,
                      const MpcIterationRecord&,
                      const MpcContext&) { positions.push_back(knots[0][pos]); };
  MpcResult r = runMpc(*nlp, solver, s.mpc, s.hooks, observer, nullptr);
  ASSERT_EQ(r.iterations.size(), 10u);
  EXPECT_EQ(r.iterations[3].status, SolveStatus::RestorationFailed);
  EXPECT_TRUE(r.iterations[3].used_fallback);
  EXPECT_FALSE(r.iterations[4].used_fallback);
  // The executed motion stays continuous: the failed point (+1000) was never applied.
  for (size_t i = 1; i < positions.size(); ++i)
    EXPECT_LT(std::abs(positions[i] - positions[i - 1]), 0.1);
}

// Every solve after the first fails: the run goes on from the last good plan
// while it has planned knots (20 intervals), then stops and says why.
TEST(Mpc, StopsWhenTheLastGoodPlanIsUsedUp) {
  ocelot::Setup s = load("double_integrator_mpc.yaml", {"mpc.duration=2.0"});
  auto nlp = s.transcription->transcribe(s.problem);
  std::vector<int> all;
  for (int i = 1; i < 100; ++i) all.push_back(i);
  FailingSolver solver(s.solver, all);
  int executed = 0;
  MpcResult r = runCountingExecuted(*nlp, solver, s, executed);
  EXPECT_TRUE(r.plan_exhausted);
  std::cout << r.message << "\n";
  EXPECT_NE(r.message.find("no planned knots left"), std::string::npos) << r.message;
  // Iteration 0 and 19 fallbacks run (the next start is knot 20, the plan's last);
  // the 20th fallback would start beyond it.
  EXPECT_EQ(executed, 20);
  ASSERT_EQ(r.iterations.size(), 21u);
  for (size_t i = 1; i < r.iterations.size(); ++i) EXPECT_TRUE(r.iterations[i].used_fallback);
}

// Without a first-plan fallback a failed first solve has nothing to run: the run
// stops rather than execute the failed iterate, and says what to set.
TEST(Mpc, AFailedFirstSolveWithoutAFallbackStopsTheRun) {
  ocelot::Setup s = load("double_integrator_mpc.yaml", {"mpc.duration=0.5"});
  auto nlp = s.transcription->transcribe(s.problem);
  FailingSolver solver(s.solver, {0});
  int executed = 0;
  MpcResult r = runCountingExecuted(*nlp, solver, s, executed);
  EXPECT_TRUE(r.plan_exhausted);
  EXPECT_EQ(executed, 0);
  ASSERT_EQ(r.iterations.size(), 1u);
  EXPECT_EQ(r.iterations[0].status, SolveStatus::RestorationFailed);
  EXPECT_NE(r.message.find("first_plan_fallback"), std::string::npos) << r.message;
}

// Delegates to a real solver and reports its (converged) result as stopped by
// the iteration limit from a chosen call on, optionally without a feasible iterate.
class IterationLimitSolver final : public NlpSolver {
 public:
  IterationLimitSolver(std::shared_ptr<NlpSolver> inner, int from_call,
                       bool keep_feasible_iterate = true)
      : inner_(std::move(inner)), from_call_(from_call), keep_feasible_(keep_feasible_iterate) {}
  SolverCapabilities capabilities() const override { return inner_->capabilities(); }
  SolveResult solve(SparseNlp& nlp, const PrimalDual* start) override {
    SolveResult r = inner_->solve(nlp, start);
    if (calls_++ >= from_call_) {
      r.status = SolveStatus::MaxIterations;
      if (!keep_feasible_) r.last_feasible_x.clear();
    }
    return r;
  }
  void requestStop() override { inner_->requestStop(); }

 private:
  std::shared_ptr<NlpSolver> inner_;
  int from_call_;
  bool keep_feasible_;
  int calls_ = 0;
};

TEST(Mpc, AFeasibleUnconvergedPlanIsAppliedOnlyWhenAllowed) {
  for (const bool allow : {false, true}) {
    std::vector<std::string> sets = {"mpc.duration=0.25"};
    if (allow) sets.push_back("mpc.accept_unconverged_violation=1e-6");
    ocelot::Setup s = load("double_integrator_mpc.yaml", sets);
    auto nlp = s.transcription->transcribe(s.problem);
    IterationLimitSolver solver(s.solver, 1);
    MpcResult r = runMpc(*nlp, solver, s.mpc, s.hooks, nullptr, nullptr);
    ASSERT_EQ(r.iterations.size(), 5u);
    EXPECT_FALSE(r.iterations[0].applied_unconverged);
    for (size_t i = 1; i < r.iterations.size(); ++i) {
      EXPECT_EQ(r.iterations[i].status, SolveStatus::MaxIterations);
      EXPECT_EQ(r.iterations[i].applied_unconverged, allow) << i;
      EXPECT_EQ(r.iterations[i].used_fallback, !allow) << i;
    }
  }
  Config bad = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/double_integrator_mpc.yaml");
  applyOverride(bad, "mpc.accept_unconverged_violation=-1");
  try {
    buildSetup(bad, registry());
    FAIL() << "a negative accept_unconverged_violation was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("accept_unconverged_violation"), std::string::npos)
        << e.what();
  }
}

// Delegates to a real solver; at chosen calls it stops after one iteration,
// reporting the iteration limit with an infeasible iterate (x + 0.01).
class TruncatingSolver final : public NlpSolver {
 public:
  TruncatingSolver(std::shared_ptr<NlpSolver> inner, std::vector<int> truncate_at)
      : inner_(std::move(inner)), truncate_at_(std::move(truncate_at)) {}
  SolverCapabilities capabilities() const override { return inner_->capabilities(); }
  SolveResult solve(SparseNlp& nlp, const PrimalDual* start) override {
    starts.push_back(start ? start->x : std::vector<double>());
    SolveResult r = inner_->solve(nlp, start);
    if (std::find(truncate_at_.begin(), truncate_at_.end(), calls_++) != truncate_at_.end()) {
      r.status = SolveStatus::MaxIterations;
      for (double& v : r.solution.x) v += 0.01;
      iterates.push_back(r.solution.x);
    }
    return r;
  }
  void requestStop() override { inner_->requestStop(); }
  std::vector<std::vector<double>> starts, iterates;

 private:
  std::shared_ptr<NlpSolver> inner_;
  std::vector<int> truncate_at_;
  int calls_ = 0;
};

// resume_unconverged: after a fallback from an iteration-limit stop, the next
// start is the shifted unconverged iterate; the executed plan is the fallback.
TEST(Mpc, ResumeUnconvergedWarmStartsFromTheStoppedIterate) {
  for (const bool resume : {false, true}) {
    std::vector<std::string> sets = {"mpc.duration=0.3"};
    if (resume) sets.push_back("mpc.resume_unconverged=true");
    ocelot::Setup s = load("double_integrator_mpc.yaml", sets);
    auto nlp = s.transcription->transcribe(s.problem);
    TruncatingSolver solver(s.solver, {1});
    MpcResult r = runMpc(*nlp, solver, s.mpc, s.hooks, nullptr, nullptr);
    ASSERT_EQ(r.iterations.size(), 6u);
    ASSERT_EQ(solver.iterates.size(), 1u);
    EXPECT_TRUE(r.iterations[1].used_fallback);
    const PrimalDual iterate{solver.iterates[0], {}, {}, {}};
    const std::vector<double> shifted = nlp->shift(iterate, 1).x;
    const std::vector<double>& next = solver.starts[2];
    ASSERT_EQ(next.size(), shifted.size());
    double gap = 0;
    for (size_t i = 0; i < next.size(); ++i) gap = std::max(gap, std::abs(next[i] - shifted[i]));
    if (resume)
      EXPECT_LT(gap, 1e-12) << "the next start is the shifted stopped iterate";
    else
      EXPECT_GT(gap, 1e-3) << "without resume the next start is the shifted last good plan";
    EXPECT_FALSE(r.iterations[2].used_fallback);
  }
  Config bad = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/double_integrator_mpc.yaml");
  applyOverride(bad, "mpc.resume_unconverged=maybe");
  try {
    buildSetup(bad, registry());
    FAIL() << "resume_unconverged: maybe was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("resume_unconverged"), std::string::npos) << e.what();
  }
}

// first_plan_fallback: rest: until a solve succeeds, a failed solve holds the robot
// in its initial state (the guess at rest), and with resume_unconverged the
// stopped search continues unshifted.
TEST(Mpc, HoldsTheRestPlanUntilTheFirstSolveSucceeds) {
  ocelot::Setup s =
      load("double_integrator_mpc.yaml",
           {"mpc.duration=0.25", "mpc.first_plan_fallback=rest", "mpc.resume_unconverged=true"});
  auto nlp = s.transcription->transcribe(s.problem);
  TruncatingSolver solver(s.solver, {0, 1});
  const int pos = s.problem->layout.get("position").offset;
  const int vel = s.problem->layout.get("velocity").offset;
  std::vector<double> positions, velocities;
  auto observer = [&](const std::vector<std::vector<double>>& knots, const std::vector<double>&,
                      const MpcIterationRecord&, const MpcContext&) {
    positions.push_back(knots[0][pos]);
    velocities.push_back(knots[0][vel]);
  };
  MpcResult r = runMpc(*nlp, solver, s.mpc, s.hooks, observer, nullptr);
  ASSERT_EQ(r.iterations.size(), 5u);
  EXPECT_FALSE(r.plan_exhausted);
  EXPECT_TRUE(r.iterations[0].used_fallback);
  EXPECT_TRUE(r.iterations[1].used_fallback);
  EXPECT_FALSE(r.iterations[2].used_fallback);
  // The held iterations run the rest, not the truncated iterate (+0.01), so the
  // first converged plan starts from the initial state too.
  for (int i = 0; i < 2; ++i) {
    EXPECT_EQ(positions[size_t(i)], 0.0) << i;
    EXPECT_EQ(velocities[size_t(i)], 0.0) << i;
  }
  EXPECT_NEAR(positions[2], 0.0, 1e-12);
  EXPECT_NEAR(velocities[2], 0.0, 1e-12);
  EXPECT_GT(positions[3], 0.0) << "the first converged plan moves toward the target";
  // Each resumed start is the stopped iterate itself: the state it started from was held.
  ASSERT_EQ(solver.iterates.size(), 2u);
  EXPECT_TRUE(solver.starts[0].empty());
  EXPECT_EQ(solver.starts[1], solver.iterates[0]);
  EXPECT_EQ(solver.starts[2], solver.iterates[1]);
}

// The hold runs the rest plan for as long as the solves fail: it never runs out,
// unlike a last good plan.
TEST(Mpc, HoldingNeverExhaustsAPlan) {
  ocelot::Setup s =
      load("double_integrator_mpc.yaml", {"mpc.duration=1.5", "mpc.first_plan_fallback=rest"});
  auto nlp = s.transcription->transcribe(s.problem);
  std::vector<int> all;
  for (int i = 0; i < 100; ++i) all.push_back(i);
  FailingSolver solver(s.solver, all);
  MpcResult r = runMpc(*nlp, solver, s.mpc, s.hooks, nullptr, nullptr);
  EXPECT_FALSE(r.plan_exhausted) << r.message;
  ASSERT_EQ(r.iterations.size(), 30u);
  for (const auto& it : r.iterations) EXPECT_TRUE(it.used_fallback);
}

TEST(Mpc, HoldNeedsAnInitialGuessThatIsAFeasibleRest) {
  struct Case {
    std::vector<std::string> sets;
    std::vector<std::string> expected;
  };
  const std::vector<Case> cases = {
      // The guess moves: position 0.5 at knots >= 1, while the state starts at 0.
      {{"bounds.position.initial_guess=[0.5]"}, {"at rest", "position", "knot 1"}},
      // At rest but infeasible: the acceleration guess violates the dynamics.
      {{"bounds.acceleration.initial_guess=[1]"}, {"feasible rest", "violates"}},
      {{"mpc.first_plan_fallback=sometimes"},
       {"first_plan_fallback must be none, rest or feasible_iterate"}},
  };
  for (const Case& c : cases) {
    std::vector<std::string> sets = c.sets;
    sets.push_back("mpc.duration=0.1");
    if (c.sets[0].rfind("mpc.", 0) != 0) sets.push_back("mpc.first_plan_fallback=rest");
    try {
      ocelot::Setup s = load("double_integrator_mpc.yaml", sets);
      auto nlp = s.transcription->transcribe(s.problem);
      runMpc(*nlp, *s.solver, s.mpc, s.hooks, nullptr, nullptr);
      FAIL() << c.sets[0] << " was accepted";
    } catch (const ConfigError& e) {
      for (const std::string& piece : c.expected)
        EXPECT_NE(std::string(e.what()).find(piece), std::string::npos) << e.what();
    }
  }
}

// first_plan_fallback: feasible_iterate: until a solve succeeds, a failed solve
// runs its last feasible iterate (here the converged point the truncation hides),
// the next solve resumes from the stopped iterate, and without a feasible iterate
// or any plan the run stops and says why.
TEST(Mpc, AFailedFirstSolveRunsItsLastFeasibleIterate) {
  ocelot::Setup s = load("double_integrator_mpc.yaml",
                         {"mpc.duration=0.2", "mpc.first_plan_fallback=feasible_iterate",
                          "mpc.resume_unconverged=true"});
  auto nlp = s.transcription->transcribe(s.problem);
  TruncatingSolver solver(s.solver, {0, 1});
  std::vector<std::vector<double>> first_knots;
  auto observer = [&](const std::vector<std::vector<double>>& knots, const std::vector<double>&,
                      const MpcIterationRecord&, const MpcContext& ctx) {
    if (first_knots.empty()) {
      first_knots = knots;
      std::vector<double> z(knots[0].size());
      nlp->knotVector(ctx.solution().data(), 1, z.data());
      first_knots.push_back(z);
    }
  };
  MpcResult r = runMpc(*nlp, solver, s.mpc, s.hooks, observer, nullptr);
  ASSERT_EQ(r.iterations.size(), 4u) << r.message;
  EXPECT_FALSE(r.plan_exhausted);
  // Until a solve succeeds each failed one runs its own freshest feasible iterate.
  for (int i = 0; i < 2; ++i) {
    EXPECT_TRUE(r.iterations[size_t(i)].applied_unconverged) << i;
    EXPECT_FALSE(r.iterations[size_t(i)].used_fallback) << i;
  }
  EXPECT_FALSE(r.iterations[2].applied_unconverged);
  // The applied plan is feasible (not the +0.01 iterate): its initial knot is the state.
  EXPECT_NEAR(first_knots[0][0], 0.0, 1e-9);
  // The next start is the stopped iterate, shifted.
  const std::vector<double> shifted = nlp->shift({solver.iterates[0], {}, {}, {}}, 1).x;
  ASSERT_EQ(solver.starts[1].size(), shifted.size());
  double gap = 0;
  for (size_t i = 0; i < shifted.size(); ++i)
    gap = std::max(gap, std::abs(solver.starts[1][i] - shifted[i]));
  EXPECT_LT(gap, 1e-12);
}

// mpc.feasible_iterate_after_failures: K: the K-th failed solve in a row runs
// the freshest feasible iterate of its search instead of the fallback plan, and
// the count starts again; without it every failure runs the fallback plan.
TEST(Mpc, TheKthFailureInARowRunsItsLastFeasibleIterate) {
  for (const int k : {0, 3}) {
    std::vector<std::string> sets = {"mpc.duration=0.3", "mpc.resume_unconverged=true"};
    if (k > 0) sets.push_back("mpc.feasible_iterate_after_failures=" + std::to_string(k));
    ocelot::Setup s = load("double_integrator_mpc.yaml", sets);
    auto nlp = s.transcription->transcribe(s.problem);
    TruncatingSolver solver(s.solver, {1, 2, 3, 4});
    double applied_violation = -1;  // of the plan run at the third failure
    auto observer = [&](const std::vector<std::vector<double>>&, const std::vector<double>&,
                        const MpcIterationRecord& record, const MpcContext& ctx) {
      if (record.index == 3) applied_violation = nlp->maxViolation(ctx.solution().data()).value;
    };
    MpcResult r = runMpc(*nlp, solver, s.mpc, s.hooks, observer, nullptr);
    ASSERT_EQ(r.iterations.size(), 6u) << r.message;
    if (k > 0) {  // the feasible iterate, not the stopped (+0.01) one
      EXPECT_GE(applied_violation, 0.0);
      EXPECT_LT(applied_violation, MpcSettings::kFeasibleTolerance);
    }
    EXPECT_FALSE(r.plan_exhausted);
    for (size_t i = 1; i <= 4; ++i) {
      const bool feasible_plan = k > 0 && i == 3;
      EXPECT_EQ(r.iterations[i].applied_unconverged, feasible_plan) << "k " << k << " it " << i;
      EXPECT_EQ(r.iterations[i].used_fallback, !feasible_plan) << "k " << k << " it " << i;
    }
    EXPECT_FALSE(r.iterations[5].used_fallback);
  }
  for (const std::string bad : {"-1", "1.5", "[3]"}) {
    Config c = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/double_integrator_mpc.yaml");
    applyOverride(c, "mpc.feasible_iterate_after_failures=" + bad);
    try {
      buildSetup(c, registry());
      FAIL() << "feasible_iterate_after_failures " << bad << " was accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("feasible_iterate_after_failures"), std::string::npos)
          << e.what();
    }
  }
}

TEST(Mpc, WithoutAFeasibleIterateTheFirstFailureStopsTheRun) {
  ocelot::Setup s = load("double_integrator_mpc.yaml",
                         {"mpc.duration=0.2", "mpc.first_plan_fallback=feasible_iterate"});
  auto nlp = s.transcription->transcribe(s.problem);
  IterationLimitSolver solver(s.solver, 0, /*keep_feasible_iterate=*/false);
  int executed = 0;
  MpcResult r = runCountingExecuted(*nlp, solver, s, executed);
  EXPECT_TRUE(r.plan_exhausted);
  EXPECT_EQ(executed, 0);
  ASSERT_EQ(r.iterations.size(), 1u);
  EXPECT_NE(r.message.find("no feasible iterate"), std::string::npos) << r.message;
}

TEST(Faults, NaNNamesThePluginAndKnot) {
  ocelot::Setup s = load("double_integrator.yaml", {"horizon.intervals=10"});
  auto nlp = s.transcription->transcribe(s.problem);
  std::vector<double> x(nlp->structure().num_variables, 0.5);
  x[3 * 3 + 2] = NAN;  // acceleration at knot 3
  double f = 0;
  EXPECT_FALSE(nlp->objective(x.data(), f));
  EXPECT_NE(nlp->lastError().find("plugin 'effort'"), std::string::npos) << nlp->lastError();
  EXPECT_NE(nlp->lastError().find("knot 3"), std::string::npos) << nlp->lastError();
  std::vector<double> g(nlp->structure().num_constraints);
  EXPECT_FALSE(nlp->constraints(x.data(), g.data()));
  EXPECT_NE(nlp->lastError().find("interval 2"), std::string::npos) << nlp->lastError();
  EXPECT_NE(nlp->lastError().find("plugin 'double_integrator'"), std::string::npos)
      << nlp->lastError();
  // The solver ends with a status and the message, never a crash.
  SolveResult r = s.solver->solve(*nlp, nullptr);
  EXPECT_TRUE(solveSucceeded(r.status));  // the initial guess is finite
}

TEST(Faults, FailedSolveNamesTheWorstConstraint) {
  // Unreachable: position 1 in 1 s with |u| <= 1 is infeasible (needs |u| >= 4).
  ocelot::Setup s =
      load("double_integrator.yaml", {"horizon.intervals=20", "dynamics.0.acceleration_bound=1"});
  auto nlp = s.transcription->transcribe(s.problem);
  SolveResult r = s.solver->solve(*nlp, nullptr);
  EXPECT_FALSE(solveSucceeded(r.status));
  auto v = nlp->maxViolation(r.solution.x.data());
  EXPECT_GT(v.value, 1e-3);
  EXPECT_TRUE(v.where.find("plugin 'final_") != std::string::npos ||
              v.where.find("integrator defect") != std::string::npos)
      << v.where;
  EXPECT_NE(v.where.find("knot"), std::string::npos) << v.where;
}

namespace {
// Moves the tracking reference once the position is close to it: the way the
// walking step state machine moves the centroid target.
class StepReference final : public MpcHook {
 public:
  void onIteration(MpcContext& ctx, const MpcIterationRecord&) override {
    std::vector<double> z(ctx.problem().layout.knotSize());
    ctx.nlp().knotVector(ctx.solution().data(), 1, z.data());
    const double position = z[ctx.problem().layout.get("position").offset];
    const double target = ctx.parameter("tracking", "reference")[0];
    if (std::abs(position - target) < 0.05) {
      ctx.setParameter("tracking", "reference", {target + 1.0});
      ++moves;
      ctx.publish("moves", std::to_string(moves));
    }
  }
  std::string progress() const override { return "moves " + std::to_string(moves); }
  int moves = 0;
};
}  // namespace

TEST(Mpc, HooksUpdateReferencesBetweenIterations) {
  ocelot::Setup s = load("double_integrator_mpc.yaml", {"mpc.duration=4.0"});
  auto nlp = s.transcription->transcribe(s.problem);
  auto hook = std::make_shared<StepReference>();
  double last_position = 0;
  std::string published;
  auto observer = [&](const std::vector<std::vector<double>>& knots, const std::vector<double>&,
                      const MpcIterationRecord&, const MpcContext& ctx) {
    last_position = knots[0][s.problem->layout.get("position").offset];
    for (const auto& [k, v] : ctx.published())
      if (k == "moves") published = v;
  };
  MpcResult r = runMpc(*nlp, *s.solver, s.mpc, {hook}, observer, nullptr);
  EXPECT_EQ(r.iterations.size(), 80u);
  EXPECT_GE(hook->moves, 1);
  EXPECT_EQ(published, std::to_string(hook->moves));
  EXPECT_GT(last_position, 1.2);  // it followed the moved reference beyond the first target
  EXPECT_THROW(s.problem->component("tracking").setRuntimeParameter("reference", {1, 2}),
               ConfigError);
}

// A duration whose iteration count does not fit an int (or is no count at all) is an error
// of the driver itself, not a wrapped count and a "success" of 0 iterations.
TEST(Mpc, ADurationOfTooManyOrNoIterationsIsAnError) {
  ocelot::Setup s = load("double_integrator_mpc.yaml");
  auto nlp = s.transcription->transcribe(s.problem);
  const double dt = s.problem->horizon.dt;  // 0.05 s, apply_intervals 1
  struct Case {
    double duration;
    const char* expected;
  };
  for (const Case& c : {Case{1e12, "more than the limit of 1000000"},
                        Case{107374182.4, "more than the limit"},  // 2^31 iterations
                        Case{kInf, "must be a finite number of seconds, not inf"},
                        Case{std::nan(""), "must be a finite number of seconds"},
                        Case{0.01, "gives no iteration"}, Case{-1.0, "gives no iteration"}}) {
    MpcSettings settings = s.mpc;
    settings.duration = c.duration;
    expectErrorContaining<ConfigError>([&] { mpcIterationCount(settings, dt); },
                                       {"mpc: ", c.expected});
    expectErrorContaining<ConfigError>(
        [&] { runMpc(*nlp, *s.solver, settings, s.hooks, nullptr, nullptr); },
        {"mpc: ", c.expected});
  }
  MpcSettings settings = s.mpc;
  settings.duration = 0.1;
  EXPECT_EQ(mpcIterationCount(settings, dt), 2);
  settings.max_iterations = MpcSettings::kMaxRunIterations + 1;
  expectErrorContaining<ConfigError>([&] { mpcIterationCount(settings, dt); }, {"max_iterations"});
}

// Real-time iterations (riccati_ipm): after the converged first solve, each MPC
// iteration is one linearisation and a budget of QP iterations; every plan
// meets the dynamics and the initial state, none fails, the budget holds, and
// the regulation reaches its reference as the converged MPC does.
TEST(Mpc, RealTimeIterationsMeetTheDynamicsWithinTheirBudget) {
  ocelot::Setup s = load("double_integrator_mpc.yaml",
                         {"solver={plugin: riccati_ipm, warm_start: {real_time_iterations: true, "
                          "rti_qp_iterations: 4}}"});
  auto nlp = s.transcription->transcribe(s.problem);
  const int pos = s.problem->layout.get("position").offset;
  const int acc = s.problem->layout.get("acceleration").offset;
  double last_position = 0.0, largest_acceleration = 0.0;
  double worst_dynamics = 0.0;
  auto observer = [&](const std::vector<std::vector<double>>& knots, const std::vector<double>&,
                      const MpcIterationRecord&, const MpcContext& ctx) {
    last_position = knots.back()[pos];
    largest_acceleration = std::max(largest_acceleration, std::abs(knots.back()[acc]));
    // The applied plan satisfies every defect and the initial state.
    auto& tn = const_cast<MpcContext&>(ctx).nlp();
    const NlpStructure& st = tn.structure();
    std::vector<double> g(st.num_constraints), gl(st.num_constraints), gu(st.num_constraints),
        xl(st.num_variables), xu(st.num_variables);
    ASSERT_TRUE(tn.constraints(ctx.solution().data(), g.data()));
    tn.bounds(xl.data(), xu.data(), gl.data(), gu.data());
    const StageStructure& stages = *tn.stageStructure();
    for (const auto& interval : stages.intervals)
      for (int j = interval.defect_rows.begin; j < interval.defect_rows.end(); ++j)
        worst_dynamics = std::max(worst_dynamics, std::abs(g[j]));
  };
  MpcResult r = runMpc(*nlp, *s.solver, s.mpc, s.hooks, observer, nullptr);
  ASSERT_EQ(r.iterations.size(), 40u);
  EXPECT_TRUE(solveSucceeded(r.iterations[0].status));
  for (size_t i = 1; i < r.iterations.size(); ++i) {
    const MpcIterationRecord& rec = r.iterations[i];
    EXPECT_EQ(rec.status, SolveStatus::RealTimeIteration) << i << ": " << rec.message;
    EXPECT_EQ(rec.linearizations, 1) << i;
    EXPECT_GE(rec.qp_iterations, 1) << i;
    EXPECT_LE(rec.qp_iterations, 4) << i;
    EXPECT_FALSE(rec.used_fallback) << i;
  }
  EXPECT_LT(worst_dynamics, 1e-8);
  EXPECT_NEAR(last_position, 1.0, 0.05);
  EXPECT_LE(largest_acceleration, 5.0 + 1e-6);  // the bound holds
}
