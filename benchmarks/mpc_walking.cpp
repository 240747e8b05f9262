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
// When the run reports its executed steps (the walking_steps hook), both modes
// also print them and whether they alternate feet.
//
//   bench_mpc_walking --repeat N [CONFIG] [key=value ...]
//
// runs the walk N times, each in a fresh process (SCOTCH's random state moves on
// within one, so a second walk in the same process takes another path), and
// prints one line per run, how many runs met each wall-time target (and made at
// least 4 alternating steps), and whether all runs took the same path (Ipopt
// iterations and status of every MPC iteration) and made the same steps. The
// host's noise is then measured, not guessed: a wall-time deadline that stops a
// solve on a slow host changes the path, and the steps say whether it mattered.
#include <sys/wait.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <string>
#include <vector>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "ocelot/walking/metrics.hpp"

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

using ocelot::walking::Step;  // as the walking_steps hook reports it (summary.json's `steps`)

// A run: its MPC iterations and, when a hook reports them, its executed steps.
struct Walk {
  std::vector<Row> rows;
  bool reports_steps = false;
  std::vector<Step> steps;
};

std::vector<Step> stepsFromList(const YAML::Node& list, const std::string& where) {
  if (!list.IsSequence()) throw ocelot::Error(where + ": `steps` is not a list");
  std::vector<Step> steps;
  for (size_t i = 0; i < list.size(); ++i) {
    const YAML::Node n = list[i];
    const std::string at = where + ": steps[" + std::to_string(i) + "]";
    if (!n["foot"] || !n["liftoff_time"] || !n["touchdown_time"] || !n["advance_m"])
      throw ocelot::Error(at + " lacks foot, liftoff_time, touchdown_time or advance_m");
    steps.push_back({n["foot"].as<std::string>(), n["liftoff_time"].as<double>(),
                     n["touchdown_time"].as<double>(), n["advance_m"].as<double>()});
  }
  return steps;
}

// ", alternating" or ", not alternating"; nothing for fewer than two steps.
const char* alternationLabel(const std::vector<Step>& steps) {
  if (steps.size() < 2) return "";
  return ocelot::walking::stepsAlternate(steps) ? ", alternating" : ", not alternating";
}

void printSteps(const Walk& w) {
  if (!w.reports_steps) return;
  std::printf("steps: %zu%s", w.steps.size(), alternationLabel(w.steps));
  for (size_t i = 0; i < w.steps.size(); ++i) {
    const Step& s = w.steps[i];
    std::printf("%s %s %.2f-%.2f s %+.1f cm", i ? "," : ":", s.foot.c_str(), s.liftoff_time,
                s.touchdown_time, 100 * s.advance_m);
  }
  std::printf("\n");
}

bool sameSteps(const Walk& a, const Walk& b) {
  if (a.steps.size() != b.steps.size()) return false;
  for (size_t i = 0; i < a.steps.size(); ++i)
    if (a.steps[i].foot != b.steps[i].foot ||
        std::abs(a.steps[i].liftoff_time - b.steps[i].liftoff_time) > 1e-6 ||
        std::abs(a.steps[i].touchdown_time - b.steps[i].touchdown_time) > 1e-6)
      return false;
  return true;
}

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

// What one run's targets and reports are judged on.
struct RunStats {
  double median = 0, p90 = 0, max = 0, warm_max = 0, per_ipopt_iteration = 0;
  int over_10s = 0, failures = 0, warm_iterations = 0;
};

RunStats runStats(const std::vector<Row>& rows) {
  std::vector<double> wall, warm_wall, per_iter;
  RunStats s;
  for (const Row& r : rows) {
    wall.push_back(r.wall);
    if (r.index > 0) {
      warm_wall.push_back(r.wall);
      s.warm_iterations += r.ipopt;
    }
    per_iter.push_back(r.wall / std::max(1, r.ipopt));
    s.over_10s += r.wall > 10.0;
    s.failures += !r.success;
  }
  s.median = quantile(wall, 0.5);
  s.p90 = quantile(wall, 0.9);
  s.max = quantile(wall, 1.0);
  s.warm_max = quantile(warm_wall, 1.0);
  s.per_ipopt_iteration = quantile(per_iter, 0.5);
  return s;
}

