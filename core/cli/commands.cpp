#include "commands.hpp"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <iomanip>
#include <iostream>
#include <map>
#include <sstream>

#include "ocelot/conditioning.hpp"
#include "ocelot/config.hpp"
#include "ocelot/derivative_check.hpp"
#include "ocelot/error.hpp"
#include "ocelot/output.hpp"
#include "ocelot/registry.hpp"
#include "ocelot/visual_record.hpp"

namespace fs = std::filesystem;

namespace ocelot::cli {

namespace {

std::atomic<bool> g_stop{false};
std::atomic<int> g_signal{0};  // the first signal that stopped the run
NlpSolver* g_solver = nullptr;

extern "C" void onSignal(int signal) {
  int none = 0;
  g_signal.compare_exchange_strong(none, signal);
  g_stop.store(true);
  if (g_solver) g_solver->requestStop();
}

// SIGINT and SIGTERM stop a run after the iteration under way, with its files complete; a file
// larger than RLIMIT_FSIZE is a write error that names the file, not a kill.
void installSignalHandlers() {
  struct sigaction action {};
  action.sa_handler = onSignal;
  sigemptyset(&action.sa_mask);
  action.sa_flags = SA_RESTART;
  sigaction(SIGINT, &action, nullptr);
  sigaction(SIGTERM, &action, nullptr);
  std::signal(SIGXFSZ, SIG_IGN);
}

// 128 + the signal, as a shell reports a process killed by it: 130 for SIGINT, 143 for SIGTERM.
int interruptedExitCode() {
  const int signal = g_signal.load();
  return 128 + (signal ? signal : SIGINT);
}

std::string interruptionNote() {
  const int signal = g_signal.load();
  if (signal == SIGINT) return "; interrupted by SIGINT";
  if (signal == SIGTERM) return "; interrupted by SIGTERM";
  return signal ? "; interrupted by signal " + std::to_string(signal) : "; interrupted";
}

struct Options {
  std::string config;
  std::string output;
  std::vector<std::string> sets;
  bool json = false, markdown = false, help = false, quiet = false, single_horizon = false,
       conditioning = false;
  uint64_t seed = 42;
};

// Parses the options shared by the commands; unknown options are errors.
Options parse(const std::vector<std::string>& args, const std::vector<std::string>& allowed,
              bool wants_config, const char* command) {
  Options o;
  std::map<std::string, std::string> given;  // single-valued option -> its first use
  auto allowedOpt = [&](const std::string& a) {
    return std::find(allowed.begin(), allowed.end(), a) != allowed.end();
  };
  for (size_t i = 0; i < args.size(); ++i) {
    const std::string& a = args[i];
    auto value = [&]() -> std::string {
      if (i + 1 >= args.size())
        throw ConfigError(std::string(command) + ": " + a + " needs a value");
      return args[++i];
    };
    if (a != "--set" && a != "--help" && allowedOpt(a)) {  // only --set may repeat
      const bool takes_value = a == "--output" || a == "--seed";
      const std::string use = takes_value && i + 1 < args.size() ? a + " " + args[i + 1] : a;
      if (given.count(a))
        throw ConfigError(std::string(command) + ": " + a + " is given twice (" + given[a] +
                          ", then " + use + "); give it once");
      given[a] = use;
    }
    if (a == "--help" || a == "-h") {
      o.help = true;
    } else if (a.rfind("--", 0) == 0 && !allowedOpt(a)) {
      throw ConfigError(std::string(command) + ": unknown option '" + a + "'" + [&] {
        const std::string near = closestMatch(a, allowed);
        return near.empty() ? std::string() : " (did you mean '" + near + "'?)";
      }());
    } else if (a == "--set") {
      o.sets.push_back(value());
    } else if (a == "--output") {
      o.output = value();
    } else if (a == "--json") {
      o.json = true;
    } else if (a == "--markdown") {
      o.markdown = true;
    } else if (a == "--quiet") {
      o.quiet = true;
    } else if (a == "--single-horizon") {
      o.single_horizon = true;
    } else if (a == "--conditioning") {
      o.conditioning = true;
    } else if (a == "--seed") {
      const std::string v = value();
      size_t used = 0;
      try {
        o.seed = std::stoull(v, &used);
      } catch (const std::exception&) {
        used = 0;
      }
      if (used == 0 || used != v.size() || v[0] == '-')
        throw ConfigError(std::string(command) + ": --seed needs a non-negative integer, not '" +
                          v + "'");
    } else if (wants_config && o.config.empty()) {
      o.config = a;
    } else {
      throw ConfigError(std::string(command) + ": unexpected argument '" + a + "'");
    }
  }
  if (!o.help && wants_config && o.config.empty())
    throw ConfigError(std::string(command) + ": missing CONFIG argument (see --help)");
  return o;
}

Config loadWithOverrides(const Options& o) {
  Config c = loadConfig(o.config);
  for (const auto& s : o.sets) applyOverride(c, s);
  return c;
}

// DIR/config.yaml of a run: the config with the --set overrides applied, config_dir naming the
// original file's directory so that relative paths (a URDF, plugin_path) still resolve, and a
// comment saying where it came from. `ocelot run DIR/config.yaml` repeats the run.
std::string runConfigYaml(const Config& c, const Options& o) {
  YAML::Node out(YAML::NodeType::Map);
  out["config_dir"] = fs::absolute(fs::path(c.dir)).lexically_normal().string();
  for (auto it = c.root.begin(); it != c.root.end(); ++it)
    if (it->first.Scalar() != "config_dir") out[it->first.Scalar()] = it->second;
  YAML::Emitter e;
  e << out;
  std::ostringstream os;
  os << "# Written by `ocelot run` (docs/output-formats.md): the config of this run,\n"
     << "# " << fs::absolute(fs::path(o.config)).lexically_normal().string() << ",\n";
  if (o.sets.empty()) {
    os << "# without overrides.";
  } else {
    os << "# with the overrides";
    for (const auto& s : o.sets) os << " --set '" << s << "'";
    os << " applied.";
  }
  os << " Relative paths resolve against config_dir.\n" << e.c_str() << "\n";
  return os.str();
}

// Plugins load on first use (registry.hpp), so a broken library the config does not use does
// not stop it.
void loadPlugins(PluginRegistry& registry, const Config* config) {
  registry.setSearchPath(config ? configPluginDirs(*config) : std::vector<std::string>{});
}

// Exit code 1 when a plugin library could not be loaded, each named on stderr.
int reportLoadFailures(const std::vector<PluginLoadFailure>& failures) {
  for (const auto& f : failures) std::cerr << "ocelot: error: " << f.message << "\n";
  return failures.empty() ? 0 : 1;
}

int reportError(const std::exception& e) {
  std::cerr << "ocelot: error: " << e.what() << "\n";
  return 1;
}

std::string paramDefault(const ParamSpec& p) {
  if (p.required) return "(required)";
  if (p.optional) return "(optional)";
  return p.default_value;
}

std::string paramRange(const ParamSpec& p) {
  std::ostringstream os;
  if (p.min) os << (p.min_exclusive ? "> " : ">= ") << *p.min;
  if (p.max) os << (p.min ? ", " : "") << "<= " << *p.max;
  if (!p.choices.empty()) {
    for (size_t i = 0; i < p.choices.size(); ++i) os << (i ? " | " : "") << p.choices[i];
  }
  if (p.list_size) os << (os.tellp() > 0 ? ", " : "") << *p.list_size << " values";
  return os.str();
}

std::string mdEscape(std::string s) {
  std::string out;
  for (char c : s) {
    if (c == '|')
      out += "\\|";
    else if (c == '\n')
      out += ' ';
    else
      out += c;
  }
  return out;
}

}  // namespace

int cmdPlugins(const std::vector<std::string>& args) {
  try {
    Options o = parse(args, {"--json", "--markdown", "--help"}, false, "plugins");
    if (o.help) {
      std::cout << "usage: ocelot plugins [--json|--markdown]\n\n"
                   "Lists every plugin found on the search path with its kind, name, library,\n"
                   "description and parameter schema. --markdown prints the config reference\n"
                   "(docs/config-reference.md is generated this way). A library that cannot be\n"
                   "loaded is reported on stderr after the listing, and the exit code is 1.\n";
      return 0;
    }
    PluginRegistry registry;
    loadPlugins(registry, nullptr);
    // Every library is listed; the broken ones are reported after the listing, with exit 1.
    const auto failures = registry.loadAllAvailable();
    const auto classes = registry.classes();
    if (o.json) {
      std::cout << "[";
      for (size_t i = 0; i < classes.size(); ++i) {
        const PluginClass& c = *classes[i];
        std::cout << (i ? "," : "") << "\n  {\"kind\": " << jsonEscape(pluginKindName(c.kind))
                  << ", \"name\": " << jsonEscape(c.name)
                  << ", \"library\": " << jsonEscape(c.library)
                  << ", \"description\": " << jsonEscape(c.description) << ", \"parameters\": [";
        const auto& ps = c.schema.params();
        for (size_t j = 0; j < ps.size(); ++j) {
          const ParamSpec& p = ps[j];
          std::cout << (j ? ", " : "") << "{\"name\": " << jsonEscape(p.name)
                    << ", \"type\": " << jsonEscape(paramTypeName(p.type)) << ", \"default\": "
                    << (p.required || p.optional ? "null" : jsonEscape(p.default_value))
                    << ", \"required\": " << (p.required ? "true" : "false")
                    << ", \"range\": " << jsonEscape(paramRange(p))
                    << ", \"doc\": " << jsonEscape(p.doc) << "}";
        }
        std::cout << "]}";
      }
      std::cout << "\n]\n";
      return reportLoadFailures(failures);
    }
    if (o.markdown) {
      std::cout << "# Config reference\n\n"
                   "Generated by `ocelot plugins --markdown` from the plugins' own parameter\n"
                   "schemas; do not edit by hand (a test fails when it is stale).\n"
                   "Config structure: see [getting-started.md](getting-started.md).\n";
      for (auto kind : allPluginKinds()) {
        const auto of_kind = registry.classes(kind);
        if (of_kind.empty()) continue;
        std::cout << "\n## " << pluginKindName(kind) << " plugins\n";
        for (const PluginClass* c : of_kind) {
          std::cout << "\n### `" << c->name << "`\n\n"
                    << c->description << "\n\nLibrary: `"
                    << fs::path(c->library).filename().string() << "`\n\n";
          if (c->schema.params().empty()) {
            std::cout << "No parameters.\n";
            continue;
          }
          std::cout << "| key | type | default | allowed | description |\n"
                       "|---|---|---|---|---|\n";
          for (const auto& p : c->schema.params())
            std::cout << "| `" << p.name << "` | " << paramTypeName(p.type) << " | "
                      << mdEscape(paramDefault(p)) << " | " << mdEscape(paramRange(p)) << " | "
                      << mdEscape(p.doc) << " |\n";
          if (c->schema.allowsUnknown()) std::cout << "\nOther keys are passed through.\n";
        }
      }
      return reportLoadFailures(failures);
    }
    for (const PluginClass* c : classes) {
      std::cout << std::left << std::setw(12) << pluginKindName(c->kind) << std::setw(26) << c->name
                << c->description << "\n"
                << std::setw(12) << ""
                << "library: " << c->library << "\n";
      for (const auto& p : c->schema.params())
        std::cout << std::setw(14) << "" << p.name << " (" << paramTypeName(p.type) << ", "
                  << paramDefault(p) << (paramRange(p).empty() ? "" : "; " + paramRange(p))
                  << "): " << p.doc << "\n";
    }
    return reportLoadFailures(failures);
  } catch (const std::exception& e) {
    return reportError(e);
  }
}

int cmdValidate(const std::vector<std::string>& args) {
  try {
    Options o = parse(args, {"--set", "--help"}, true, "validate");
    if (o.help) {
      std::cout << "usage: ocelot validate CONFIG [--set a.b.c=VALUE]...\n\n"
                   "Loads the plugins, validates every section and parameter, builds and\n"
                   "transcribes the problem, and checks that the solver can handle it, without\n"
                   "solving. Exits non-zero with the first error.\n";
      return 0;
    }
    Config c = loadWithOverrides(o);
    PluginRegistry registry;
    loadPlugins(registry, &c);
    Setup s = buildSetup(c, registry);
    auto nlp = s.transcription->transcribe(s.problem);
    const auto& st = nlp->structure();
    const auto cap = s.solver->capabilities();
    if (cap.max_variables >= 0 && st.num_variables > cap.max_variables)
      throw ConfigError(c.file + ": the solver handles at most " +
                        std::to_string(cap.max_variables) + " variables; this problem has " +
                        std::to_string(st.num_variables));
    std::cout << c.file << ": valid: " << s.problem->layout.numStates() << " states, "
              << s.problem->layout.numControls() << " controls, "
              << s.problem->layout.numParameters() << " parameters per knot; "
              << s.problem->horizon.numKnots() << " knots; NLP with " << st.num_variables
              << " variables, " << st.num_constraints << " constraints, " << st.jac_rows.size()
              << " Jacobian and " << st.hess_rows.size() << " Hessian nonzeros\n";
    return 0;
  } catch (const std::exception& e) {
    return reportError(e);
  }
}

int cmdCheck(const std::vector<std::string>& args) {
  try {
    Options o = parse(args, {"--set", "--seed", "--conditioning", "--help"}, true, "check");
    if (o.help) {
      std::cout
          << "usage: ocelot check CONFIG [--seed N] [--conditioning] [--set a.b.c=VALUE]...\n\n"
             "Compares the Jacobian and Lagrangian-Hessian blocks of every plugin in the\n"
             "config (and the integrator's defect) with central finite differences at\n"
             "seeded random points near the initial guess, checks that no nonzero falls\n"
             "outside the declared sparsity, and reports the worst entry by plugin, row\n"
             "and variable. Exits 1 when a check fails.\n\n"
             "--conditioning: also reports the five weakest combinations of the NLP's\n"
             "equality rows at the initial guess (the smallest singular values of their\n"
             "Jacobian over the variables bounds leave free) and names the rows in each.\n"
             "Nearly dependent rows make the solver's multipliers and Hessian\n"
             "regularization large.\n";
      return 0;
    }
    Config c = loadWithOverrides(o);
    PluginRegistry registry;
    loadPlugins(registry, &c);
    Setup s = buildSetup(c, registry);
    CheckOptions opt;
    opt.seed = o.seed;
    opt.sample_scale = 0.05;
    std::cout << "derivative check, seed " << opt.seed << "\n";
    CheckReport r = checkProblem(*s.problem, opt);
    std::cout << r.summary() << "\n";
    if (o.conditioning) {
      auto nlp = s.transcription->transcribe(s.problem);
      std::vector<double> x(nlp->structure().num_variables);
      nlp->initialGuess(x.data());
      ConditioningOptions copt;
      copt.seed = o.seed;
      std::cout << "at the initial guess, " << equalityConditioning(*nlp, x, copt).summary(*nlp);
    }
    return r.passed ? 0 : 1;
  } catch (const std::exception& e) {
    return reportError(e);
  }
}

int cmdRun(const std::vector<std::string>& args) {
  try {
    Options o =
        parse(args, {"--set", "--output", "--quiet", "--single-horizon", "--help"}, true, "run");
    if (o.help) {
      std::cout << "usage: ocelot run CONFIG --output DIR [--set a.b.c=VALUE]... [--quiet]\n"
                   "                  [--single-horizon]\n\n"
                   "Solves the problem once, or, when the config has an 'mpc' section, runs the\n"
                   "receding horizon for mpc.duration seconds with a progress line per\n"
                   "iteration (--single-horizon: solve the first horizon only, and write its\n"
                   "whole plan). Writes DIR/trajectory.csv, DIR/summary.json and DIR/visual.csv\n"
                   "as it goes (see docs/output-formats.md), DIR/config.yaml, the config with\n"
                   "the overrides applied, and DIR/visual.json (visual.* for 'ocelot view DIR').\n"
                   "Ctrl-C or SIGTERM stops after the iteration under way with the files valid\n"
                   "(exit 130 or 143). A run first removes the files ocelot wrote of an earlier\n"
                   "run in DIR, and holds DIR/.ocelot.lock: a second run into DIR is refused\n"
                   "(docs/reliability.md).\n";
      return 0;
    }
    if (o.output.empty()) throw ConfigError("run: missing --output DIR");
    Config c = loadWithOverrides(o);
    PluginRegistry registry;
    loadPlugins(registry, &c);
    Setup s = buildSetup(c, registry);
    auto nlp = s.transcription->transcribe(s.problem);
    const auto cap = s.solver->capabilities();
    if (cap.max_variables >= 0 && nlp->structure().num_variables > cap.max_variables)
      throw ConfigError(c.file + ": solver '" + c.root["solver"]["plugin"].as<std::string>() +
                        "' handles at most " + std::to_string(cap.max_variables) +
                        " variables; this problem has " +
                        std::to_string(nlp->structure().num_variables));
    if (o.single_horizon) s.has_mpc = false;
    if (s.has_mpc) mpcIterationCount(s.mpc, s.problem->horizon.dt);  // before DIR is touched
    fs::create_directories(o.output);
    // Held until the process ends: a second run into DIR refuses instead of mixing files.
    const OutputDirLock output_lock(o.output);
    removeRunOutputs(o.output);
    g_solver = s.solver.get();
    installSignalHandlers();
    // summary.json last: when it exists, trajectory.csv holds the rows it counts.
    const std::string traj_path = (fs::path(o.output) / "trajectory.csv").string();
    const std::string summary_path = (fs::path(o.output) / "summary.json").string();
    writeFileAtomic((fs::path(o.output) / "config.yaml").string(), runConfigYaml(c, o));
    TrajectoryCsv traj(traj_path, s.problem->layout);
    VisualRecorder visual(o.output, s, traj.header());  // for `ocelot view`, which loads no plugin
    SummaryData summary;
    summary.is_mpc = s.has_mpc;
    writeFileAtomic(summary_path, summaryJson(summary));

    const int nz = s.problem->layout.knotSize();
    int exit_code = 0;
    if (!s.has_mpc) {
      SolveResult r;
      if (g_stop.load()) {
        r.status = SolveStatus::Interrupted;
        r.message = "interrupted before the solve";
      } else {
        r = s.solver->solve(*nlp, nullptr);
      }
      const int N = nlp->numKnots();
      std::vector<std::vector<double>> knots(N, std::vector<double>(nz));
      std::vector<double> times(N);
      if (!r.solution.x.empty()) {
        for (int k = 0; k < N; ++k) {
          nlp->knotVector(r.solution.x.data(), k, knots[k].data());
          times[k] = nlp->knotTime(r.solution.x.data(), k);
        }
        traj.replace(times, knots);
        visual.replace(times, knots);
        summary.trajectory_rows = traj.rows();
        auto v = nlp->maxViolation(r.solution.x.data());
        summary.max_constraint_violation = v.value;
        summary.worst_constraint = v.where;
      }
      summary.status = solveStatusName(r.status);
      summary.objective = r.objective;
      summary.solver_iterations = r.iterations;
      summary.solve_time_s = r.solve_time_s;
      summary.message = r.message;
      writeFileAtomic(summary_path, summaryJson(summary));
      if (!o.quiet)
        std::cout << "status " << summary.status << ", objective " << std::setprecision(10)
                  << r.objective << ", " << r.iterations << " iterations, " << std::setprecision(4)
                  << r.solve_time_s << " s, max violation " << summary.max_constraint_violation
                  << "\n";
      if (!solveSucceeded(r.status)) {
        std::cerr << "ocelot: solve failed (" << summary.status << "): " << r.message
                  << "\n  worst constraint: " << summary.worst_constraint << " (violation "
                  << summary.max_constraint_violation << ")\n";
        exit_code = r.status == SolveStatus::Interrupted ? interruptedExitCode() : 1;
      }
    } else {
      double total_time = 0;
      int total_iters = 0;
      auto observer = [&](const std::vector<std::vector<double>>& knots,
                          const std::vector<double>& times, const MpcIterationRecord& rec,
                          const MpcContext& ctx) {
        traj.append(times, knots);  // both durable before summary.json counts their rows
        visual.append(times, knots);
        summary.trajectory_rows = traj.rows();
        summary.mpc_iterations.push_back(rec);
        total_time += rec.solve_time_s;
        total_iters += rec.solver_iterations;
        summary.solve_time_s = total_time;
        summary.solver_iterations = total_iters;
        summary.objective = rec.objective;
        summary.status = "running";
        summary.extra = ctx.published();
        writeFileAtomic(summary_path, summaryJson(summary));
        if (!o.quiet) {
          std::ostringstream line;
          line << "mpc " << std::setw(4) << rec.index << "  t " << std::fixed
               << std::setprecision(2) << rec.t << " s  solve " << std::setprecision(3)
               << rec.solve_time_s << " s  " << rec.solver_iterations << " it  "
               << solveStatusName(rec.status) << (rec.used_fallback ? " (fallback)" : "")
               << (rec.applied_unconverged ? " (applied)" : "");
          if (rec.linearizations >= 0 && rec.qp_iterations >= 0)
            line << " (" << rec.linearizations << " lin, " << rec.qp_iterations << " qp)";
          if (rec.solve_time_s > 0) {
            line << "  [eval " << std::setprecision(0) << 100 * rec.eval_time_s / rec.solve_time_s
                 << "%";
            if (rec.factorization_time_s >= 0)
              line << ", factorisation " << 100 * rec.factorization_time_s / rec.solve_time_s
                   << "%";
            else if (rec.linear_solver_time_s >= 0)
              line << ", linear algebra " << 100 * rec.linear_solver_time_s / rec.solve_time_s
                   << "%";
            line << "]";
          }
          if (rec.softened_rows > 0)
            line << "  softened " << rec.softened_rows << " (worst " << std::setprecision(1)
                 << std::scientific << rec.softened_violation << std::fixed << ")";
          for (const auto& h : s.hooks) {
            const std::string p = h->progress();
            if (!p.empty()) line << "  " << p;
          }
          std::cout << line.str() << std::endl;
        }
      };
      MpcResult res = runMpc(*nlp, *s.solver, s.mpc, s.hooks, observer, &g_stop);
      // The tally is of the iterations written (an interrupted or final failed solve ran no
      // knots and is not among them).
      int failed = 0;
      for (const auto& r : summary.mpc_iterations)
        if (!solveSucceeded(r.status)) ++failed;
      summary.status = res.interrupted      ? "interrupted"
                       : res.plan_exhausted ? "plan_exhausted"
                       : failed == 0        ? "success"
                                            : "completed_with_failures";
      summary.message = std::to_string(summary.mpc_iterations.size()) + " MPC iterations, " +
                        std::to_string(failed) + " failed";
      if (res.interrupted) summary.message += interruptionNote();
      if (res.plan_exhausted) summary.message += "; " + res.message;
      writeFileAtomic(summary_path, summaryJson(summary));
      if (res.interrupted) exit_code = interruptedExitCode();
      if (res.plan_exhausted) {
        std::cerr << "ocelot run: " << res.message << "\n";
        exit_code = 1;
      }
    }
    g_solver = nullptr;
    return exit_code;
  } catch (const std::exception& e) {
    return reportError(e);
  }
}

}  // namespace ocelot::cli
