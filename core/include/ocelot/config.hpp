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

struct Config {
  YAML::Node root;
  std::string file;  // path as given
  std::string dir;   // directory of the file, for relative paths
};

// Throws ConfigError for a missing, unreadable or malformed file.
Config loadConfig(const std::string& path);
// Parse config text; `name` is used in messages, `dir` resolves relative paths.
Config parseConfig(const std::string& text, const std::string& name, const std::string& dir);
// Apply "a.b.c=value" (value parsed as YAML). Throws on malformed overrides.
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
std::vector<std::string> configPluginDirs(const Config& config);

}  // namespace ocelot