int summarize(const Walk& walk) {
  const std::vector<Row>& rows = walk.rows;
  Series wall{"wall time per MPC iteration [s]", {}}, warm_wall{"wall time, warm-started [s]", {}},
      iters{"Ipopt iterations", {}}, warm_iters{"Ipopt iterations, warm-started", {}},
      per_iter{"wall time per Ipopt iteration [s]", {}}, eval{"evaluation share", {}},
      linalg{"linear algebra share", {}}, rest{"rest of Ipopt share", {}};
  int fallbacks = 0;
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
    fallbacks += r.fallback;
  }
  std::printf("\n%-45s %10s %10s %10s\n", "", "median", "p90", "max");
  for (const Series* s : {&wall, &warm_wall, &iters, &warm_iters, &per_iter, &eval, &linalg, &rest})
    std::printf("%-45s %10.3f %10.3f %10.3f\n", s->name, quantile(s->values, 0.5),
                quantile(s->values, 0.9), quantile(s->values, 1.0));
  const RunStats st = runStats(rows);
  std::printf("\niterations: %zu; not converged: %d; fallback plans applied: %d; over 10 s: %d\n",
              rows.size(), st.failures, fallbacks, st.over_10s);
  std::printf(
      "ratios: median / target 1 s %.2f; max / limit 10 s %.2f; median warm Ipopt iterations / "
      "target 50 %.2f; median / real-time 0.1 s %.2f; per Ipopt iteration / the authors' 0.234 s "
      "(MUMPS, L-BFGS) %.2f\n",
      st.median / 1.0, st.max / 10.0, quantile(warm_iters.values, 0.5) / 50.0, st.median / 0.1,
      st.per_ipopt_iteration / 0.234);
  printSteps(walk);
  return 0;
}

// The path of a run: each MPC iteration's Ipopt iterations and status.
bool samePath(const std::vector<Row>& a, const std::vector<Row>& b) {
  if (a.size() != b.size()) return false;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i].ipopt != b[i].ipopt || a[i].status != b[i].status) return false;
  return true;
}

int summarizeRepeats(const std::vector<Walk>& runs) {
  const bool steps = runs[0].reports_steps;
  std::printf("\n%4s %9s %9s %9s %13s %9s %10s %10s %9s%s\n", "run", "median", "p90", "max",
              "warm max", "over 10s", "per Ipopt", "warm Ipopt", "failed", steps ? "  steps" : "");
  int median_met = 0, max_met = 0, steps_met = 0;
  bool same = true, same_steps = true;
  for (size_t i = 0; i < runs.size(); ++i) {
    const RunStats s = runStats(runs[i].rows);
    std::printf("%4zu %9.3f %9.3f %9.3f %13.3f %9d %10.4f %10d %9d", i + 1, s.median, s.p90, s.max,
                s.warm_max, s.over_10s, s.per_ipopt_iteration, s.warm_iterations, s.failures);
    if (steps) std::printf("  %zu%s", runs[i].steps.size(), alternationLabel(runs[i].steps));
    std::printf("\n");
    median_met += s.median < 1.0;
    max_met += s.over_10s == 0;
    steps_met += runs[i].steps.size() >= 4 && ocelot::walking::stepsAlternate(runs[i].steps);
    same = same && samePath(runs[0].rows, runs[i].rows);
    same_steps = same_steps && sameSteps(runs[0], runs[i]);
  }
  const int n = static_cast<int>(runs.size());
  std::printf("\nmedian under 1 s: %d of %d runs; no iteration over 10 s: %d of %d runs\n",
              median_met, n, max_met, n);
  if (steps)
    std::printf(
        "at least 4 alternating steps: %d of %d runs; the same steps (feet, lift-off and "
        "touch-down times) in all: %s\n",
        steps_met, n, same_steps ? "yes" : "no");
  std::printf("same path in all %d runs (Ipopt iterations and status per MPC iteration): %s\n", n,
              same ? "yes" : "no");
  return 0;
}

