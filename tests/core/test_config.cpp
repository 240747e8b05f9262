#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <vector>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "test_support.hpp"

using namespace ocelot;
namespace fs = std::filesystem;

namespace {

PluginRegistry& registry() {
  static PluginRegistry r;
  static bool loaded = false;
  if (!loaded) {
    r.loadAll();
    loaded = true;
  }
  return r;
}

const char* kBase = R"(horizon: {intervals: 10, final_time: 1.0}
dynamics:
  - plugin: double_integrator
initial_state: {position: [0], velocity: [0]}
constraints:
  - {plugin: fix_value, variable: position, value: [1]}
costs:
  - {plugin: quadratic, variable: acceleration, weights: [2]}
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";

void build(const std::string& text) {
  Config c = parseConfig(text, "test.yaml", ".");
  buildSetup(c, registry());
}

std::string tempFile(const std::string& name, const std::string& content) {
  const fs::path p =
      fs::temp_directory_path() / ("ocelot_test_" + std::to_string(getpid()) + "_" + name);
  std::ofstream(p) << content;
  return p.string();
}

}  // namespace

TEST(Config, BaseConfigBuilds) {
  EXPECT_NO_THROW(build(kBase));
}

TEST(Config, MissingFile) {
  expectErrorContaining<ConfigError>([] { loadConfig("/nonexistent/ocelot.yaml"); },
                                     {"/nonexistent/ocelot.yaml", "does not exist"});
}

TEST(Config, UnreadableFile) {
  const fs::path dir =
      fs::temp_directory_path() / ("ocelot_test_dir_" + std::to_string(getpid()) + ".yaml");
  fs::create_directories(dir);
  expectErrorContaining<ConfigError>([&] { loadConfig(dir.string()); }, {"is a directory"});
}

TEST(Config, NotYaml) {
  const std::string p = tempFile("bad.yaml", "horizon: {intervals: 3\ncosts: [\n");
  expectErrorContaining<ConfigError>([&] { loadConfig(p); }, {p + ":", "not valid YAML"});
  const std::string q = tempFile("list.yaml", "- a\n- b\n");
  expectErrorContaining<ConfigError>([&] { loadConfig(q); }, {"not a YAML mapping"});
}

TEST(Config, UnknownTopLevelKeyHasLocationAndSuggestion) {
  expectErrorContaining<ConfigError>(
      [] { build(std::string(kBase) + "costz: []\n"); },
      {"test.yaml:12:1", "unknown key 'costz'", "did you mean 'costs'"});
}

TEST(Config, UnknownPluginKeyHasLocationAndSuggestion) {
  std::string t = kBase;
  t.replace(t.find("  - plugin: double_integrator"), 29,
            "  - {plugin: double_integrator, dimensoin: 2}");
  expectErrorContaining<ConfigError>(
      [&] { build(t); }, {"test.yaml:3:", "unknown key 'dimensoin'", "did you mean 'dimension'"});
}

TEST(Config, UnknownPluginListsAvailableAndSuggests) {
  std::string t = kBase;
  t.replace(t.find("plugin: trapezoidal"), 19, "plugin: trapezodial");
  expectErrorContaining<ConfigError>(
      [&] { build(t); }, {"test.yaml:9:", "unknown integrator plugin 'trapezodial'",
                          "did you mean 'trapezoidal'", "available integrator plugins:"});
}

TEST(Config, PluginOfWrongKind) {
  std::string t = kBase;
  t.replace(t.find("plugin: ipopt"), 13, "plugin: trapezoidal");
  expectErrorContaining<ConfigError>(
      [&] { build(t); },
      {"plugin 'trapezoidal' is an integrator plugin", "cannot be used as a solver"});
}

