// Tests specific to the `ipopt` solver plugin: option typing, limited-memory
// Hessian, interruption.
#include <dlfcn.h>
#include <gtest/gtest.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <cctype>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <iterator>
#include <regex>
#include <sstream>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "ocelot/error.hpp"
#include "solver_fixture.hpp"

namespace ocelot::test {
namespace {

class IpoptTest : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!hasSolver("ipopt")) GTEST_SKIP() << "the ipopt plugin is not built";
  }
  // The ConfigError message for building ipopt with `yaml`, or "" if it builds.
  static std::string configError(const std::string& yaml) {
    try {
      makeSolver("ipopt", yaml);
    } catch (const ConfigError& e) {
      std::cout << "refused " << yaml << ":\n  " << e.what() << "\n";
      return e.what();
    }
    return "";
  }
};

TEST_F(IpoptTest, UnknownOptionSuggestsClosest) {
  const std::string msg = configError("{options: {max_itr: 10}}");
  EXPECT_NE(msg.find("max_itr"), std::string::npos) << msg;
  EXPECT_NE(msg.find("did you mean 'max_iter'"), std::string::npos) << msg;
}

TEST_F(IpoptTest, OptionOfWrongTypeIsRefused) {
  std::string msg = configError("{options: {max_iter: many}}");
  EXPECT_NE(msg.find("max_iter"), std::string::npos) << msg;
  EXPECT_NE(msg.find("integer"), std::string::npos) << msg;
  msg = configError("{options: {max_iter: 2.5}}");
  EXPECT_NE(msg.find("integer"), std::string::npos) << msg;
  msg = configError("{options: {tol: fast}}");
  EXPECT_NE(msg.find("'tol' takes a number"), std::string::npos) << msg;
  msg = configError("{options: {tol: -1}}");
  EXPECT_NE(msg.find("> 0"), std::string::npos) << msg;
  msg = configError("{options: {mu_strategy: quick}}");
  EXPECT_NE(msg.find("adaptive"), std::string::npos) << msg;
  msg = configError("{options: {tol: [1, 2]}}");
  EXPECT_NE(msg.find("not a list"), std::string::npos) << msg;
}

// ma77/ma86/ma97 without libhsl.so make Ipopt 3.11 abort the process: they
// must be refused when the solver is built.
TEST_F(IpoptTest, UnavailableLinearSolverIsRefusedAtConfigTime) {
  for (const char* yaml : {"{options: {linear_solver: ma97}}", "{options: {linear_solver: ma27}}",
                           "{options: {linear_solver: pardiso}}"}) {
    const std::string msg = configError(yaml);
    if (msg.empty()) continue;  // this machine has the library
    EXPECT_NE(msg.find("use linear_solver: mumps"), std::string::npos) << msg;
  }
  EXPECT_EQ(configError("{options: {linear_solver: mumps}}"), "");
}

TEST_F(IpoptTest, TypedOptionsAreApplied) {
  EXPECT_EQ(configError("{options: {max_iter: 3, tol: 1e-9, mu_strategy: adaptive, "
                        "nlp_scaling_max_gradient: 100, acceptable_iter: 2}}"),
            "");
  auto solver = makeSolver("ipopt", "{options: {max_iter: 3}}");
  Hs071 nlp;
  const SolveResult r = solver->solve(nlp, nullptr);
  EXPECT_EQ(r.status, SolveStatus::MaxIterations) << r.message;
  EXPECT_EQ(r.iterations, 3);
  EXPECT_EQ(r.solution.x.size(), 4u);
}

TEST_F(IpoptTest, LimitedMemoryHessianSolvesHs071WithoutCallingHessian) {
  for (const char* yaml :
       {"{hessian: limited-memory}", "{options: {hessian_approximation: limited-memory}}"}) {
    auto solver = makeSolver("ipopt", yaml);
    EXPECT_FALSE(solver->capabilities().uses_exact_hessian) << yaml;
    Hs071 nlp;
    const SolveResult r = solver->solve(nlp, nullptr);
    expectOptimum(nlp, r);
    EXPECT_EQ(nlp.hessian_calls, 0) << yaml;
  }
  EXPECT_TRUE(makeSolver("ipopt")->capabilities().uses_exact_hessian);
}

