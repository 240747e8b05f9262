// The example problems reach their known optima with every applicable
// integrator x solver combination, enumerated from the registry.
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

struct Case {
  std::string integrator, solver;
};
void PrintTo(const Case& c, std::ostream* os) {
  *os << c.integrator << " x " << c.solver;
}

std::vector<Case> combinations() {
  std::vector<Case> out;
  for (const PluginClass* i : registry().classes(PluginKind::Integrator))
    for (const PluginClass* s : registry().classes(PluginKind::Solver))
      out.push_back({i->name, s->name});
  return out;
}

// Grid and solver settings per combination: first-order Euler needs a finer
// grid; dense-gradient solvers need a coarse one.
struct ExampleRun {
  SolveResult result;
  std::unique_ptr<TranscribedNlp> nlp;
  ocelot::Setup setup;
  bool skipped = false;
  std::string why;
};

ExampleRun solve(const std::string& file, const Case& c, int intervals) {
  ExampleRun run;
  Config config = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/" + file);
  applyOverride(config, "integrator.plugin=" + c.integrator);
  applyOverride(config, "solver.plugin=" + c.solver);
  applyOverride(config, "horizon.intervals=" + std::to_string(intervals));
  if (c.solver != "ipopt") config.root["solver"].remove("options");
  // SLSQP stalls ("more than iter SQP iterations") on the Goddard rocket with a
  // tighter objective tolerance; 1e-9 converges to the optimum.
  if (c.solver == "nlopt" && file == "goddard.yaml")
    applyOverride(config, "solver.ftol_rel=1.0e-9");
  if (c.solver == "nlopt") applyOverride(config, "solver.xtol_rel=1.0e-12");
  if (c.integrator == "cvodes" && c.solver == "ipopt") {
    // CVODES gives no second derivatives: Ipopt runs limited-memory, which
    // needs looser tolerances and many iterations on the Goddard rocket.
    applyOverride(config, "solver.hessian=limited-memory");
    applyOverride(config,
                  "solver.options={tol: 1.0e-6, max_iter: 6000, acceptable_tol: 1.0e-4, "
                  "acceptable_iter: 10}");
  }
  // Euler holds u0 over the interval: sum the cost with the matching rule.
  if (c.integrator == "euler") applyOverride(config, "transcription.quadrature=left_rectangle");
  try {
    run.setup = buildSetup(config, registry());
  } catch (const ConfigError& e) {
    // The core refuses an exact-Hessian-only solver with an integrator that has
    // none (cvodes), explaining why: nothing to solve.
    if (std::string(e.what()).find("provides no second derivatives") == std::string::npos) throw;
    run.skipped = true;
    run.why = e.what();
    return run;
  }
  run.nlp = run.setup.transcription->transcribe(run.setup.problem);
  const auto cap = run.setup.solver->capabilities();
  if (cap.max_variables >= 0 && run.nlp->structure().num_variables > cap.max_variables) {
    run.skipped = true;
    run.why = "too large for " + c.solver;
    return run;
  }
  run.result = run.setup.solver->solve(*run.nlp, nullptr);
  return run;
}

// Grids fine enough for 1e-3: the trapezoidal cost quadrature of u^2 errs by
// 24 h^2 on the double integrator; first-order Euler needs far finer grids,
// which dense-gradient solvers then refuse through their capabilities.
// NLopt's SLSQP stops with "more than iter SQP iterations" on some Goddard
// grids (an NLopt limitation); these grids converge.
int intervalsFor(const Case& c, bool goddard) {
  if (c.integrator == "euler") return goddard ? 1000 : 4000;
  if (goddard && c.integrator == "cvodes" && c.solver == "ipopt") return 10;
  if (goddard && c.integrator == "rk4" && c.solver == "nlopt") return 30;
  if (c.solver == "nlopt" || c.integrator == "cvodes") return goddard ? 40 : 100;
  return goddard ? 200 : 100;
}

class Examples : public ::testing::TestWithParam<Case> {};

}  // namespace

TEST_P(Examples, DoubleIntegratorReachesTwelve) {
  const Case c = GetParam();
  ExampleRun r = solve("double_integrator.yaml", c, intervalsFor(c, false));
  if (r.skipped) GTEST_SKIP() << r.why;
  ASSERT_TRUE(solveSucceeded(r.result.status))
      << c.integrator << " x " << c.solver << ": " << solveStatusName(r.result.status) << ": "
      << r.result.message << " (objective " << r.result.objective << ", " << r.result.iterations
      << " iterations)";
  EXPECT_NEAR(r.result.objective, 12.0, 12.0 * 1e-3) << c.integrator << " x " << c.solver;
  // u(t) = 6 - 12 t at the middle knot.
  const int mid = r.nlp->numKnots() / 2;
  std::vector<double> z(r.setup.problem->layout.knotSize());
  r.nlp->knotVector(r.result.solution.x.data(), mid, z.data());
  const double t = r.nlp->knotTime(r.result.solution.x.data(), mid);
  const int u = r.setup.problem->layout.get("acceleration").offset;
  EXPECT_NEAR(z[u], 6 - 12 * t, 0.05);
}

TEST_P(Examples, GoddardRocketReachesItsKnownAltitude) {
  const Case c = GetParam();
  ExampleRun r = solve("goddard.yaml", c, intervalsFor(c, true));
  if (r.skipped) GTEST_SKIP() << r.why;
  ASSERT_TRUE(solveSucceeded(r.result.status))
      << c.integrator << " x " << c.solver << ": " << solveStatusName(r.result.status) << ": "
      << r.result.message << " (objective " << r.result.objective << ", " << r.result.iterations
      << " iterations)";
  const double altitude = -r.result.objective;
  EXPECT_NEAR(altitude, 1.0128, 1.0128 * 1e-3) << c.integrator << " x " << c.solver;
}

INSTANTIATE_TEST_SUITE_P(AllCombinations, Examples, ::testing::ValuesIn(combinations()),
                         [](const ::testing::TestParamInfo<Case>& i) {
                           return i.param.integrator + "_" + i.param.solver;
                         });