TEST(Config, WrongTypeAndRange) {
  std::string t = kBase;
  t.replace(t.find("  - plugin: double_integrator"), 29,
            "  - {plugin: double_integrator, dimension: 0}");
  expectErrorContaining<ConfigError>([&] { build(t); },
                                     {"key 'dimension'", "out of range", ">= 1"});
  t = kBase;
  t.replace(t.find("  - plugin: double_integrator"), 29,
            "  - {plugin: double_integrator, dimension: two}");
  expectErrorContaining<ConfigError>([&] { build(t); }, {"key 'dimension'", "expected int"});
}

TEST(Config, MissingRequiredParameter) {
  std::string t = kBase;
  t.replace(t.find("{plugin: fix_value, variable: position, value: [1]}"), 51,
            "{plugin: fix_value, variable: position}");
  expectErrorContaining<ConfigError>([&] { build(t); },
                                     {"missing required key 'value'", "fix_value"});
}

TEST(Config, UndeclaredVariable) {
  std::string t = kBase;
  t.replace(t.find("variable: acceleration"), 22, "variable: acceleraton");
  expectErrorContaining<ConfigError>(
      [&] { build(t); },
      {"variable 'acceleraton' is not declared by any plugin", "did you mean 'acceleration'"});
}

TEST(Config, VariableClaimedTwice) {
  const std::string t = std::string(kBase) + "variables:\n  - {name: velocity, kind: state}\n";
  expectErrorContaining<ConfigError>(
      [&] { build(t); },
      {"variable 'velocity' is claimed by two plugins", "'config'", "'double_integrator'"});
}

TEST(Config, SetOverridesAnyValue) {
  Config c = parseConfig(kBase, "test.yaml", ".");
  applyOverride(c, "horizon.intervals=7");
  applyOverride(c, "costs.0.weight=3.5");
  applyOverride(c, "solver.options.tol=1e-9");
  EXPECT_EQ(c.root["horizon"]["intervals"].as<int>(), 7);
  EXPECT_DOUBLE_EQ(c.root["costs"][0]["weight"].as<double>(), 3.5);
  EXPECT_DOUBLE_EQ(c.root["solver"]["options"]["tol"].as<double>(), 1e-9);
  ocelot::Setup s = buildSetup(c, registry());
  EXPECT_EQ(s.problem->horizon.intervals, 7);
  expectErrorContaining<ConfigError>([&] { applyOverride(c, "novalue"); },
                                     {"expected KEY.PATH=VALUE"});
  expectErrorContaining<ConfigError>([&] { applyOverride(c, "costs.9.weight=1"); },
                                     {"out of range"});
}

TEST(Config, StateWithoutDynamics) {
  const std::string t = std::string(kBase) + "variables:\n  - {name: battery, kind: state}\n";
  expectErrorContaining<ConfigError>([&] { build(t); }, {"state 'battery'", "has no dynamics"});
}

TEST(Config, EveryPluginIsValidatedBeforeAnythingIsBuilt) {
  // The robot entry comes first and would fail to load its URDF; the typo in
  // the solver entry at the end must be reported instead.
  const std::string t =
      std::string(kBase).replace(std::string(kBase).find("solver: {plugin: ipopt}"), 23,
                                 "solver: {plugin: ipopt, hesian: exact}") +
      "robot: {plugin: urdf_robot, urdf: /nonexistent.urdf, joints: [a],\n"
      "        feet: {left: {frame: l_sole, points: [[0, 0, 0]]}}}\n";
  expectErrorContaining<ConfigError>([&] { build(t); },
                                     {"unknown key 'hesian'", "did you mean 'hessian'"});
}

// ---- bad values, by class --------------------------------------------------------------------

namespace {

// kBase with one piece replaced.
std::string baseWith(const std::string& from, const std::string& to) {
  std::string t = kBase;
  const size_t at = t.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) t.replace(at, from.size(), to);
  return t;
}

struct BadCase {
  std::string config;
  std::vector<std::string> expected;
};

