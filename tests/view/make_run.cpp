// view_make_run: writes the output folder of a "run" for the `ocelot view` tests without solving:
// DIR/config.yaml as `ocelot run` writes it, DIR/trajectory.csv with the columns of the real
// problem the config builds (through the plugin registry), filled from its initial guess (the
// robot standing) and moved: the whole robot walks forward along x at --speed, the shoulders
// swing, and the feet carry the weight; and DIR/visual.json and visual.csv, recorded from those
// rows as `ocelot run` records them (VisualRecorder). --drop REGEX leaves the matching columns
// out of the trajectory and of what the recorder sees. A full walking solve takes minutes; this
// takes a second.
//
//   view_make_run CONFIG DIR [--set K=V]... [--duration S] [--dt S] [--speed M_PER_S]
//                 [--drop REGEX]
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
#include "ocelot/visual_record.hpp"

namespace fs = std::filesystem;
using namespace ocelot;

int main(int argc, char** argv) {
  try {
    std::vector<std::string> args(argv + 1, argv + argc);
    std::string config_path, dir;
    std::vector<std::string> sets;
    std::string drop;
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
      else if (args[i] == "--drop")
        drop = value();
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
    if (drop.empty()) {
      traj.replace(times, knots);
      VisualRecorder(dir, s, header).replace(times, knots);
    } else {
      const std::regex dropped(drop);
      std::vector<std::string> kept_header{"time"};
      std::vector<size_t> kept;  // knot indices
      for (size_t i = 1; i < header.size(); ++i)
        if (!std::regex_match(header[i], dropped))
          kept.push_back(i - 1), kept_header.push_back(header[i]);
      std::vector<std::vector<double>> kept_knots;
      std::ofstream out(fs::path(dir) / "trajectory.csv", std::ios::trunc);
      for (size_t i = 0; i < kept_header.size(); ++i) out << (i ? "," : "") << kept_header[i];
      out << "\n";
      out.precision(10);
      for (size_t k = 0; k < knots.size(); ++k) {
        kept_knots.emplace_back();
        out << times[k];
        for (size_t i : kept) kept_knots.back().push_back(knots[k][i]), out << "," << knots[k][i];
        out << "\n";
      }
      VisualRecorder(dir, s, kept_header).replace(times, kept_knots);
    }
    std::cout << "wrote " << dir
              << "/config.yaml, trajectory.csv, visual.json and visual.csv: " << rows << " rows, "
              << header.size() << " columns\n";
    return 0;
  } catch (const std::exception& e) {
    std::cerr << "view_make_run: error: " << e.what() << "\n";
    return 1;
  }
}
