// Wall time per MPC iteration of a receding-horizon walk, and where it goes:
// NLP function evaluation, linear algebra (KKT factorisations and solves,
// inertia corrections included) and the rest of Ipopt.
//
//   bench_mpc_walking [CONFIG] [key=value ...]
//
// CONFIG defaults to examples/icub_walking.yaml (the paper's 10 s iCub walk);
// its URDF comes from $OCELOT_ICUB_URDF, else ../shared/robots/iCubGazeboV2_5.
// Further arguments are config overrides, e.g. mpc.duration=3.
// Prints every iteration as it finishes, then medians, the 90th percentile and
// the maximum, and ratios against the paper's reference times.
#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"

namespace {

double quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t lo = static_cast<size_t>(pos);
  const size_t hi = std::min(lo + 1, v.size() - 1);
  return v[lo] + (pos - static_cast<double>(lo)) * (v[hi] - v[lo]);
}

struct Series {
  const char* name;
  std::vector<double> values;
};

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string config_path = std::string(OCELOT_SOURCE_DIR) + "/examples/icub_walking.yaml";
    std::vector<std::string> overrides;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a.find('=') != std::string::npos)
        overrides.push_back(a);
      else
        config_path = a;
    }
    ocelot::Config config = ocelot::loadConfig(config_path);
    if (const char* urdf = std::getenv("OCELOT_ICUB_URDF");
        urdf && config_path.find("icub") != std::string::npos)
      ocelot::applyOverride(config, std::string("robot.urdf=") + urdf);
    for (const auto& o : overrides) ocelot::applyOverride(config, o);
    ocelot::PluginRegistry registry;
    registry.loadAll();
    ocelot::Setup setup = ocelot::buildSetup(config, registry);
    if (!setup.has_mpc) {
      std::fprintf(stderr, "%s: no `mpc` section\n", config_path.c_str());
      return 2;
    }
    auto nlp = setup.transcription->transcribe(setup.problem);
    std::printf("%s: %d variables, %d constraints, %.1f s of motion\n", config_path.c_str(),
                nlp->structure().num_variables, nlp->structure().num_constraints,
                setup.mpc.duration);
    std::printf("%4s %7s %9s %6s %7s %7s %7s  %s\n", "it", "t [s]", "wall [s]", "ipopt", "eval%",
                "linalg%", "rest%", "status");
    Series wall{"wall time per MPC iteration [s]", {}}, iters{"Ipopt iterations", {}},
        per_iter{"wall time per Ipopt iteration [s]", {}}, eval{"evaluation share", {}},
        linalg{"linear algebra share", {}}, rest{"rest of Ipopt share", {}};
    Series warm_iters{"Ipopt iterations, warm-started iterations", {}};
    int failures = 0;
    auto observer = [&](const std::vector<std::vector<double>>&, const std::vector<double>&,
                        const ocelot::MpcIterationRecord& r, const ocelot::MpcContext&) {
      const double w = std::max(r.solve_time_s, 1e-12);
      const double la = std::max(0.0, r.linear_solver_time_s);
      wall.values.push_back(r.solve_time_s);
      iters.values.push_back(r.solver_iterations);
      if (r.index > 0) warm_iters.values.push_back(r.solver_iterations);
      per_iter.values.push_back(r.solve_time_s / std::max(1, r.solver_iterations));
      eval.values.push_back(r.eval_time_s / w);
      linalg.values.push_back(la / w);
      rest.values.push_back(std::max(0.0, 1.0 - (r.eval_time_s + la) / w));
      if (!ocelot::solveSucceeded(r.status)) ++failures;
      std::printf("%4d %7.2f %9.3f %6d %6.1f%% %6.1f%% %6.1f%%  %s%s\n", r.index, r.t,
                  r.solve_time_s, r.solver_iterations, 100 * eval.values.back(),
                  100 * linalg.values.back(), 100 * rest.values.back(),
                  ocelot::solveStatusName(r.status), r.used_fallback ? " (fallback)" : "");
      std::fflush(stdout);
    };
    ocelot::runMpc(*nlp, *setup.solver, setup.mpc, setup.hooks, observer, nullptr);
    std::printf("\n%-45s %10s %10s %10s\n", "", "median", "p90", "max");
    for (const Series* s : {&wall, &iters, &warm_iters, &per_iter, &eval, &linalg, &rest})
      std::printf("%-45s %10.3f %10.3f %10.3f\n", s->name, quantile(s->values, 0.5),
                  quantile(s->values, 0.9), quantile(s->values, 1.0));
    const double med = quantile(wall.values, 0.5);
    std::printf("\nfailed iterations: %d of %zu\n", failures, wall.values.size());
    std::printf(
        "ratios: median / target 1 s %.2f; median / real-time 0.1 s %.2f; per Ipopt iteration / "
        "the authors' 0.234 s (MUMPS, L-BFGS) %.2f\n",
        med / 1.0, med / 0.1, quantile(per_iter.values, 0.5) / 0.234);
    return 0;
  } catch (const ocelot::Error& e) {
    std::fprintf(stderr, "bench_mpc_walking: %s\n", e.what());
    return 2;
  }
}