void expectRefused(const std::vector<BadCase>& cases) {
  for (const BadCase& c : cases) {
    SCOPED_TRACE(c.config);
    try {
      build(c.config);
      ADD_FAILURE() << "accepted";
    } catch (const ConfigError& e) {
      const std::string msg = e.what();
      for (const auto& part : c.expected)
        EXPECT_NE(msg.find(part), std::string::npos) << "message lacks '" << part << "':\n" << msg;
      EXPECT_EQ(msg.find("yaml-cpp"), std::string::npos) << msg;
    }
  }
}

}  // namespace

// NaN and inf were accepted (horizon.start_time: .nan made the time column nan).
TEST(ConfigValues, NonFiniteNumbersAreRefusedUnlessDocumented) {
  expectRefused({
      {baseWith("final_time: 1.0}", "final_time: 1.0, start_time: .nan}"),
       {"test.yaml:1:", "horizon.start_time", "not a finite number"}},
      {baseWith("final_time: 1.0", "dt: .inf"), {"horizon.dt", "not a finite number"}},
      {baseWith("final_time: 1.0", "final_time: .nan"), {"horizon.final_time"}},
      {baseWith("velocity: [0]}", "velocity: [.nan]}"), {"initial_state.velocity", "NaN"}},
      {baseWith("weights: [2]}", "weights: [2], weight: .inf}"),
       {"test.yaml:8:", "weight", "not a finite number"}},
      {baseWith("value: [1]", "value: [.inf]"), {"key 'value'", "expected a finite number"}},
      {std::string(kBase) + "bounds: {position: {lower: [.nan]}}\n",
       {"test.yaml:12:", "bounds of 'position': lower", "NaN is not allowed"}},
      {std::string(kBase) + "bounds: {acceleration: {initial_guess: [.inf]}}\n",
       {"bounds of 'acceleration': initial_guess", "expected a finite number"}},
      {std::string(kBase) + "variables:\n  - {name: p, kind: parameter, upper: [.nan]}\n",
       {"variable 'p': upper", "NaN"}},
  });
  // Bounds may be infinite, in the config's bounds and in variable_range.
  EXPECT_NO_THROW(build(std::string(kBase) +
                        "bounds: {acceleration: {lower: [-.inf], upper: [.inf]}}\n"
                        "variables:\n  - {name: p, kind: parameter, lower: [-.inf]}\n"));
  EXPECT_NO_THROW(build(baseWith("constraints:\n",
                                 "constraints:\n  - {plugin: variable_range, variable: velocity, "
                                 "lower: [-.inf], upper: [2]}\n")));
}

// Sizes, times and counts: 1e6 intervals and a variable of size 1e5 ran; an mpc.duration of
// 1e12, .inf or 107374182.4 wrapped an int into "success, 0 MPC iterations".
TEST(ConfigValues, SizesTimesAndCountsHaveStatedLimits) {
  const std::string mpc = std::string(kBase) + "mpc: {duration: ";
  expectRefused({
      {baseWith("intervals: 10", "intervals: 1000000"),
       {"test.yaml:1:22", "horizon.intervals", "from 1 to 10000"}},
      {baseWith("intervals: 10", "intervals: 3000000000"),
       {"horizon.intervals", "from 1 to 10000"}},
      {baseWith("final_time: 1.0", "final_time: 1e300"), {"horizon.final_time", "<= 1e+09"}},
      {std::string(kBase) + "variables:\n  - {name: p, kind: parameter, size: 100000}\n",
       {"test.yaml:13:", "size", "from 1 to 1000"}},
      {mpc + "1e12}\n", {"test.yaml:12:", "mpc.duration", "<= 1e+09"}},
      {mpc + ".inf}\n", {"mpc.duration", "not a finite number"}},
      {mpc + "107374182.4}\n", {"test.yaml:12:", "mpc: duration", "more than the limit"}},
      {mpc + "0.01}\n", {"test.yaml:12:", "mpc: duration", "gives no iteration"}},
      {mpc + "1, max_iterations: 0}\n", {"mpc.max_iterations", "from 1 to"}},
      {mpc + "1, apply_intervals: 11}\n", {"mpc.apply_intervals", "from 1 to 10"}},
      {baseWith("intervals: 10, final_time: 1.0", "intervals: 10000, final_time: 1.0") +
           "variables:\n  - {name: p, kind: parameter, size: 1000}\n",
       {"10001 knots", "NLP variables, more than 10000000"}},
      {baseWith("- plugin: double_integrator",
                "- {plugin: double_integrator, dimension: 3000000000}"),
       {"key 'dimension'", "out of range"}},
      {baseWith("weights: [2]}", "weights: [2], weight_growth: 1e300, weight_power: 100}"),
       {"weight schedule", "overflows"}},
  });
}

