#include "ocelot/config.hpp"

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include "ocelot/composite_dynamics.hpp"
#include "ocelot/error.hpp"
#include "ocelot/file.hpp"

namespace fs = std::filesystem;

namespace ocelot {

namespace {

const std::vector<std::string> kTopLevelKeys = {
    "description",   "plugin_path", "horizon",  "variables",   "bounds",    "initial_state",
    "robot",         "resources",   "dynamics", "constraints", "costs",     "integrator",
    "transcription", "solver",      "mpc",      "hooks",       "config_dir"};

std::string loc(const Config& c, const YAML::Node& n) {
  return nodeLocation(n, c.file);
}

[[noreturn]] void fail(const Config& c, const YAML::Node& n, const std::string& msg) {
  throw ConfigError(loc(c, n) + ": " + msg);
}

void checkKeys(const Config& c, const YAML::Node& node, const std::vector<std::string>& valid,
               const std::string& section) {
  if (!node.IsMap()) fail(c, node, section + " must be a map");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(valid.begin(), valid.end(), key) != valid.end()) continue;
    const std::string near = closestMatch(key, valid);
    fail(c, it->first,
         "unknown key '" + key + "' in " + section +
             (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
}

std::vector<double> readDoubles(const Config& c, const YAML::Node& n, const std::string& what) {
  std::vector<double> out;
  try {
    if (n.IsScalar()) {
      out.push_back(n.as<double>());
    } else if (n.IsSequence()) {
      for (const auto& e : n) out.push_back(e.as<double>());
    } else {
      fail(c, n, what + ": expected a number or a list of numbers");
    }
  } catch (const YAML::Exception&) {
    fail(c, n, what + ": expected a number or a list of numbers");
  }
  return out;
}

struct PluginEntry {
  YAML::Node node;
  std::string plugin;
  std::string instance;
  const PluginClass* cls = nullptr;
  Params params;
};

PluginEntry resolveEntry(const Config& c, const YAML::Node& node, PluginKind kind,
                         const std::string& slot, PluginRegistry& registry,
                         const std::vector<std::string>& reserved, std::set<std::string>& names,
                         const std::string& default_name = "") {
  if (!node.IsMap()) fail(c, node, slot + ": expected a map with a 'plugin' key");
  if (!node["plugin"]) fail(c, node, slot + ": missing key 'plugin'");
  PluginEntry e;
  e.node = node;
  e.plugin = node["plugin"].as<std::string>();
  try {
    e.cls = &registry.get(kind, e.plugin, loc(c, node["plugin"]) + ": " + slot);
  } catch (const PluginError& err) {
    throw ConfigError(err.what());
  }
  e.instance = node["name"] ? node["name"].as<std::string>()
                            : (default_name.empty() ? e.plugin : default_name);
  if (names.count(e.instance))
    fail(c, node,
         slot + ": two plugin instances are named '" + e.instance +
             "'; give them distinct 'name' keys");
  names.insert(e.instance);
  std::vector<std::string> all_reserved = reserved;
  all_reserved.push_back("plugin");
  all_reserved.push_back("name");
  const std::string context = pluginKindName(kind) + std::string(" plugin '") + e.plugin + "'" +
                              (e.instance != e.plugin ? " (instance '" + e.instance + "')" : "");
  e.params = validateParams(e.cls->schema, node, c.file, context, all_reserved);
  return e;
}

BuildContext buildContext(const Config& c, const std::string& instance, ResourceRegistry* r) {
  BuildContext b;
  b.instance_name = instance;
  b.config_file = c.file;
  b.config_dir = c.dir;
  b.resources = r;
  return b;
}

// Runs a plugin factory; any error other than a ConfigError gets the entry's location.
template <class F>
auto construct(const Config& c, const PluginEntry& e, F&& f) -> decltype(f()) {
  try {
    auto obj = f();
    if (!obj) fail(c, e.node, "plugin '" + e.plugin + "' returned nothing");
    return obj;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& ex) {
    fail(c, e.node, "plugin '" + e.plugin + "' (instance '" + e.instance + "'): " + ex.what());
  }
}

YAML::Node seq(const Config& c, const YAML::Node& root, const std::string& key) {
  YAML::Node n = root[key];
  if (!n) return YAML::Node(YAML::NodeType::Sequence);
  if (!n.IsSequence()) fail(c, n, "'" + key + "' must be a list of plugin entries");
  return n;
}

}  // namespace

Config loadConfig(const std::string& path) {
  std::string text;
  try {
    text = readInputFile(path, "config file");
  } catch (const Error& e) {
    throw ConfigError(e.what());
  }
  return parseConfig(text, path, fs::absolute(fs::path(path)).parent_path().string());
}

Config parseConfig(const std::string& text, const std::string& name, const std::string& dir) {
  Config c;
  c.file = name;
  c.dir = dir;
  try {
    c.root = YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(name + ":" + std::to_string(e.mark.line + 1) + ":" +
                      std::to_string(e.mark.column + 1) + ": not valid YAML: " + e.msg);
  }
  if (!c.root || !c.root.IsMap())
    throw ConfigError(name + ": not a YAML mapping of config sections");
  // config_dir: where relative paths resolve instead of the file's directory (the DIR/config.yaml
  // that `ocelot run` writes names the original config's directory).
  if (const YAML::Node d = c.root["config_dir"]) {
    if (!d.IsScalar() || d.Scalar().empty())
      throw ConfigError(nodeLocation(d, name) + ": config_dir must be a directory");
    fs::path p(d.Scalar());
    if (p.is_relative()) p = fs::path(dir) / p;
    c.dir = p.lexically_normal().string();
  }
  return c;
}

void applyOverride(Config& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected KEY.PATH=VALUE");
  const std::string path = assignment.substr(0, eq);
  const std::string value = assignment.substr(eq + 1);
  YAML::Node parsed;
  try {
    parsed = YAML::Load(value);
  } catch (const YAML::Exception& e) {
    throw ConfigError("--set '" + assignment + "': value is not valid YAML: " + e.what());
  }
  std::vector<std::string> parts;
  std::stringstream ss(path);
  std::string item;
  while (std::getline(ss, item, '.')) parts.push_back(item);
  // Walk with explicit node copies: yaml-cpp nodes are handles into the tree.
  std::vector<YAML::Node> chain{config.root};
  for (size_t i = 0; i + 1 < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    const std::string& k = parts[i];
    if (cur.IsSequence()) {
      size_t idx = 0;
      try {
        idx = std::stoul(k);
      } catch (...) {
        throw ConfigError("--set '" + path + "': '" + k + "' must be a list index");
      }
      if (idx >= cur.size())
        throw ConfigError("--set '" + path + "': index " + k + " out of range");
      chain.push_back(cur[idx]);
    } else {
      if (!cur[k]) cur[k] = YAML::Node(YAML::NodeType::Map);
      chain.push_back(cur[k]);
    }
  }
  YAML::Node parent = chain.back();
  const std::string& last = parts.back();
  if (parent.IsSequence()) {
    size_t idx = std::stoul(last);
    if (idx >= parent.size()) throw ConfigError("--set '" + path + "': index out of range");
    parent[idx] = parsed;
  } else {
    parent[last] = parsed;
  }
}

std::vector<std::string> configPluginDirs(const Config& config) {
  std::vector<std::string> dirs;
  const YAML::Node n = config.root["plugin_path"];
  if (!n) return dirs;
  auto add = [&](const YAML::Node& e) {
    fs::path p(e.as<std::string>());
    if (p.is_relative()) p = fs::path(config.dir) / p;
    dirs.push_back(p.lexically_normal().string());
  };
  if (n.IsScalar())
    add(n);
  else if (n.IsSequence())
    for (const auto& e : n) add(e);
  else
    fail(config, n, "plugin_path must be a directory or a list of directories");
  return dirs;
}

Setup buildSetup(const Config& c, PluginRegistry& registry) {
  const YAML::Node& root = c.root;
  checkKeys(c, root, kTopLevelKeys, "the config");
  // Validate every plugin entry of every section against its schema before
  // anything is built (loading a URDF, say), so a typo anywhere fails first.
  {
    std::set<std::string> seen;
    if (root["robot"])
      resolveEntry(c, root["robot"], PluginKind::Robot, "robot", registry, {}, seen, "robot");
    for (const auto& n : seq(c, root, "resources"))
      resolveEntry(c, n, PluginKind::Resource, "resources", registry, {}, seen);
    for (const auto& n : seq(c, root, "dynamics"))
      resolveEntry(c, n, PluginKind::Dynamics, "dynamics", registry, {}, seen);
    for (const auto& n : seq(c, root, "constraints"))
      resolveEntry(c, n, PluginKind::Constraint, "constraints", registry, {"knots"}, seen);
    for (const auto& n : seq(c, root, "costs"))
      resolveEntry(c, n, PluginKind::Cost, "costs", registry,
                   {"weight", "weight_growth", "weight_power"}, seen);
    const std::pair<const char*, PluginKind> slots[] = {
        {"integrator", PluginKind::Integrator},
        {"transcription", PluginKind::Transcription},
        {"solver", PluginKind::Solver}};
    for (const auto& [key, kind] : slots) {
      if (!root[key]) fail(c, root, std::string("missing section '") + key + "'");
      resolveEntry(c, root[key], kind, key, registry, {}, seen, key);
    }
    for (const auto& n : seq(c, root, "hooks"))
      resolveEntry(c, n, PluginKind::Hook, "hooks", registry, {}, seen);
  }
  Setup s;
  auto problem = std::make_shared<OcpProblem>();
  std::set<std::string> names;

  // Resources first: components look them up while they are built.
  if (root["robot"]) {
    PluginEntry e =
        resolveEntry(c, root["robot"], PluginKind::Robot, "robot", registry, {}, names, "robot");
    auto r = construct(
        c, e, [&] { return e.cls->resource(buildContext(c, e.instance, &s.resources), e.params); });
    s.resources.add("robot", r);
    s.instances.emplace_back(e.plugin, e.instance);
  }
  for (const auto& n : seq(c, root, "resources")) {
    PluginEntry e = resolveEntry(c, n, PluginKind::Resource, "resources", registry, {}, names);
    auto r = construct(
        c, e, [&] { return e.cls->resource(buildContext(c, e.instance, &s.resources), e.params); });
    s.resources.add(e.instance, r);
    s.instances.emplace_back(e.plugin, e.instance);
  }

  // Components of the three kinds, each with its own reserved keys.
  struct ComponentEntry {
    PluginEntry entry;
    PluginKind kind;
  };
  std::vector<ComponentEntry> entries;
  const std::pair<const char*, PluginKind> sections[] = {{"dynamics", PluginKind::Dynamics},
                                                         {"constraints", PluginKind::Constraint},
                                                         {"costs", PluginKind::Cost}};
  for (const auto& [section, kind] : sections) {
    std::vector<std::string> reserved;
    if (kind == PluginKind::Cost) reserved = {"weight", "weight_growth", "weight_power"};
    if (kind == PluginKind::Constraint) reserved = {"knots"};
    for (const auto& n : seq(c, root, section)) {
      PluginEntry e = resolveEntry(c, n, kind, section, registry, reserved, names);
      auto comp = construct(c, e, [&] {
        return e.cls->component(buildContext(c, e.instance, &s.resources), e.params);
      });
      problem->components.push_back(comp);
      problem->component_names.push_back(e.instance);
      entries.push_back({e, kind});
      s.instances.emplace_back(e.plugin, e.instance);
    }
  }

  // Variables declared in the config itself, then by the plugins.
  for (const auto& n : seq(c, root, "variables")) {
    checkKeys(c, n, {"name", "kind", "size", "lower", "upper", "initial_guess", "columns", "doc"},
              "a variable");
    if (!n["name"]) fail(c, n, "a variable needs a 'name'");
    VariableSpec v;
    v.name = n["name"].as<std::string>();
    v.owner = "config";
    const std::string kind = n["kind"] ? n["kind"].as<std::string>() : "";
    if (kind == "state")
      v.kind = VariableKind::State;
    else if (kind == "control")
      v.kind = VariableKind::Control;
    else if (kind == "parameter")
      v.kind = VariableKind::Parameter;
    else
      fail(c, n["kind"] ? n["kind"] : n,
           "variable '" + v.name + "': 'kind' must be state, control or parameter");
    v.size = n["size"] ? n["size"].as<int>() : 1;
    if (n["lower"]) v.lower = readDoubles(c, n["lower"], "lower");
    if (n["upper"]) v.upper = readDoubles(c, n["upper"], "upper");
    if (n["initial_guess"]) v.initial_guess = readDoubles(c, n["initial_guess"], "initial_guess");
    if (n["columns"])
      for (const auto& col : n["columns"]) v.columns.push_back(col.as<std::string>());
    try {
      problem->layout.declare(v);
    } catch (const ConfigError& err) {
      fail(c, n, err.what());
    }
  }
  for (size_t i = 0; i < problem->components.size(); ++i) {
    const PluginEntry& e = entries[i].entry;
    try {
      problem->components[i]->declareVariables(problem->layout);
    } catch (const ConfigError& err) {
      fail(c, e.node, err.what());
    }
  }
  // Ownership defaults to the declaring instance.
  problem->layout.finalize();

  // Bounds and guesses overridden by the config.
  std::vector<VariableInfo>& vars =
      const_cast<std::vector<VariableInfo>&>(problem->layout.variables());
  if (const YAML::Node b = root["bounds"]) {
    if (!b.IsMap()) fail(c, b, "'bounds' must map variable names to {lower, upper, initial_guess}");
    for (auto it = b.begin(); it != b.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (!problem->layout.has(name)) {
        try {
          problem->layout.get(name, "bounds");
        } catch (const ConfigError& err) {
          fail(c, it->first, err.what());
        }
      }
      checkKeys(c, it->second, {"lower", "upper", "initial_guess"}, "bounds of '" + name + "'");
      for (auto& v : vars) {
        if (v.spec.name != name) continue;
        auto set = [&](const char* key, std::vector<double>& dst) {
          if (!it->second[key]) return;
          std::vector<double> val = readDoubles(c, it->second[key], key);
          if (val.size() == 1 && v.spec.size > 1) val.assign(v.spec.size, val[0]);
          if (static_cast<int>(val.size()) != v.spec.size)
            fail(c, it->second[key],
                 "bounds of '" + name + "': " + key + " needs " + std::to_string(v.spec.size) +
                     " values");
          dst = val;
        };
        set("lower", v.spec.lower);
        set("upper", v.spec.upper);
        set("initial_guess", v.spec.initial_guess);
      }
    }
  }

  // Terms.
  for (size_t i = 0; i < problem->components.size(); ++i) {
    const PluginEntry& e = entries[i].entry;
    auto& comp = *problem->components[i];
    try {
      comp.bind(problem->layout);
      for (auto& t : comp.dynamics()) problem->dynamics_terms.push_back({e.instance, e.plugin, t});
      for (auto& t : comp.constraints()) {
        if (e.node["knots"]) t.knots = KnotSelection::parse(e.node["knots"].as<std::string>());
        if (t.lower.size() != static_cast<size_t>(t.function->outputSize()) ||
            t.upper.size() != static_cast<size_t>(t.function->outputSize()))
          throw Error("constraint '" + t.function->name() + "' has bounds of the wrong size");
        problem->constraints.push_back({e.instance, e.plugin, t});
      }
      for (auto& t : comp.costs()) {
        if (t.function->outputSize() != 1)
          throw Error("cost '" + t.function->name() + "' must have one output");
        if (e.node["weight"]) t.weight.weight *= e.node["weight"].as<double>();
        if (e.node["weight_growth"]) t.weight.growth = e.node["weight_growth"].as<double>();
        if (e.node["weight_power"]) t.weight.power = e.node["weight_power"].as<double>();
        problem->costs.push_back({e.instance, e.plugin, t});
      }
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& ex) {
      fail(c, e.node, "plugin '" + e.plugin + "' (instance '" + e.instance + "'): " + ex.what());
    }
  }
  for (const auto& t : problem->dynamics_terms) (void)t;
  try {
    problem->dynamics =
        std::make_shared<CompositeDynamics>(problem->layout, problem->dynamics_terms);
  } catch (const ConfigError& err) {
    fail(c, root["dynamics"] ? root["dynamics"] : root, err.what());
  }

  // Horizon.
  const YAML::Node h = root["horizon"];
  if (!h)
    fail(c, root,
         "missing section 'horizon' (intervals and dt, final_time or final_time_variable)");
  checkKeys(c, h, {"intervals", "dt", "final_time", "final_time_variable", "start_time"},
            "horizon");
  if (!h["intervals"]) fail(c, h, "horizon: missing key 'intervals'");
  problem->horizon.intervals = h["intervals"].as<int>();
  if (problem->horizon.intervals < 1) fail(c, h["intervals"], "horizon: intervals must be >= 1");
  const int given =
      (h["dt"] ? 1 : 0) + (h["final_time"] ? 1 : 0) + (h["final_time_variable"] ? 1 : 0);
  if (given != 1) fail(c, h, "horizon: give exactly one of dt, final_time, final_time_variable");
  if (h["dt"]) problem->horizon.dt = h["dt"].as<double>();
  if (h["final_time"])
    problem->horizon.dt = h["final_time"].as<double>() / problem->horizon.intervals;
  if (h["final_time_variable"]) {
    const std::string tf = h["final_time_variable"].as<std::string>();
    const VariableInfo* v = nullptr;
    try {
      v = &problem->layout.get(tf, "horizon");
    } catch (const ConfigError& err) {
      fail(c, h["final_time_variable"], err.what());
    }
    if (v->spec.kind != VariableKind::Parameter || v->spec.size != 1)
      fail(c, h["final_time_variable"],
           "horizon: '" + tf + "' must be a scalar parameter variable");
    problem->horizon.final_time_variable = tf;
    const double guess = v->spec.initial_guess.empty() ? 1.0 : v->spec.initial_guess[0];
    problem->horizon.dt = guess / problem->horizon.intervals;
  }
  if (!(problem->horizon.dt > 0)) fail(c, h, "horizon: the step must be positive");
  if (h["start_time"]) problem->horizon.start_time = h["start_time"].as<double>();

  // Initial guess: variable defaults, then components.
  const int N = problem->horizon.numKnots();
  const int nz = problem->layout.knotSize();
  problem->initial_guess.assign(N, std::vector<double>(nz, 0.0));
  for (int k = 0; k < N; ++k) {
    auto& z = problem->initial_guess[k];
    for (const auto& v : problem->layout.variables())
      for (int i = 0; i < v.spec.size; ++i)
        if (!v.spec.initial_guess.empty()) z[v.offset + i] = v.spec.initial_guess[i];
    KnotContext ctx;
    ctx.knot = k;
    ctx.num_knots = N;
    ctx.t_rel = k * problem->horizon.dt;
    ctx.t = problem->horizon.start_time + ctx.t_rel;
    ctx.horizon = problem->horizon.intervals * problem->horizon.dt;
    for (const auto& comp : problem->components) comp->initialGuess(problem->layout, ctx, z.data());
  }
  // Config-given initial guesses win over the components'.
  if (const YAML::Node b = root["bounds"])
    for (auto it = b.begin(); it != b.end(); ++it)
      if (it->second["initial_guess"]) {
        const VariableInfo& v = problem->layout.get(it->first.Scalar());
        for (auto& z : problem->initial_guess)
          for (int i = 0; i < v.spec.size; ++i) z[v.offset + i] = v.spec.initial_guess[i];
      }

  // Initial state.
  const int nx = problem->layout.numStates();
  problem->initial_state.assign(problem->initial_guess[0].begin(),
                                problem->initial_guess[0].begin() + nx);
  problem->initial_state_fixed.assign(nx, false);
  for (const auto& comp : problem->components)
    comp->initialState(problem->layout, problem->initial_state.data(),
                       problem->initial_state_fixed);
  if (const YAML::Node is = root["initial_state"]) {
    if (!is.IsMap()) fail(c, is, "'initial_state' must map state names to values");
    for (auto it = is.begin(); it != is.end(); ++it) {
      const std::string name = it->first.Scalar();
      const VariableInfo* v = nullptr;
      try {
        v = &problem->layout.get(name, "initial_state");
      } catch (const ConfigError& err) {
        fail(c, it->first, err.what());
      }
      if (v->spec.kind != VariableKind::State)
        fail(c, it->first,
             "initial_state: '" + name + "' is a " + variableKindName(v->spec.kind) +
                 ", not a state");
      std::vector<double> val = readDoubles(c, it->second, "initial_state." + name);
      if (static_cast<int>(val.size()) != v->spec.size)
        fail(c, it->second,
             "initial_state." + name + ": expected " + std::to_string(v->spec.size) +
                 " values, got " + std::to_string(val.size()));
      for (int i = 0; i < v->spec.size; ++i) {
        problem->initial_state[v->offset + i] = val[i];
        problem->initial_state_fixed[v->offset + i] = true;
        problem->initial_guess[0][v->offset + i] = val[i];
      }
    }
  }

  // Integrator, transcription, solver.
  auto single = [&](const char* key, PluginKind kind) -> PluginEntry {
    if (!root[key]) fail(c, root, std::string("missing section '") + key + "'");
    return resolveEntry(c, root[key], kind, key, registry, {}, names, key);
  };
  {
    PluginEntry e = single("integrator", PluginKind::Integrator);
    problem->integrator = construct(c, e, [&] {
      return e.cls->integrator(buildContext(c, e.instance, &s.resources), e.params);
    });
    try {
      problem->integrator->setup(*problem->dynamics);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& ex) {
      fail(c, e.node, "integrator '" + e.plugin + "': " + ex.what());
    }
    s.instances.emplace_back(e.plugin, e.instance);
  }
  {
    PluginEntry e = single("transcription", PluginKind::Transcription);
    s.transcription = construct(c, e, [&] {
      return e.cls->transcription(buildContext(c, e.instance, &s.resources), e.params);
    });
    s.instances.emplace_back(e.plugin, e.instance);
  }
  {
    PluginEntry e = single("solver", PluginKind::Solver);
    s.solver = construct(
        c, e, [&] { return e.cls->solver(buildContext(c, e.instance, &s.resources), e.params); });
    s.instances.emplace_back(e.plugin, e.instance);
    const SolverCapabilities cap = s.solver->capabilities();
    if (cap.uses_exact_hessian && !problem->integrator->providesExactHessian())
      fail(c, root["solver"],
           "solver '" + e.plugin + "' is set to use the exact Hessian, but integrator '" +
               root["integrator"]["plugin"].as<std::string>() +
               "' provides no second derivatives; choose a limited-memory Hessian for the "
               "solver (e.g. hessian: limited-memory) or another integrator");
  }

  for (const auto& n : seq(c, root, "hooks")) {
    PluginEntry e = resolveEntry(c, n, PluginKind::Hook, "hooks", registry, {}, names);
    s.hooks.push_back(construct(
        c, e, [&] { return e.cls->hook(buildContext(c, e.instance, &s.resources), e.params); }));
    s.instances.emplace_back(e.plugin, e.instance);
  }
  if (const YAML::Node m = root["mpc"]) {
    checkKeys(c, m,
              {"duration", "apply_intervals", "max_iterations", "accept_unconverged_violation",
               "resume_unconverged", "first_plan_fallback", "feasible_iterate_after_failures"},
              "mpc");
    s.has_mpc = true;
    if (!m["duration"]) fail(c, m, "mpc: missing key 'duration' (seconds of motion)");
    s.mpc.duration = m["duration"].as<double>();
    if (!(s.mpc.duration > 0)) fail(c, m["duration"], "mpc: duration must be positive");
    if (m["apply_intervals"]) s.mpc.apply_intervals = m["apply_intervals"].as<int>();
    if (s.mpc.apply_intervals < 1 || s.mpc.apply_intervals > problem->horizon.intervals)
      fail(c, m["apply_intervals"],
           "mpc: apply_intervals must be between 1 and the horizon's intervals");
    if (m["max_iterations"]) s.mpc.max_iterations = m["max_iterations"].as<int>();
    if (const YAML::Node a = m["accept_unconverged_violation"]) {
      s.mpc.accept_unconverged_violation = a.as<double>();
      if (!(s.mpc.accept_unconverged_violation >= 0))
        fail(c, a, "mpc: accept_unconverged_violation must be a number >= 0");
    }
    if (const YAML::Node r = m["resume_unconverged"]) {
      bool value = false;
      if (!YAML::convert<bool>::decode(r, value))
        fail(c, r, "mpc: resume_unconverged must be true or false");
      s.mpc.resume_unconverged = value;
    }
    if (const YAML::Node f = m["feasible_iterate_after_failures"]) {
      s.mpc.feasible_iterate_after_failures = f.IsScalar() ? f.as<int>(-1) : -1;
      if (s.mpc.feasible_iterate_after_failures < 0)
        fail(c, f, "mpc: feasible_iterate_after_failures must be an integer >= 0 (0: never)");
    }
    if (const YAML::Node r = m["first_plan_fallback"]) {
      const std::string value = r.IsScalar() ? r.as<std::string>() : "";
      using FirstPlan = MpcSettings::FirstPlanFallback;
      if (value == "none")
        s.mpc.first_plan_fallback = FirstPlan::None;
      else if (value == "rest")
        s.mpc.first_plan_fallback = FirstPlan::Rest;
      else if (value == "feasible_iterate")
        s.mpc.first_plan_fallback = FirstPlan::FeasibleIterate;
      else
        fail(c, r, "mpc: first_plan_fallback must be none, rest or feasible_iterate");
    }
  }
  s.problem = problem;
  return s;
}

ProblemComponent& OcpProblem::component(const std::string& instance_name) const {
  for (size_t i = 0; i < components.size(); ++i)
    if (component_names[i] == instance_name) return *components[i];
  const std::string near = closestMatch(instance_name, component_names);
  throw ConfigError("no plugin instance named '" + instance_name + "'" +
                    (near.empty() ? "" : " (did you mean '" + near + "'?)"));
}

}  // namespace ocelot
