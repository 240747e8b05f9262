// view_make_run: writes the output folder of a "run" for the `ocelot view` tests without solving:
// DIR/config.yaml as `ocelot run` writes it, and DIR/trajectory.csv with the columns of the real
// problem the config builds (through the plugin registry), filled from its initial guess (the
// robot standing) and moved: the whole robot walks forward along x at --speed, the shoulders
// swing, and the feet carry the weight. A full walking solve takes minutes; this takes a second.
//
//   view_make_run CONFIG DIR [--set K=V]... [--duration S] [--dt S] [--speed M_PER_S]
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <regex>
#include <string>
#include <vector>

#include "ocelot/config.hpp"
#include "ocelot/output.hpp"
#include "ocelot/registry.hpp"

namespace fs = std::filesystem;
using namespace ocelot;

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    std::string config_path, dir;
    std::vector<std::string> sets;
    double duration = 2.0, dt = 0.1, speed = 0.2;
    for (size_t i = 0; i < args.size(); ++i) {
      auto value = [&] {
        if (i + 1 >= args.size()) throw std::runtime_error(args[i] + " needs a value");
        return args[++i];
      };
      if (args[i] == "--set")
        sets.push_back(value());
      else if (args[i] == "--duration")
        duration = std::stod(value());
      else if (args[i] == "--dt")
        dt = std::stod(value());
      else if (args[i] == "--speed")
        speed = std::stod(value());
      else if (config_path.empty())
        config_path = args[i];
      else if (dir.empty())
        dir = args[i];
      else
        throw std::runtime_error("unexpected argument '" + args[i] + "'");
    }
    if (dir.empty()) throw std::runtime_error("usage: view_make_run CONFIG DIR [options]");
    Config c = loadConfig(config_path);
    for (const auto& s : sets) applyOverride(c, s);
    PluginRegistry registry;
    registry.setSearchPath(configPluginDirs(c));
    Setup s = buildSetup(c, registry);
    fs::create_directories(dir);

    // config.yaml, as `ocelot run` writes it: overrides applied, config_dir the original's.
    YAML::Node out(YAML::NodeType::Map);
    out["config_dir"] = c.dir;
    for (auto it = c.root.begin(); it != c.root.end(); ++it)
      if (it->first.Scalar() != "config_dir") out[it->first.Scalar()] = it->second;
    YAML::Emitter e;
    e << out;
    std::ofstream(fs::path(dir) / "config.yaml") << "# view_make_run: " << config_path << "\n"
                                                 << e.c_str() << "\n";

    TrajectoryCsv traj((fs::path(dir) / "trajectory.csv").string(), s.problem->layout);
    const auto& header = traj.header();  // time first
    const std::vector<double> standing = s.problem->initial_guess.front();
    const std::regex px(".*_[0-9]+_px"), fz(".*_[0-9]+_fz");
    std::vector<int> moved, forces;
    int l_shoulder = -1, r_shoulder = -1;
    for (size_t i = 1; i < header.size(); ++i) {
      const std::string& h = header[i];
      if (h == "base_x" || h == "com_x" || std::regex_match(h, px))
        moved.push_back(static_cast<int>(i) - 1);
      if (std::regex_match(h, fz)) forces.push_back(static_cast<int>(i) - 1);
      if (h == "joint.l_shoulder_pitch") l_shoulder = static_cast<int>(i) - 1;
      if (h == "joint.r_shoulder_pitch") r_shoulder = static_cast<int>(i) - 1;
    }
    const int rows = static_cast<int>(std::lround(duration / dt)) + 1;
    std::vector<double> times;
    std::vector<std::vector<double>> knots;
    for (int k = 0; k < rows; ++k) {
      const double t = k * dt;
      std::vector<double> z = standing;
      for (int i : moved) z[i] += speed * t;
      const double swing = 0.5 * std::sin(2 * M_PI * t / duration);
      if (l_shoulder >= 0) z[l_shoulder] += swing;
      if (r_shoulder >= 0) z[r_shoulder] -= swing;
      for (int i : forces)
        if (!(std::abs(z[i]) > 1)) z[i] = 40.0;  // N per point, about lynx's weight on 8 points
      times.push_back(t);
      knots.push_back(z);
    }
    traj.replace(times, knots);
    std::cout << "wrote " << dir << "/config.yaml and trajectory.csv: " << rows << " rows, "
              << header.size() << " columns\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "view_make_run: error: " << e.what() << "\n";
    return 1;
  }
}