TEST_F(IpoptTest, ExactHessianModeRefusesAnNlpWithoutHessian) {
  Hs071 nlp;
  nlp.exact_hessian = false;
  const SolveResult r = makeSolver("ipopt")->solve(nlp, nullptr);
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(r.message.find("limited-memory"), std::string::npos) << r.message;
  EXPECT_EQ(nlp.objective_calls, 0);
  expectOptimum(nlp, makeSolver("ipopt", "{hessian: limited-memory}")->solve(nlp, nullptr));
  EXPECT_EQ(nlp.hessian_calls, 0);
}

TEST_F(IpoptTest, ExactHessianIsEvaluated) {
  auto solver = makeSolver("ipopt");
  Hs071 nlp;
  expectOptimum(nlp, solver->solve(nlp, nullptr));
  EXPECT_GT(nlp.hessian_calls, 0);
}

TEST_F(IpoptTest, RequestStopFromCallbackInterrupts) {
  auto solver = makeSolver("ipopt");
  BoundedRosenbrock nlp;
  nlp.on_objective = [&](int calls) {
    if (calls == 3) solver->requestStop();
  };
  const SolveResult r = solver->solve(nlp, nullptr);
  EXPECT_EQ(r.status, SolveStatus::Interrupted) << r.message;
  EXPECT_LE(r.iterations, 3);
  EXPECT_EQ(r.solution.x.size(), 2u);
  // The next solve is not affected by the earlier request.
  nlp.on_objective = nullptr;
  expectOptimum(nlp, solver->solve(nlp, nullptr));
}

TEST_F(IpoptTest, RequestStopFromAnotherThreadInterrupts) {
  auto solver = makeSolver("ipopt");
  BoundedRosenbrock nlp;
  std::atomic<bool> solving{false}, stop_sent{false};
  // The third objective evaluation waits for the other thread's request (no deadline:
  // the stopper always sends it once `solving` is set; ctest's timeout bounds a hang).
  nlp.on_objective = [&](int calls) {
    if (calls != 3) return;
    solving = true;
    while (!stop_sent) std::this_thread::yield();
  };
  std::thread stopper([&] {
    while (!solving) std::this_thread::yield();
    solver->requestStop();
    stop_sent = true;
  });
  const SolveResult r = solver->solve(nlp, nullptr);
  solving = true;  // releases the thread if the solve ended early
  stopper.join();
  EXPECT_TRUE(stop_sent);
  EXPECT_EQ(r.status, SolveStatus::Interrupted) << r.message;
}

TEST_F(IpoptTest, WarmStartReturnsMultipliersAndUsesThem) {
  auto solver = makeSolver("ipopt");
  Hs071 nlp;
  const SolveResult base = solver->solve(nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(base.status));
  ASSERT_EQ(base.solution.lambda.size(), 2u);
  ASSERT_EQ(base.solution.z_lower.size(), 4u);
  ASSERT_EQ(base.solution.z_upper.size(), 4u);
  // x0 sits on its lower bound: its bound multiplier is positive.
  EXPECT_GT(base.solution.z_lower[0], 1e-3);
  // Re-solving the same problem from its own primal-dual optimum is immediate.
  const SolveResult again = solver->solve(nlp, &base.solution);
  std::cout << describe("hs071 cold", base) << "\n"
            << describe("hs071 from optimum", again) << "\n";
  EXPECT_TRUE(solveSucceeded(again.status)) << again.message;
  EXPECT_LT(again.iterations, base.iterations);
}

// The largest bound or constraint violation of `nlp` at x.
double violation(TestNlp& nlp, const std::vector<double>& x) {
  std::vector<double> g(static_cast<size_t>(nlp.m()));
  EXPECT_TRUE(nlp.constraints(x.data(), g.data()));
  double worst = 0.0;
  for (int i = 0; i < nlp.m(); ++i)
    worst = std::max(
        {worst, nlp.g_lower[size_t(i)] - g[size_t(i)], g[size_t(i)] - nlp.g_upper[size_t(i)]});
  for (int i = 0; i < nlp.n(); ++i)
    worst = std::max(
        {worst, nlp.x_lower[size_t(i)] - x[size_t(i)], x[size_t(i)] - nlp.x_upper[size_t(i)]});
  return worst;
}

