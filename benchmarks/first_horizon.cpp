// The cold first horizon of a walking config solved by each solver in turn,
// in one process, and what its iterations cost: time per iteration, the
// factorisations (ms and GFlop/s), the evaluations, and the ratio of the
// solvers. Also whether the plan makes a step, as the LynxFirstHorizon test
// checks.
//
//   bench_first_horizon [--repeat N] [--solvers a,b] [CONFIG] [key=value ...]
//
// CONFIG defaults to examples/icub_walking.yaml (its URDF from
// $OCELOT_ICUB_URDF, else ../shared/robots/iCubGazeboV2_5); the solvers
// default to ipopt,riccati_ipm, each selected by solver.plugin=NAME (a config
// keeps each solver's settings in its block, see docs/getting-started.md).
// Each solver solves N times (default 3); the medians are printed.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "ocelot/walking/metrics.hpp"
#include "ocelot/walking/resources.hpp"

namespace {

double median(std::vector<double> v) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]);
}

struct Run {
  ocelot::SolveResult result;
  int steps = 0;
  double advance = 0.0;
};

Run solveOnce(const std::string& file, const std::vector<std::string>& sets,
              const std::string& solver) {
  ocelot::PluginRegistry registry;
  ocelot::Config c = ocelot::loadConfig(file);
  for (const auto& s : sets) ocelot::applyOverride(c, s);
  ocelot::applyOverride(c, "solver.plugin=" + solver);
  ocelot::Setup s = ocelot::buildSetup(c, registry);
  auto nlp = s.transcription->transcribe(s.problem);
  Run run;
  run.result = s.solver->solve(*nlp, nullptr);
  // The plan's steps, as the walking metrics count them.
  ocelot::walking::KnotTable table;
  const ocelot::VariableLayout& L = s.problem->layout;
  for (int i = 0; i < L.knotSize(); ++i) table.names.push_back(L.componentName(i));
  std::vector<double> z(L.knotSize());
  for (int k = 0; k < nlp->numKnots(); ++k) {
    nlp->knotVector(run.result.solution.x.data(), k, z.data());
    table.time.push_back(nlp->knotTime(run.result.solution.x.data(), k));
    table.rows.push_back(z);
  }
  ocelot::walking::MetricsSettings settings;
  settings.mass = s.resources.get<ocelot::walking::RobotResource>("robot", "bench")->mass();
  const ocelot::walking::WalkingMetrics m = ocelot::walking::computeMetrics(table, settings);
  run.steps = static_cast<int>(m.steps.size());
  for (const auto& step : m.steps) run.advance = std::max(run.advance, step.advance_m);
  return run;
}

std::vector<std::string> split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  std::string item;
  while (std::getline(ss, item, ',')) out.push_back(item);
  return out;
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 3;
  std::vector<std::string> solvers = {"ipopt", "riccati_ipm"};
  std::string config;
  std::vector<std::string> sets;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--repeat" && i + 1 < argc) {
      repeat = std::atoi(argv[++i]);
      if (repeat < 1 || repeat > 100) {
        std::fprintf(stderr, "bench_first_horizon: --repeat takes 1 to 100\n");
        return 2;
      }
    } else if (a == "--solvers" && i + 1 < argc) {
      solvers = split(argv[++i]);
    } else if (a.find('=') != std::string::npos) {
      sets.push_back(a);
    } else if (config.empty()) {
      config = a;
    } else {
      std::fprintf(
          stderr,
          "usage: bench_first_horizon [--repeat N] [--solvers a,b] [CONFIG] [key=value ...]\n");
      return 2;
    }
  }
  if (config.empty()) {
    config = std::string(OCELOT_SOURCE_DIR) + "/examples/icub_walking.yaml";
    const char* urdf = std::getenv("OCELOT_ICUB_URDF");
    sets.insert(sets.begin(), std::string("robot.urdf=") +
                                  (urdf ? urdf
                                        : std::string(OCELOT_SOURCE_DIR) +
                                              "/../shared/robots/iCubGazeboV2_5/model.urdf"));
  }
  std::printf("first horizon of %s, %d solve(s) per solver, medians\n", config.c_str(), repeat);
  std::printf("%-12s %6s %9s %10s %8s %10s %9s %9s %10s %11s %6s\n", "solver", "iters", "solve s",
              "ms/iter", "factors", "ms/factor", "Mflop/f", "GFlop/s", "eval ms", "objective",
              "steps");
  std::vector<double> per_iter(solvers.size()), total(solvers.size());
  for (size_t si = 0; si < solvers.size(); ++si) {
    std::vector<double> it, tm, fac, facms, mflop, gflops, eval, obj, steps;
    std::string status;
    for (int r = 0; r < repeat; ++r) {
      Run run;
      try {
        run = solveOnce(config, sets, solvers[si]);
      } catch (const std::exception& e) {
        std::fprintf(stderr, "bench_first_horizon: %s: %s\n", solvers[si].c_str(), e.what());
        return 1;
      }
      const ocelot::SolveResult& res = run.result;
      status = ocelot::solveStatusName(res.status);
      it.push_back(res.iterations);
      tm.push_back(res.solve_time_s);
      fac.push_back(res.factorizations);
      if (res.factorizations > 0 && res.factorization_time_s >= 0) {
        facms.push_back(1e3 * res.factorization_time_s / res.factorizations);
        if (res.linear_solver_flops > 0) {
          mflop.push_back(1e-6 * res.linear_solver_flops / res.factorizations);
          gflops.push_back(1e-9 * res.linear_solver_flops / res.factorization_time_s);
        }
      }
      eval.push_back(1e3 * res.eval_time_s);
      obj.push_back(res.objective);
      steps.push_back(run.steps);
    }
    per_iter[si] = median(tm) / std::max(1.0, median(it));
    total[si] = median(tm);
    std::printf("%-12s %6.0f %9.3f %10.2f %8.0f %10.2f %9.1f %9.2f %10.1f %11.3f %6.0f  %s\n",
                solvers[si].c_str(), median(it), median(tm), 1e3 * per_iter[si], median(fac),
                median(facms), median(mflop), median(gflops), median(eval), median(obj),
                median(steps), status.c_str());
  }
  for (size_t si = 1; si < solvers.size(); ++si)
    std::printf("%s / %s: time per iteration %.3f, solve time %.3f\n", solvers[si].c_str(),
                solvers[0].c_str(), per_iter[si] / per_iter[0], total[si] / total[0]);
  return 0;
}
