#include <unistd.h>

#include <filesystem>
#include <fstream>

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