TEST(ConfigValues, PluginDeclaredSizesAndNamesAreChecked) {
  auto spec = [](const std::string& name, int size) {
    VariableSpec v;
    v.name = name;
    v.owner = "some_plugin";
    v.kind = VariableKind::Parameter;
    v.size = size;
    return v;
  };
  VariableLayout layout;
  expectErrorContaining<ConfigError>([&] { layout.declare(spec("big", 100000)); },
                                     {"variable 'big' of plugin 'some_plugin'", "1 to 1000"});
  for (int i = 0; i < 10; ++i) layout.declare(spec("v" + std::to_string(i), 1000));
  expectErrorContaining<ConfigError>([&] { layout.declare(spec("one_more", 1)); },
                                     {"'one_more'", "knot vector 10001 values long"});
  expectErrorContaining<ConfigError>([&] { checkOutputNames(spec("z,y", 1)); },
                                     {"plugin 'some_plugin'", "named 'z,y'", "','"});
  VariableSpec v = spec("ok", 1);
  v.columns = {"a\nb"};
  expectErrorContaining<ConfigError>([&] { checkOutputNames(v); },
                                     {"column named 'a\\x0ab'", "byte 0x0a"});
}

// Duplicate keys silently took the first value.
TEST(ConfigStructure, DuplicateKeysAreRefusedWithBothLocations) {
  auto refused = [](const std::string& text, std::initializer_list<std::string> parts) {
    expectErrorContaining<ConfigError>([&] { parseConfig(text, "test.yaml", "."); }, parts);
  };
  refused(baseWith("horizon: {intervals: 10, final_time: 1.0}",
                   "horizon:\n  intervals: 100\n  intervals: 7\n  final_time: 1.0"),
          {"test.yaml:3:3: duplicate key 'intervals'", "first at test.yaml:2:3"});
  refused(std::string(kBase) + "horizon: {intervals: 3, dt: 0.1}\n",
          {"test.yaml:12:1: duplicate key 'horizon'", "first at test.yaml:1:1"});
  refused(baseWith("{intervals: 10,", "{intervals: 10, intervals: 2,"),
          {"test.yaml:1:26: duplicate key 'intervals'", "first at test.yaml:1:11"});
  refused(baseWith("{plugin: trapezoidal}", "{plugin: trapezoidal, plugin: euler}"),
          {"test.yaml:9:", "duplicate key 'plugin'"});
  refused(baseWith("{plugin: ipopt}", "{plugin: ipopt, options: {tol: 1e-8, tol: 1e-4}}"),
          {"test.yaml:11:", "duplicate key 'tol'"});
}

// A second document was ignored.
TEST(ConfigStructure, SecondDocumentIsRefused) {
  expectErrorContaining<ConfigError>(
      [] {
        parseConfig(std::string(kBase) + "---\nhorizon: {intervals: 3, dt: 0.1}\n", "t.yaml", ".");
      },
      {"t.yaml:12:1", "a second YAML document"});
}

