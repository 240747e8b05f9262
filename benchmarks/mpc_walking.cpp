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
// the maximum, and ratios against the targets and the paper's reference times.
//
//   bench_mpc_walking --summary DIR/summary.json
//
// reports the same numbers for a finished `ocelot run` (its mpc_iterations).
#include <yaml-cpp/yaml.h>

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

// One MPC iteration as the benchmark sees it (from the driver or summary.json).
struct Row {
  int index = 0;
  double t = 0, wall = 0, eval = 0, linalg = -1;
  int ipopt = 0;
  bool success = false, fallback = false;
  std::string status;
};

void printRow(const Row& r) {
  const double w = std::max(r.wall, 1e-12), la = std::max(0.0, r.linalg);
  std::printf("%4d %7.2f %9.3f %6d %6.1f%% %6.1f%% %6.1f%%  %s%s\n", r.index, r.t, r.wall, r.ipopt,
              100 * r.eval / w, 100 * la / w, 100 * std::max(0.0, 1.0 - (r.eval + la) / w),
              r.status.c_str(), r.fallback ? " (fallback)" : "");
  std::fflush(stdout);
}

void printHeader() {
  std::printf("%4s %7s %9s %6s %7s %7s %7s  %s\n", "it", "t [s]", "wall [s]", "ipopt", "eval%",
              "linalg%", "rest%", "status");
}

int summarize(const std::vector<Row>& rows) {
  Series wall{"wall time per MPC iteration [s]", {}}, warm_wall{"wall time, warm-started [s]", {}},
      iters{"Ipopt iterations", {}}, warm_iters{"Ipopt iterations, warm-started", {}},
      per_iter{"wall time per Ipopt iteration [s]", {}}, eval{"evaluation share", {}},
      linalg{"linear algebra share", {}}, rest{"rest of Ipopt share", {}};
  int failures = 0, fallbacks = 0;
  for (const Row& r : rows) {
    const double w = std::max(r.wall, 1e-12), la = std::max(0.0, r.linalg);
    wall.values.push_back(r.wall);
    iters.values.push_back(r.ipopt);
    if (r.index > 0) {
      warm_wall.values.push_back(r.wall);
      warm_iters.values.push_back(r.ipopt);
    }
    per_iter.values.push_back(r.wall / std::max(1, r.ipopt));
    eval.values.push_back(r.eval / w);
    linalg.values.push_back(la / w);
    rest.values.push_back(std::max(0.0, 1.0 - (r.eval + la) / w));
    failures += !r.success;
    fallbacks += r.fallback;
  }
  std::printf("\n%-45s %10s %10s %10s\n", "", "median", "p90", "max");
  for (const Series* s : {&wall, &warm_wall, &iters, &warm_iters, &per_iter, &eval, &linalg, &rest})
    std::printf("%-45s %10.3f %10.3f %10.3f\n", s->name, quantile(s->values, 0.5),
                quantile(s->values, 0.9), quantile(s->values, 1.0));
  const double med = quantile(wall.values, 0.5);
  const double over10 = static_cast<double>(
      std::count_if(wall.values.begin(), wall.values.end(), [](double w) { return w > 10.0; }));
  std::printf("\niterations: %zu; not converged: %d; fallback plans applied: %d; over 10 s: %.0f\n",
              rows.size(), failures, fallbacks, over10);
  std::printf(
      "ratios: median / target 1 s %.2f; max / limit 10 s %.2f; median warm Ipopt iterations / "
      "target 50 %.2f; median / real-time 0.1 s %.2f; per Ipopt iteration / the authors' 0.234 s "
      "(MUMPS, L-BFGS) %.2f\n",
      med / 1.0, quantile(wall.values, 1.0) / 10.0, quantile(warm_iters.values, 0.5) / 50.0,
      med / 0.1, quantile(per_iter.values, 0.5) / 0.234);
  return 0;
}

// The iterations recorded in a run's summary.json (JSON is read as YAML).
std::vector<Row> rowsFromSummary(const std::string& path) {
  const YAML::Node summary = YAML::LoadFile(path);
  const YAML::Node its = summary["mpc_iterations"];
  if (!its || !its.IsSequence() || its.size() == 0)
    throw ocelot::Error(path + ": no mpc_iterations (not an MPC run, or none finished)");
  std::vector<Row> rows;
  for (size_t i = 0; i < its.size(); ++i) {
    const YAML::Node n = its[i];
    Row r;
    r.index = static_cast<int>(i);
    r.t = n["t"].as<double>();
    r.wall = n["solve_time_s"].as<double>();
    r.eval = n["eval_time_s"] ? n["eval_time_s"].as<double>() : 0.0;
    r.linalg = n["linear_solver_time_s"] ? n["linear_solver_time_s"].as<double>() : -1.0;
    r.ipopt = n["solver_iterations"].as<int>();
    r.status = n["status"].as<std::string>();
    r.success = r.status == "success" || r.status == "acceptable";
    r.fallback = n["used_fallback"] && n["used_fallback"].as<bool>();
    rows.push_back(r);
  }
  return rows;
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string config_path = std::string(OCELOT_SOURCE_DIR) + "/examples/icub_walking.yaml";
    std::vector<std::string> overrides;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--summary") {
        if (i + 1 >= argc) throw ocelot::Error("--summary needs a summary.json path");
        const std::vector<Row> rows = rowsFromSummary(argv[++i]);
        std::printf("%s: %zu MPC iterations, %.1f s of motion\n", argv[i], rows.size(),
                    rows.back().t + 0.1);
        printHeader();
        for (const Row& r : rows) printRow(r);
        return summarize(rows);
      }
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
    printHeader();
    std::vector<Row> rows;
    auto observer = [&](const std::vector<std::vector<double>>&, const std::vector<double>&,
                        const ocelot::MpcIterationRecord& r, const ocelot::MpcContext&) {
      Row row;
      row.index = r.index;
      row.t = r.t;
      row.wall = r.solve_time_s;
      row.eval = r.eval_time_s;
      row.linalg = r.linear_solver_time_s;
      row.ipopt = r.solver_iterations;
      row.status = ocelot::solveStatusName(r.status);
      row.success = ocelot::solveSucceeded(r.status);
      row.fallback = r.used_fallback;
      rows.push_back(row);
      printRow(row);
    };
    ocelot::runMpc(*nlp, *setup.solver, setup.mpc, setup.hooks, observer, nullptr);
    return summarize(rows);
  } catch (const ocelot::Error& e) {
    std::fprintf(stderr, "bench_mpc_walking: %s\n", e.what());
    return 2;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "bench_mpc_walking: %s\n", e.what());
    return 2;
  }
}
