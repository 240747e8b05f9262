// The README's main job, shortened: `ocelot run robots/lynx/walking.yaml` for 3 s
// of motion (30 MPC iterations, each applying 0.1 s and warm-starting the next).
// The executed trajectory that the run streamed to trajectory.csv must hold the
// contact physics at every knot and contain at least one step, and summary.json
// must list the steps that the walking_steps hook detected.
#include <gtest/gtest.h>
#include <unistd.h>
#include <yaml-cpp/yaml.h>

#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <string>

#include "ocelot/config.hpp"
#include "ocelot/walking/metrics.hpp"
#include "ocelot/walking/resources.hpp"

using namespace ocelot;
using namespace ocelot::walking;

namespace {

const std::string kConfig = std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/walking.yaml";

double lynxMass() {
  PluginRegistry registry;
  registry.loadAll();
  Config c = loadConfig(kConfig);
  Setup s = buildSetup(c, registry);
  return s.resources.get<RobotResource>("robot", "test")->mass();
}

}  // namespace

TEST(LynxMpcWalk, ThreeSecondsOfRecedingHorizonWalkingStepWithValidContactPhysics) {
  const std::filesystem::path out =
      std::filesystem::temp_directory_path() / ("ocelot_lynx_mpc_" + std::to_string(::getpid()));
  std::filesystem::remove_all(out);
  const std::string command = std::string(OCELOT_CLI) + " run " + kConfig + " --output " +
                              out.string() + " --set mpc.duration=3";
  std::cout << command << "\n";
  ASSERT_EQ(std::system(command.c_str()), 0) << command;

  const double mass = lynxMass();
  const KnotTable table = readTrajectoryCsv((out / "trajectory.csv").string());
  MetricsSettings settings;
  settings.mass = mass;
  const WalkingMetrics m = computeMetrics(table, settings);
  std::cout << metricsJson(m) << "\n";
  // 30 iterations each execute the knot at their start: 0, 0.1, ..., 2.9 s.
  EXPECT_EQ(m.knots, 30);
  EXPECT_NEAR(m.t_last, 2.9, 1e-9);

  // Physics along the whole executed trajectory.
  EXPECT_GT(m.lowest_height, -1e-3);
  EXPECT_LT(m.max_cone_excess, 1e-4);
  EXPECT_LT(m.max_negative_normal, 1e-4);
  EXPECT_LT(m.max_slide, 1e-3);
  EXPECT_LT(m.max_momentum_error, 1e-4);

  // At least one step, in the trajectory and in summary.json.
  EXPECT_GE(m.steps.size(), 1u) << stepsJson(m.steps);
  const YAML::Node summary = YAML::LoadFile((out / "summary.json").string());
  ASSERT_TRUE(summary["steps"] && summary["steps"].IsSequence());
  EXPECT_GE(summary["steps"].size(), 1u);
  for (const auto& step : summary["steps"]) {
    EXPECT_TRUE(step["foot"] && step["liftoff_time"] && step["touchdown_time"] &&
                step["advance_m"]);
    EXPECT_GT(step["advance_m"].as<double>(), 0.0);
  }
  const YAML::Node iterations = summary["mpc_iterations"];
  ASSERT_TRUE(iterations && iterations.IsSequence());
  EXPECT_EQ(iterations.size(), 30u);
  int failed = 0;
  for (const auto& it : iterations) {
    const std::string status = it["status"].as<std::string>();
    if (!ocelot::solveStatusNameSucceeded(status)) {
      ++failed;
      EXPECT_TRUE(it["used_fallback"].as<bool>() || it["applied_unconverged"].as<bool>())
          << "a failed iteration must be reported and the run go on";
    }
  }
  std::cout << failed << " of " << iterations.size() << " iterations did not converge\n";
  std::filesystem::remove_all(out);
}
