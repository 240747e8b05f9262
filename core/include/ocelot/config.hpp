#pragma once
// Loading a YAML config with command-line overrides, and composing the problem.
#include <yaml-cpp/yaml.h>

#include <memory>
#include <string>
#include <vector>

#include "ocelot/mpc.hpp"
#include "ocelot/problem.hpp"
#include "ocelot/registry.hpp"
#include "ocelot/solver.hpp"

namespace ocelot {

// Limits of the core's sections: a config beyond them is refused at load time, so
// that sizes, times and iteration counts stay far from overflow and from
// allocations that cannot succeed (per-variable sizes: variables.hpp; MPC
// iterations: MpcSettings::kMaxRunIterations).
constexpr int kMaxIntervals = 10000;  // horizon.intervals
constexpr double kMaxTime = 1e9;      // [s] horizon dt, final_time, |start_time|, mpc.duration
constexpr long long kMaxNlpVariables = 10000000;  // knots x knot-vector size
constexpr long long kMaxYamlNodes = 1000000;      // nodes of a config, aliases expanded

struct Config {
  YAML::Node root;
  std::string file;  // path as given
  std::string dir;   // directory of the file, for relative paths
};

// Throws ConfigError for a missing, unreadable or malformed file.
Config loadConfig(const std::string& path);
// Parse config text; `name` is used in messages, `dir` resolves relative paths.
// Refuses (ConfigError with file:line:column) a second YAML document, a duplicate
// key anywhere in the tree (with both locations), a key that is not a scalar, and
// aliases that are recursive or expand past kMaxYamlNodes.
Config parseConfig(const std::string& text, const std::string& name, const std::string& dir);
// Apply "a.b.c=value" (value parsed as YAML, with the checks of parseConfig; list
// entries by index, e.g. costs.0.weight). Throws ConfigError on malformed overrides.
void applyOverride(Config& config, const std::string& assignment);

// Everything a config composes.
struct Setup {
  std::shared_ptr<OcpProblem> problem;
  std::shared_ptr<Transcription> transcription;
  std::shared_ptr<NlpSolver> solver;
  std::vector<std::shared_ptr<MpcHook>> hooks;
  ResourceRegistry resources;
  bool has_mpc = false;
  MpcSettings mpc;
  // Plugin class name and instance name of every element, for reports.
  std::vector<std::pair<std::string, std::string>> instances;
};

// Validate every section and every plugin's parameters, then build.
// With `validate_only` the problem is built but no solver is created.
Setup buildSetup(const Config& config, PluginRegistry& registry);

// Search directories named in the config (key `plugin_path`), resolved against its dir.
// Throws ConfigError naming the key when an entry is not a path or not a directory.
std::vector<std::string> configPluginDirs(const Config& config);

}  // namespace ocelot