// A solve keeps its last iterate within constr_viol_tol: at the optimum it is the
// solution; a solve stopped early may still have one; an infeasible problem has none.
TEST_F(IpoptTest, KeepsTheLastFeasibleIterate) {
  // hs071 at its optimum: the kept iterate is the solution (up to Ipopt's 1e-8
  // bound relaxation, which the returned solution drops).
  Hs071 hs071;
  const SolveResult full = makeSolver("ipopt")->solve(hs071, nullptr);
  ASSERT_TRUE(solveSucceeded(full.status));
  ASSERT_EQ(full.last_feasible_x.size(), 4u);
  for (size_t i = 0; i < 4; ++i) EXPECT_NEAR(full.last_feasible_x[i], full.solution.x[i], 1e-6);
  // A QP with linear rows is feasible after Ipopt's first full step, long before
  // it converges: a solve stopped early keeps a feasible iterate.
  ConvexQp qp;
  int stopped_with_one = 0;
  for (int limit = 1; limit <= 4; ++limit) {
    auto bounded = makeSolver(
        "ipopt", "{options: {constr_viol_tol: 1.0e-6, max_iter: " + std::to_string(limit) + "}}");
    const SolveResult r = bounded->solve(qp, nullptr);
    ASSERT_EQ(r.status, SolveStatus::MaxIterations);
    if (r.last_feasible_x.empty()) continue;
    ++stopped_with_one;
    EXPECT_LE(violation(qp, r.last_feasible_x), 1e-6) << "max_iter " << limit;
  }
  std::cout << stopped_with_one << " of 4 stopped solves kept a feasible iterate\n";
  EXPECT_GE(stopped_with_one, 1);
  InfeasibleNlp infeasible;
  EXPECT_TRUE(makeSolver("ipopt")->solve(infeasible, nullptr).last_feasible_x.empty());
  // A feasible start with an active inequality: Ipopt pushes that row's slack off
  // its bound, so its own (slack) infeasibility is 1e-2 while the NLP's is 0. The
  // start is still kept.
  ConvexQp active_start;
  active_start.x0 = {0.75, 0.75, 1.5};
  const SolveResult at_start =
      makeSolver("ipopt", "{options: {max_iter: 0}}")->solve(active_start, nullptr);
  ASSERT_EQ(at_start.status, SolveStatus::MaxIterations);
  ASSERT_EQ(at_start.last_feasible_x.size(), 3u);
  for (size_t i = 0; i < 3; ++i)
    EXPECT_NEAR(at_start.last_feasible_x[i], active_start.x0[i], 1e-12);
}