// A run as lines of text, for a child process to hand to its parent: one per
// row, then, when the run reports steps, "steps " and their JSON (as the hook
// publishes it).
std::string serialize(const Walk& w) {
  std::ostringstream o;
  o.precision(17);
  for (const Row& r : w.rows)
    o << r.index << ' ' << r.t << ' ' << r.wall << ' ' << r.eval << ' ' << r.linalg << ' '
      << r.ipopt << ' ' << r.success << ' ' << r.fallback << ' ' << r.status << '\n';
  if (w.reports_steps) o << "steps " << ocelot::walking::stepsJson(w.steps) << '\n';
  return o.str();
}

Walk deserialize(const std::string& text) {
  Walk w;
  std::istringstream lines(text);
  for (std::string line; std::getline(lines, line);) {
    if (line.rfind("steps ", 0) == 0) {
      w.reports_steps = true;
      w.steps = stepsFromList(YAML::Load(line.substr(6)), "a repeated run's steps");
    } else {
      std::istringstream in(line);
      Row r;
      in >> r.index >> r.t >> r.wall >> r.eval >> r.linalg >> r.ipopt >> r.success >> r.fallback >>
          r.status;
      if (!in) throw ocelot::Error("a repeated run sent a malformed row: " + line);
      w.rows.push_back(r);
    }
  }
  return w;
}

// The iterations and steps recorded in a run's summary.json (JSON is read as YAML).
Walk walkFromSummary(const std::string& path) {
  const YAML::Node summary = YAML::LoadFile(path);
  const YAML::Node its = summary["mpc_iterations"];
  if (!its || !its.IsSequence() || its.size() == 0)
    throw ocelot::Error(path + ": no mpc_iterations (not an MPC run, or none finished)");
  Walk walk;
  if (const YAML::Node steps = summary["steps"]) {
    walk.reports_steps = true;
    walk.steps = stepsFromList(steps, path);
  }
  std::vector<Row>& rows = walk.rows;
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
    r.success = ocelot::solveStatusNameSucceeded(r.status);
    r.fallback = n["used_fallback"] && n["used_fallback"].as<bool>();
    rows.push_back(r);
  }
  return walk;
}

// One walk: loads the plugins, builds the config and runs the receding horizon,
// printing each iteration as it finishes.
Walk runWalk(const std::string& config_path, const std::vector<std::string>& overrides) {
  ocelot::Config config = ocelot::loadConfig(config_path);
  if (const char* urdf = std::getenv("OCELOT_ICUB_URDF");
      urdf && config_path.find("icub") != std::string::npos)
    ocelot::applyOverride(config, std::string("robot.urdf=") + urdf);
  for (const auto& o : overrides) ocelot::applyOverride(config, o);
  ocelot::PluginRegistry registry;
  registry.loadAll();
  ocelot::Setup setup = ocelot::buildSetup(config, registry);
  if (!setup.has_mpc) throw ocelot::Error(config_path + ": no `mpc` section");
  auto nlp = setup.transcription->transcribe(setup.problem);
  std::printf("%s: %d variables, %d constraints, %.1f s of motion\n", config_path.c_str(),
              nlp->structure().num_variables, nlp->structure().num_constraints, setup.mpc.duration);
  printHeader();
  Walk walk;
  std::string steps_json;  // the steps a hook published after the latest iteration
  auto observer = [&](const std::vector<std::vector<double>>&, const std::vector<double>&,
                      const ocelot::MpcIterationRecord& r, const ocelot::MpcContext& ctx) {
    for (const auto& [key, value] : ctx.published())
      if (key == "steps") steps_json = value;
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
    walk.rows.push_back(row);
    printRow(row);
  };
  ocelot::runMpc(*nlp, *setup.solver, setup.mpc, setup.hooks, observer, nullptr);
  if (!steps_json.empty()) {
    walk.reports_steps = true;
    walk.steps = stepsFromList(YAML::Load(steps_json), config_path + " (published steps)");
  }
  return walk;
}