// A recursive alias is a tree with a cycle (validation would recurse forever); aliases
// expanding to huge trees are refused, ordinary aliases work.
TEST(ConfigStructure, AliasesAreBounded) {
  expectErrorContaining<ConfigError>(
      [] { parseConfig(std::string(kBase) + "description: &d [1, *d]\n", "t.yaml", "."); },
      {"t.yaml:12:", "alias *d refers to a node that contains it"});
  std::string laughs = "a0: &a0 [x, x, x, x, x, x, x, x, x, x]\n";
  for (int i = 1; i < 8; ++i) {
    const std::string prev = "*a" + std::to_string(i - 1);
    laughs += "a" + std::to_string(i) + ": &a" + std::to_string(i) + " [";
    for (int j = 0; j < 10; ++j) laughs += (j ? ", " : "") + prev;
    laughs += "]\n";
  }
  expectErrorContaining<ConfigError>([&] { parseConfig(laughs, "t.yaml", "."); },
                                     {"more than 1000000 nodes"});
  std::string shared = baseWith("value: [1]", "value: &one [1]");
  shared.replace(shared.find("weights: [2]"), 12, "weights: *one");
  EXPECT_NO_THROW(build(shared));
}

// value: "1" was taken for a number; yes/on for true.
TEST(ConfigValues, NumbersAndBooleansArePlainScalars) {
  expectRefused({
      {baseWith("value: [1]", "value: [\"1\"]"), {"test.yaml:6:", "key 'value'", "quoted string"}},
      {baseWith("value: [1]", "value: \"1\""), {"key 'value'", "quoted string"}},
      {baseWith("intervals: 10", "intervals: \"10\""), {"horizon.intervals", "quoted string"}},
      {baseWith("intervals: 10", "intervals: !!int 10"), {"horizon.intervals", "tagged"}},
      {baseWith("final_time: 1.0", "final_time: '1.0'"), {"horizon.final_time", "quoted"}},
      {std::string(kBase) + "mpc: {duration: 1, resume_unconverged: yes}\n",
       {"resume_unconverged must be true or false", "'yes'"}},
      {baseWith("- plugin: double_integrator", "- {plugin: double_integrator, dimension: 0x2}"),
       {"key 'dimension'", "expected int"}},
  });
  EXPECT_NO_THROW(build(std::string(kBase) + "mpc: {duration: 1, resume_unconverged: true}\n"));
}

// plugin_path: 5 or a missing folder was accepted.
TEST(ConfigValues, PluginPathMustNameDirectories) {
  const std::string dir = fs::temp_directory_path().string();
  auto dirs = [&](const std::string& value) {
    return configPluginDirs(
        parseConfig(std::string(kBase) + "plugin_path: " + value + "\n", "test.yaml", dir));
  };
  expectErrorContaining<ConfigError>(
      [&] { dirs("ocelot_no_such_folder"); },
      {"test.yaml:12:14", "plugin_path", "not a directory", "does not exist"});
  expectErrorContaining<ConfigError>([&] { dirs("[[a]]"); },
                                     {"test.yaml:12:15", "plugin_path", "expected a string"});
  expectErrorContaining<ConfigError>([&] { dirs("/nonexistent/plugins"); }, {"plugin_path"});
  EXPECT_EQ(dirs("[.]"),
            std::vector<std::string>{fs::path(dir + "/.").lexically_normal().string()});
}