// max_wall_time (Ipopt 3.14's option, enforced by the plugin on 3.11) stops a
// solve like max_iter, so the MPC driver can resume it; the warm-start value
// applies to warm-started solves only.
TEST_F(IpoptTest, MaxWallTimeStopsTheSolveLikeAnIterationLimit) {
  Hs071 nlp;
  auto solver = makeSolver("ipopt", "{warm_start_options: {max_wall_time: 1.0e-9}}");
  const SolveResult cold = solver->solve(nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(cold.status)) << cold.message;
  const SolveResult warm = solver->solve(nlp, &cold.solution);
  EXPECT_EQ(warm.status, SolveStatus::MaxIterations) << warm.message;
  EXPECT_NE(warm.message.find("max_wall_time"), std::string::npos) << warm.message;
  EXPECT_EQ(warm.iterations, 0);
  ASSERT_EQ(warm.solution.x.size(), cold.solution.x.size());
  for (size_t i = 0; i < cold.solution.x.size(); ++i)
    EXPECT_NEAR(warm.solution.x[i], cold.solution.x[i], 1e-6);
  // Each solve has its own clock, started by the solve: a solve after a pause longer
  // than the limit still converges. hs071 takes ~10 ms: a limit 300 times that leaves
  // the host's load (or a sanitizer) no say in the result.
  auto bounded = makeSolver("ipopt", "{options: {max_wall_time: 3.0}}");
  EXPECT_TRUE(solveSucceeded(bounded->solve(nlp, nullptr).status)) << "solve 0";
  std::this_thread::sleep_for(std::chrono::milliseconds(3100));
  EXPECT_TRUE(solveSucceeded(bounded->solve(nlp, nullptr).status)) << "solve 1";
  std::string msg = configError("{options: {max_wall_time: -1}}");
  EXPECT_NE(msg.find("max_wall_time takes a number of seconds above 0"), std::string::npos) << msg;
  EXPECT_NE(msg.find("options"), std::string::npos) << msg;
  msg = configError("{warm_start_options: {max_wall_time: soon}}");
  EXPECT_NE(msg.find("'soon'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("warm_start_options"), std::string::npos) << msg;
}

// report_multipliers prints, after every iteration, the rows with the largest
// multipliers by name; after the last one they are the solution's multipliers.
TEST_F(IpoptTest, ReportMultipliersNamesTheRowsWithTheLargest) {
  ConvexQp qp;  // multipliers 1.5 (row 0, equality), 1.5 (row 1, active), 0 (row 2)
  // Ipopt's internal multipliers are scaled by the objective factor: the report's are not.
  testing::internal::CaptureStdout();
  const SolveResult r =
      makeSolver("ipopt", "{report_multipliers: 2, options: {obj_scaling_factor: 10}}")
          ->solve(qp, nullptr);
  const std::string out = testing::internal::GetCapturedStdout();
  ASSERT_TRUE(solveSucceeded(r.status)) << r.message;
  std::istringstream lines(out);
  std::string line;
  int reports = 0;
  std::vector<std::pair<double, std::string>> last;
  while (std::getline(lines, line)) {
    if (line.rfind("ipopt iteration ", 0) == 0) {
      EXPECT_NE(line.find("largest multipliers"), std::string::npos) << line;
      ++reports;
      last.clear();
    } else if (line.rfind("  ", 0) == 0) {
      std::istringstream row(line);
      double y = 0;
      row >> y;
      std::string name;
      std::getline(row, name);
      last.emplace_back(y, name.substr(name.find_first_not_of(' ')));
    }
  }
  EXPECT_EQ(reports, r.iterations + 1) << out;  // iteration 0 too
  ASSERT_EQ(last.size(), 2u) << out;
  std::sort(last.begin(), last.end(),
            [](const auto& a, const auto& b) { return a.second < b.second; });
  EXPECT_EQ(last[0].second, "convex_qp row 0");
  EXPECT_EQ(last[1].second, "convex_qp row 1");
  for (int j = 0; j < 2; ++j) {
    EXPECT_NEAR(last[j].first, 1.5, 1e-3);
    EXPECT_NEAR(last[j].first, r.solution.lambda[j], 1e-4 * 1.5);
  }
  // Off by default; a negative count is refused.
  testing::internal::CaptureStdout();
  makeSolver("ipopt")->solve(qp, nullptr);
  EXPECT_EQ(testing::internal::GetCapturedStdout().find("largest multipliers"), std::string::npos);
  EXPECT_NE(configError("{report_multipliers: -1}").find("report_multipliers"), std::string::npos);
}

// Setting one warm-start option keeps the other warm-start defaults.
TEST_F(IpoptTest, WarmStartOptionsAddToTheWarmDefaults) {
  auto solver = makeSolver(
      "ipopt",
      "{print_level: 1, options: {print_user_options: 'yes'}, warm_start_options: {max_iter: 2}}");
  Hs071 nlp;
  const SolveResult base = solver->solve(nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(base.status));
  testing::internal::CaptureStdout();
  const SolveResult warm = solver->solve(nlp, &base.solution);
  const std::string log = testing::internal::GetCapturedStdout();
  EXPECT_LE(warm.iterations, 2);
  const auto userValue = [&](const std::string& name) {
    const size_t at = log.find(" " + name + " = ");
    return at == std::string::npos ? std::string("(not set)")
                                   : log.substr(at + 1, log.find('\n', at + 1) - at - 1);
  };
  std::cout << userValue("max_iter") << "\n" << userValue("mu_init") << "\n";
  EXPECT_NE(userValue("max_iter").find("= 2"), std::string::npos) << log;
  EXPECT_NE(userValue("mu_init").find("= 0.0001"), std::string::npos) << log;
  EXPECT_NE(userValue("warm_start_bound_push").find("= 1e-06"), std::string::npos) << log;
}

// A multi-threaded SCOTCH ordering made walking runs non-reproducible.
TEST_F(IpoptTest, OrderingThreadsSetScotchThreadCount) {
  unsetenv("SCOTCH_PTHREAD_NUMBER");
  makeSolver("ipopt", "{ordering_threads: 0}");
  EXPECT_EQ(std::getenv("SCOTCH_PTHREAD_NUMBER"), nullptr) << "0 leaves the environment alone";
  makeSolver("ipopt");
  const char* by_default = std::getenv("SCOTCH_PTHREAD_NUMBER");
  ASSERT_NE(by_default, nullptr);
  EXPECT_STREQ(by_default, "1");
  makeSolver("ipopt", "{ordering_threads: 3}");
  EXPECT_STREQ(std::getenv("SCOTCH_PTHREAD_NUMBER"), "3");
  EXPECT_NE(configError("{ordering_threads: -1}").find("ordering_threads"), std::string::npos);
  makeSolver("ipopt");
}

// Extended Rosenbrock in `pairs` pairs (nonconvex away from its minimum, all
// ones) plus `linear` variables y in [0, 1] that enter f only as sum y, so the
// Hessian pattern has no diagonal entry for them. Solution x = 1, y = 0, f = 0.
class RosenbrockWithLinearTail final : public SparseNlp {
 public:
  RosenbrockWithLinearTail(int pairs, int linear) : pairs_(pairs), linear_(linear) {
    s_.num_variables = 2 * pairs + linear;
    for (int p = 0; p < pairs; ++p)
      for (const auto& [r, c] : {std::pair{0, 0}, {1, 0}, {1, 1}}) {
        s_.hess_rows.push_back(2 * p + r);
        s_.hess_cols.push_back(2 * p + c);
      }
  }
  const NlpStructure& structure() const override { return s_; }
  void bounds(double* xl, double* xu, double*, double*) const override {
    for (int i = 0; i < s_.num_variables; ++i) {
      xl[i] = i < 2 * pairs_ ? -kInfinity : 0.0;
      xu[i] = i < 2 * pairs_ ? kInfinity : 1.0;
    }
  }
  void initialGuess(double* x) const override {
    for (int i = 0; i < s_.num_variables; ++i)
      x[i] = i >= 2 * pairs_ ? 0.5 : i % 2 ? 2.0 : -0.5;  // d2f/da2 < 0
  }
  bool hasExactHessian() const override { return true; }
  bool objective(const double* x, double& f) override {
    f = 0.0;
    for (int p = 0; p < pairs_; ++p) {
      const double a = x[2 * p], b = x[2 * p + 1];
      f += 100.0 * (b - a * a) * (b - a * a) + (1.0 - a) * (1.0 - a);
    }
    for (int j = 0; j < linear_; ++j) f += x[2 * pairs_ + j];
    return true;
  }
  bool gradient(const double* x, double* g) override {
    for (int p = 0; p < pairs_; ++p) {
      const double a = x[2 * p], b = x[2 * p + 1];
      g[2 * p] = -400.0 * a * (b - a * a) - 2.0 * (1.0 - a);
      g[2 * p + 1] = 200.0 * (b - a * a);
    }
    for (int j = 0; j < linear_; ++j) g[2 * pairs_ + j] = 1.0;
    return true;
  }
  bool constraints(const double*, double*) override { return true; }
  bool jacobian(const double*, double*) override { return true; }
  bool hessian(const double* x, double sigma, const double*, double* h) override {
    for (int p = 0; p < pairs_; ++p) {
      const double a = x[2 * p], b = x[2 * p + 1];
      h[3 * p] = sigma * (1200.0 * a * a - 400.0 * b + 2.0);
      h[3 * p + 1] = sigma * -400.0 * a;
      h[3 * p + 2] = sigma * 200.0;
    }
    return true;
  }
  std::string variableName(int i) const override { return "x[" + std::to_string(i) + "]"; }
  std::string constraintName(int j) const override { return "g[" + std::to_string(j) + "]"; }
  const std::string& lastError() const override { return error_; }

 private:
  int pairs_, linear_;
  NlpStructure s_;
  std::string error_;
};

// Iterations whose step Ipopt perturbed itself (lg(rg) is not '-' in its log).
int iterationsIpoptRegularized(const std::string& log_path) {
  std::ifstream log(log_path);
  std::string line;
  int count = 0;
  while (std::getline(log, line)) {
    std::istringstream columns(line);
    std::vector<std::string> c((std::istream_iterator<std::string>(columns)),
                               std::istream_iterator<std::string>());
    // iter objective inf_pr inf_du lg(mu) ||d|| lg(rg) alpha_du alpha_pr ls
    const bool row = c.size() >= 10 && !c[0].empty() &&
                     std::isdigit(static_cast<unsigned char>(c[0][0])) && c[1] != "iter";
    if (row && c[6] != "-") ++count;
  }
  return count;
}

TEST_F(IpoptTest, CarriedRegularizationKeepsTheSolutionAndSparesIpoptsOwn) {
  // Returns the solve and the iterations Ipopt perturbed itself; `warm` solves
  // again from the first solve's primal-dual point.
  const auto run = [](const std::string& carry, bool warm, int& regularized) {
    // One log per process: two suites may run side by side.
    const std::string log = ::testing::TempDir() + "/ocelot_carry_" + carry +
                            (warm ? "_warm_" : "_") + std::to_string(::getpid()) + ".log";
    auto solver =
        makeSolver("ipopt", "{carry_regularization: " + carry + ", options: {output_file: '" + log +
                                "', file_print_level: 5, tol: 1e-10}}");
    RosenbrockWithLinearTail nlp(10, 3);
    SolveResult r = solver->solve(nlp, nullptr);
    if (warm) {
      PrimalDual start = r.solution;
      for (int i = 0; i < 20; i += 2) start.x[i] = -0.5;  // back into negative curvature
      r = solver->solve(nlp, &start);
    }
    regularized = iterationsIpoptRegularized(log);
    std::cout << describe(carry + (warm ? ", warm" : ""), r) << ", " << regularized
              << " iterations with Ipopt's own perturbation\n";
    return r;
  };
  int plain = 0, always = 0, cold_with_warm_only = 0, warm_plain = 0, warm_carried = 0;
  std::vector<SolveResult> results = {run("off", false, plain), run("always", false, always),
                                      run("warm_starts", false, cold_with_warm_only),
                                      run("off", true, warm_plain),
                                      run("warm_starts", true, warm_carried)};
  for (const SolveResult& r : results) {
    ASSERT_EQ(r.status, SolveStatus::Success) << r.message;
    EXPECT_NEAR(r.objective, 0.0, 1e-7);  // bounds are relaxed by 1e-8
    for (int i = 0; i < 20; ++i) EXPECT_NEAR(r.solution.x[i], 1.0, 1e-5) << i;
    for (int i = 20; i < 23; ++i) EXPECT_NEAR(r.solution.x[i], 0.0, 1e-6) << i;
  }
  ASSERT_GE(plain, 3) << "the problem must make Ipopt perturb its Hessian";
  EXPECT_LT(always, plain);
  EXPECT_EQ(cold_with_warm_only, plain) << "warm_starts must leave a cold solve alone";
  ASSERT_GE(warm_plain, 3) << "the warm start must make Ipopt perturb its Hessian";
  EXPECT_LT(warm_carried, warm_plain);
}

// MUMPS analyses run and skipped in this process so far, from the ipopt plugin.
struct AnalysisCounts {
  long analysed = 0, reused = 0;
};

void expectCounts(const AnalysisCounts& made, long analysed, long reused, const char* what) {
  EXPECT_EQ(made.analysed, analysed) << what;
  EXPECT_EQ(made.reused, reused) << what;
}

// A diagnostic entry point of the loaded ipopt plugin, or nullptr.
void* ipoptPluginSymbol(const char* name) {
  void* plugin = dlopen(OCELOT_BUILD_PLUGIN_DIR "/libocelot_ipopt.so", RTLD_NOW | RTLD_NOLOAD);
  return plugin ? dlsym(plugin, name) : nullptr;
}

AnalysisCounts mumpsAnalyses() {
  using Counter = void (*)(long*, long*);
  static const Counter counter =
      reinterpret_cast<Counter>(ipoptPluginSymbol("ocelot_ipopt_mumps_analysis_counts"));
  AnalysisCounts c;
  if (counter) counter(&c.analysed, &c.reused);
  return c;
}

TEST_F(IpoptTest, ReusesMumpsAnalysisOfAnUnchangedPattern) {
  // Solves `nlp` `cold` times from its initial guess, then `warm` times from
  // the first solution with x pushed away, then `other` once, and returns the
  // MUMPS analyses run and kept meanwhile.
  const auto run = [](const std::string& yaml, TestNlp& nlp, int cold, int warm,
                      TestNlp* other = nullptr) {
    auto solver = makeSolver("ipopt", yaml);
    const AnalysisCounts before = mumpsAnalyses();
    SolveResult first;
    for (int i = 0; i < cold; ++i) {
      first = solver->solve(nlp, nullptr);
      expectOptimum(nlp, first);
    }
    PrimalDual start = first.solution;
    for (double& x : start.x) x += 0.3;
    for (int i = 0; i < warm; ++i) expectOptimum(nlp, solver->solve(nlp, &start));
    if (other) expectOptimum(*other, solver->solve(*other, nullptr));
    const AnalysisCounts after = mumpsAnalyses();
    const AnalysisCounts made{after.analysed - before.analysed, after.reused - before.reused};
    std::cout << yaml << ": " << cold << " cold, " << warm << " warm"
              << (other ? ", another NLP" : "") << ": " << made.analysed << " analysed, "
              << made.reused << " reused\n";
    return made;
  };
  // No permutation or scaling that MUMPS would choose from the values.
  const std::string pattern_only = "{options: {mumps_permuting_scaling: 0, mumps_scaling: 0}";
  Hs071 hs071, other_hs071;
  // By default the analysis is kept from the second warm start on (the first
  // builds Ipopt's objects with the warm-start options).
  const AnalysisCounts by_default = run(pattern_only + "}", hs071, 1, 2);
  ASSERT_GE(by_default.analysed, 1) << "Ipopt's MUMPS calls do not reach the plugin";
  expectCounts(by_default, 2, 1, "default, cold + 2 warm");
  expectCounts(run(pattern_only + "}", hs071, 3, 0), 3, 0, "default, 3 cold");
  const std::string always = pattern_only + ", reuse_analysis: always}";
  expectCounts(run(always, hs071, 3, 0), 1, 2, "always, 3 cold");
  // Ipopt reads the options that choose its algorithm's parts (mu_strategy,
  // ...) only when it builds it: the warm-start options build it anew.
  expectCounts(run(always, hs071, 1, 2), 2, 1, "always, cold + 2 warm");
  expectCounts(run(pattern_only + ", reuse_analysis: off}", hs071, 1, 2), 3, 0, "off");
  // The automatic permutation (7) reads the matrix values: nothing to keep,
  // so every solve builds Ipopt's objects anew and MUMPS analyses.
  expectCounts(
      run("{options: {mumps_permuting_scaling: 7, mumps_scaling: 0}, reuse_analysis: always}",
          hs071, 3, 0),
      3, 0, "permutation from the values");
  // Another NLP object, even of the same pattern, is a fresh solve.
  expectCounts(run(always, hs071, 1, 0, &other_hs071), 2, 0, "another NLP");
}

// A solver that keeps Ipopt's objects between solves (to keep MUMPS's analysis)
// re-optimises; that must take the same steps as a fresh solve from the same start.
TEST_F(IpoptTest, ReoptimisedSolveTakesTheStepsOfAFreshOne) {
  // An analysis that reads the pattern only, so the solver re-optimises and
  // keeps it. SCOTCH orders this small pattern the same each time, so the
  // steps must be the fresh solve's to the bit.
  const std::string options = "options: {mumps_permuting_scaling: 0, mumps_scaling: 0}";
  RosenbrockWithLinearTail nlp(10, 3);
  auto reoptimising = makeSolver("ipopt", "{reuse_analysis: always, " + options + "}");
  const SolveResult cold = reoptimising->solve(nlp, nullptr);
  ASSERT_EQ(cold.status, SolveStatus::Success) << cold.message;
  PrimalDual start = cold.solution;
  for (int i = 0; i < 20; i += 2) start.x[i] = -0.5;
  // Warm twice: the second re-optimises with the warm-start options.
  reoptimising->solve(nlp, &start);
  const AnalysisCounts kept_before = mumpsAnalyses();
  const SolveResult again = reoptimising->solve(nlp, &start);
  EXPECT_EQ(mumpsAnalyses().reused - kept_before.reused, 1) << "the solve did not re-optimise";
  const AnalysisCounts before = mumpsAnalyses();
  const SolveResult fresh =
      makeSolver("ipopt", "{reuse_analysis: off, " + options + "}")->solve(nlp, &start);
  std::cout << describe("re-optimised", again) << "\n" << describe("fresh", fresh) << "\n";
  EXPECT_EQ(mumpsAnalyses().analysed - before.analysed, 1) << "the fresh solve analyses";
  ASSERT_EQ(again.status, SolveStatus::Success) << again.message;
  EXPECT_EQ(again.iterations, fresh.iterations);
  EXPECT_EQ(again.solution.x, fresh.solution.x);
  EXPECT_EQ(again.solution.lambda, fresh.solution.lambda);
  EXPECT_EQ(again.solution.z_lower, fresh.solution.z_lower);
}

// Wall time this thread has spent inside MUMPS so far, from the ipopt plugin
// (0 when Ipopt's calls bypass it).
double mumpsSeconds() {
  using Clock = double (*)();
  static const Clock clock =
      reinterpret_cast<Clock>(ipoptPluginSymbol("ocelot_ipopt_mumps_seconds"));
  return clock ? clock() : 0.0;
}

// Ipopt 3.11 times the restoration phase's linear algebra on another IpoptData
// and the multiplier initialisation outside its PDSystemSolver timer, so a solve
// spent mostly in restoration reported almost none. The reported time is the
// plugin's own clock at dmumps_c over the solve: the same clock as the test's,
// so the two agree exactly, whatever the host's speed or load.
TEST_F(IpoptTest, LinearAlgebraTimeCountsTheRestorationPhase) {
  auto solver = makeSolver("ipopt", "{print_level: 5}");
  for (const bool restoration : {false, true}) {
    SCOPED_TRACE(restoration ? "infeasible (restoration)" : "feasible");
    Hs071 feasible;
    InfeasibleNlp infeasible;
    TestNlp& nlp = restoration ? static_cast<TestNlp&>(infeasible) : feasible;
    testing::internal::CaptureStdout();
    const double before = mumpsSeconds();
    const SolveResult r = solver->solve(nlp, nullptr);
    const double in_mumps = mumpsSeconds() - before;
    const std::string log = testing::internal::GetCapturedStdout();
    // Ipopt's log marks restoration iterations with an `r` after the number.
    const bool entered = std::regex_search(log, std::regex("\n *[0-9]+r "));
    std::cout << solveStatusName(r.status) << ": " << r.iterations << " iterations, MUMPS "
              << in_mumps << " s, reported linear algebra " << r.linear_solver_time_s
              << " s, restoration " << (entered ? "entered" : "not entered") << "\n";
    ASSERT_GT(in_mumps, 0.0) << "Ipopt's MUMPS calls do not reach the plugin";
    EXPECT_EQ(entered, restoration);
    // Differences of one monotone counter: equal up to rounding.
    EXPECT_NEAR(r.linear_solver_time_s, in_mumps, 1e-12 + 1e-12 * in_mumps);
  }
}

TEST_F(IpoptTest, WarmStartOfWrongSizeIsRefused) {
  auto solver = makeSolver("ipopt");
  Hs071 nlp;
  PrimalDual start{{1, 2, 3}, {}, {}, {}};
  const SolveResult r = solver->solve(nlp, &start);
  EXPECT_EQ(r.status, SolveStatus::Failed);
  EXPECT_NE(r.message.find("expected 4"), std::string::npos) << r.message;
}

}  // namespace
}  // namespace ocelot::test