// The same walk in a child process; its rows come back through a pipe. A child
// that fails has printed why; the parent stops with its exit code.
Walk runWalkInChild(const std::string& config_path, const std::vector<std::string>& overrides) {
  int fds[2];
  if (pipe(fds) != 0) throw ocelot::Error("pipe() failed for a repeated run");
  std::fflush(stdout);
  const pid_t pid = fork();
  if (pid < 0) throw ocelot::Error("fork() failed for a repeated run");
  if (pid == 0) {
    close(fds[0]);
    int code = 0;
    try {
      const std::string text = serialize(runWalk(config_path, overrides));
      if (write(fds[1], text.data(), text.size()) != static_cast<ssize_t>(text.size())) code = 2;
    } catch (const std::exception& e) {
      std::fprintf(stderr, "bench_mpc_walking: %s\n", e.what());
      code = 2;
    }
    std::fflush(stdout);
    close(fds[1]);
    _exit(code);
  }
  close(fds[1]);
  std::string text;
  char buffer[4096];
  for (ssize_t got; (got = read(fds[0], buffer, sizeof buffer)) > 0;) text.append(buffer, got);
  close(fds[0]);
  int status = 0;
  waitpid(pid, &status, 0);
  if (!WIFEXITED(status) || WEXITSTATUS(status) != 0)
    throw ocelot::Error("a repeated run failed (see above)");
  return deserialize(text);
}

}  // namespace

int main(int argc, char** argv) {
  try {
    std::string config_path = std::string(OCELOT_SOURCE_DIR) + "/examples/icub_walking.yaml";
    std::vector<std::string> overrides;
    int repeat = 1;
    for (int i = 1; i < argc; ++i) {
      const std::string a = argv[i];
      if (a == "--summary") {
        if (i + 1 >= argc) throw ocelot::Error("--summary needs a summary.json path");
        const Walk walk = walkFromSummary(argv[++i]);
        std::printf("%s: %zu MPC iterations, %.1f s of motion\n", argv[i], walk.rows.size(),
                    walk.rows.back().t + 0.1);
        printHeader();
        for (const Row& r : walk.rows) printRow(r);
        return summarize(walk);
      }
      if (a == "--repeat") {
        const std::string value = i + 1 < argc ? argv[++i] : "";
        char* end = nullptr;
        const long n = std::strtol(value.c_str(), &end, 10);
        if (value.empty() || *end != '\0' || n < 1 || n > 100)
          throw ocelot::Error("--repeat needs a number of runs from 1 to 100, got '" + value + "'");
        repeat = static_cast<int>(n);
      } else if (a.find('=') != std::string::npos) {
        overrides.push_back(a);
      } else {
        config_path = a;
      }
    }
    if (repeat == 1) return summarize(runWalk(config_path, overrides));
    std::vector<Walk> runs;
    for (int r = 0; r < repeat; ++r) {
      std::printf("\n--- run %d of %d\n", r + 1, repeat);
      runs.push_back(runWalkInChild(config_path, overrides));
      summarize(runs.back());
    }
    return summarizeRepeats(runs);
  } catch (const ocelot::Error& e) {
    std::fprintf(stderr, "bench_mpc_walking: %s\n", e.what());
    return 2;
  } catch (const YAML::Exception& e) {
    std::fprintf(stderr, "bench_mpc_walking: %s\n", e.what());
    return 2;
  }
}