TEST(ConfigOverrides, ValuesGetTheSameChecksAndBadPathsAreClear) {
  auto overridden = [](const std::string& assignment) {
    Config c = parseConfig(kBase, "test.yaml", ".");
    applyOverride(c, assignment);
    buildSetup(c, registry());
  };
  expectErrorContaining<ConfigError>([&] { overridden("horizon.intervals=\"7\""); },
                                     {"horizon.intervals", "quoted string"});
  try {
    overridden("horizon.intervals=1e6");
    ADD_FAILURE() << "accepted";
  } catch (const ConfigError& e) {
    // The value has no position in test.yaml: none is claimed.
    EXPECT_EQ(std::string(e.what()).find("test.yaml:1:1"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("horizon.intervals"), std::string::npos) << e.what();
  }
  expectErrorContaining<ConfigError>([&] { overridden("mpc.duration=1e12"); }, {"mpc.duration"});
  expectErrorContaining<ConfigError>(
      [&] { overridden("solver.options={tol: 1, tol: 2}"); },
      {"--set 'solver.options={tol: 1, tol: 2}'", "duplicate key 'tol'"});
  expectErrorContaining<ConfigError>([&] { overridden("horizon.intervals=1\n---\n2"); },
                                     {"a second YAML document"});
  expectErrorContaining<ConfigError>([&] { overridden("horizon..intervals=7"); }, {"empty key"});
  expectErrorContaining<ConfigError>([&] { overridden("costs.x.weight=1"); },
                                     {"'costs' is a list", "'x' must be an index"});
  expectErrorContaining<ConfigError>([&] { overridden("costs.-1.weight=1"); },
                                     {"'-1' must be an index"});
  expectErrorContaining<ConfigError>([&] { overridden("costs.0=1"); }, {"costs"});
  expectErrorContaining<ConfigError>([&] { overridden("horizon.intervals.x=1"); },
                                     {"'horizon.intervals' is the value '10'"});
}

// A guess outside the bounds was silently accepted.
TEST(ConfigValues, GuessesAndBoundsAreConsistent) {
  expectRefused({
      {std::string(kBase) + "bounds: {position: {lower: [0], upper: [0.5], initial_guess: [2]}}\n",
       {"test.yaml:12:", "variable 'position'", "initial guess 2 is outside the bounds [0, 0.5]"}},
      {std::string(kBase) + "bounds: {acceleration: {lower: [1], upper: [0]}}\n",
       {"variable 'acceleration'", "lower bound exceeds"}},
      {std::string(kBase) + "bounds: {acceleration: 5}\n", {"test.yaml:12:", "must be a map"}},
      {std::string(kBase) + "bounds: {velocity: {lower: [1]}}\n",
       {"initial_state.velocity", "outside its bounds [1, inf]"}},
  });
  // A plugin's guess (0) under bounds the config narrowed is clipped, with a warning.
  testing::internal::CaptureStderr();
  ocelot::Setup s = buildSetup(
      parseConfig(std::string(kBase) + "bounds: {acceleration: {lower: [1], upper: [2]}}\n",
                  "test.yaml", "."),
      registry());
  const std::string err = testing::internal::GetCapturedStderr();
  EXPECT_NE(err.find("warning: the initial guess of variable 'acceleration'"), std::string::npos)
      << err;
  EXPECT_NE(err.find("at knot 0"), std::string::npos) << err;
  const VariableInfo& a = s.problem->layout.get("acceleration");
  for (const auto& z : s.problem->initial_guess) EXPECT_EQ(z[a.offset], 1.0);
}

// Raw conversions said "yaml-cpp: error at line 3, column 14: bad conversion".
TEST(ConfigValues, WrongTypesNameFileLineAndKey) {
  const std::string vars = std::string(kBase) + "variables:\n  - {name: p, kind: parameter, ";
  expectRefused({
      {baseWith("intervals: 10", "intervals: [10]"), {"test.yaml:1:22", "horizon.intervals"}},
      {baseWith("final_time: 1.0", "final_time: {a: 1}"), {"test.yaml:1:", "horizon.final_time"}},
      {baseWith("{plugin: trapezoidal}", "{plugin: [trapezoidal]}"),
       {"test.yaml:9:", "integrator.plugin", "expected a string"}},
      {baseWith("{plugin: trapezoidal}", "{plugin: trapezoidal, name: [a]}"),
       {"test.yaml:9:", "integrator.name"}},
      {baseWith("{plugin: fix_value,", "{plugin: fix_value, knots: [1],"),
       {"test.yaml:6:", "knots", "expected a string"}},
      {baseWith("{plugin: fix_value,", "{plugin: fix_value, knots: sometimes,"),
       {"test.yaml:6:", "knot selection 'sometimes'"}},
      {baseWith("weights: [2]}", "weights: [2], weight: [1]}"), {"test.yaml:8:", "weight"}},
      {vars + "size: two}\n", {"test.yaml:13:", "size", "'two'"}},
      {vars + "columns: 5}\n", {"test.yaml:13:", "columns"}},
      {vars + "doc: [a]}\n", {"test.yaml:13:", "doc"}},
      {std::string(kBase) + "mpc: {duration: [1]}\n", {"test.yaml:12:", "mpc.duration"}},
      {std::string(kBase) + "mpc: {duration: 1, feasible_iterate_after_failures: x}\n",
       {"mpc.feasible_iterate_after_failures"}},
      {std::string(kBase) + "mpc: {duration: 1, accept_unconverged_violation: [1]}\n",
       {"mpc.accept_unconverged_violation"}},
      {baseWith("final_time: 1.0}", "final_time_variable: [tf]}"), {"horizon.final_time_variable"}},
  });
}

// A variable named "z,y" broke the CSV header; a non-ASCII name made summary.json invalid.
TEST(ConfigValues, NamesInOutputFilesAreRestricted) {
  std::vector<BadCase> cases;
  for (const std::string name : {"\"z,y\"", "\"z\\ny\"", "\"z\\u00e9\"", "1x", "\"\""})
    cases.push_back({std::string(kBase) + "variables:\n  - {name: " + name + ", kind: parameter}\n",
                     {"test.yaml:13:", "variables.name"}});
  cases.push_back({baseWith("{plugin: trapezoidal}", "{plugin: trapezoidal, name: \"a,b\"}"),
                   {"test.yaml:9:", "integrator.name", "not a usable name", "','"}});
  cases.push_back(
      {std::string(kBase) +
           "variables:\n  - {name: p, kind: parameter, size: 2, columns: [a, \"b c\"]}\n",
       {"columns", "' '"}});
  expectRefused(cases);
  EXPECT_NO_THROW(build(std::string(kBase) + "variables:\n  - {name: p.q-r_1, kind: parameter}\n"));
}

// A plugin entry may carry the settings of other plugins of its kind, each in
// a block named after it: the selected plugin's block is used, the others are
// checked against their own schemas, and one `plugin:` switches.
TEST(ConfigStructure, SettingsBlocksOfOtherPluginsSwitchWithThePluginKey) {
  std::string text = kBase;
  const std::string solver = "solver: {plugin: ipopt}";
  const auto with = [&](const std::string& entry) {
    std::string t = text;
    t.replace(t.find(solver), solver.size(), entry);
    return t;
  };
  const std::string both =
      "solver: {plugin: ipopt, ipopt: {options: {tol: 1.0e-6}}, riccati_ipm: {tol: 1.0e-5}}";
  EXPECT_NO_THROW(build(with(both)));
  std::string switched = both;
  switched.replace(switched.find("plugin: ipopt"), 13, "plugin: riccati_ipm");
  EXPECT_NO_THROW(build(with(switched)));
  // A typo in the block of the plugin not selected is still caught, with its block named.
  expectErrorContaining<ConfigError>(
      [&] { build(with("solver: {plugin: ipopt, riccati_ipm: {tols: 1.0e-5}}")); },
      {"test.yaml:", "riccati_ipm", "settings block", "tols"});
  // A key both in the entry and in the selected plugin's block.
  expectErrorContaining<ConfigError>(
      [&] {
        build(with("solver: {plugin: riccati_ipm, tol: 1.0e-5, riccati_ipm: {tol: 1.0e-6}}"));
      },
      {"test.yaml:", "'tol' is given both in the entry and in its block 'riccati_ipm'"});
  expectErrorContaining<ConfigError>(
      [&] { build(with("solver: {plugin: ipopt, riccati_ipm: 3}")); },
      {"settings block 'riccati_ipm' must be a map"});
}
