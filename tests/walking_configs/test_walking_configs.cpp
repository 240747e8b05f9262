// The shipped walking configs build, transcribe and pass the derivative
// checker, plugin by plugin and as an assembled NLP.
#include <gtest/gtest.h>

#include <atomic>
#include <cstdlib>
#include <filesystem>

#include "ocelot/conditioning.hpp"
#include "ocelot/config.hpp"
#include "ocelot/derivative_check.hpp"
#include "ocelot/error.hpp"
#include "ocelot/mpc.hpp"

using namespace ocelot;

namespace {

PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry;
    reg->loadAll();
    return reg;
  }();
  return *r;
}

std::string icubUrdf() {
  if (const char* p = std::getenv("OCELOT_ICUB_URDF")) return p;
  return std::string(OCELOT_SOURCE_DIR) + "/../shared/robots/iCubGazeboV2_5/model.urdf";
}

ocelot::Setup load(const std::string& path, const std::vector<std::string>& sets) {
  Config c = loadConfig(path);
  for (const auto& s : sets) applyOverride(c, s);
  return buildSetup(c, registry());
}

void checkConfig(const std::string& path, const std::vector<std::string>& sets) {
  ocelot::Setup s = load(path, sets);
  CheckOptions opt;
  opt.seed = 2026;
  opt.sample_scale = 0.01;
  std::cout << path << ": derivative check, seed " << opt.seed << "\n";
  CheckReport r = checkProblem(*s.problem, opt);
  EXPECT_TRUE(r.passed) << r.summary();
  EXPECT_GT(r.functions_checked, 20);
  auto nlp = s.transcription->transcribe(s.problem);
  std::vector<double> x(nlp->structure().num_variables);
  nlp->initialGuess(x.data());
  opt.points = 1;
  opt.sample_scale = 0.001;
  CheckReport n = checkNlp(*nlp, x, opt);
  EXPECT_TRUE(n.passed) << n.summary();
}

// The weakest combination of the equality rows at the initial guess (the standing
// robot), and the name of its heaviest row.
struct Weakest {
  double ratio;  // its singular value over the largest
  std::string heaviest_row;
};
Weakest weakestEqualityCombination(const std::vector<std::string>& sets) {
  ocelot::Setup s = load(std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/walking.yaml", sets);
  auto nlp = s.transcription->transcribe(s.problem);
  std::vector<double> x(nlp->structure().num_variables);
  nlp->initialGuess(x.data());
  const ConditioningReport r = equalityConditioning(*nlp, x);
  std::cout << r.summary(*nlp, 4);
  return {r.weakest.at(0).sigma / r.sigma_max,
          nlp->constraintName(r.weakest.at(0).rows.at(0).constraint)};
}

}  // namespace

// A flat foot's 4 points have 8 planar rows on its 3 planar degrees of freedom. With
// the paper's gated control p' = g u_p they are told apart only through the gate
// g = eps in stance; bounded_velocity writes p' = u_p, whose rows stay independent.
TEST(WalkingConfigs, BoundedVelocityKeepsTheStandingFeetsDefectsIndependent) {
  const Weakest gated = weakestEqualityCombination(
      {"horizon.intervals=2", "dynamics.1.planar_velocity=gated_control"});
  const Weakest bounded = weakestEqualityCombination(
      {"horizon.intervals=2", "dynamics.1.planar_velocity=bounded_velocity"});
  EXPECT_LT(gated.ratio, 1e-5);
  EXPECT_NE(gated.heaviest_row.find("contact_kinematics"), std::string::npos) << gated.heaviest_row;
  EXPECT_TRUE(gated.heaviest_row.find("p x'") != std::string::npos ||
              gated.heaviest_row.find("p y'") != std::string::npos)
      << gated.heaviest_row;
  EXPECT_GT(bounded.ratio, 100.0 * gated.ratio);
}

// With initial_forces: at_rest the initial guess of a walking config is a feasible
// standing plan, which mpc.first_plan_fallback: rest accepts; the equal share turns the
// robot (its CoM is not above the points' centroid), and the driver says so.
TEST(WalkingConfigs, AtRestForcesMakeTheGuessAFeasibleStandingPlan) {
  std::vector<std::pair<std::string, std::vector<std::string>>> configs = {
      {std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/walking.yaml", {}}};
  if (std::filesystem::exists(icubUrdf()))
    configs.push_back({std::string(OCELOT_SOURCE_DIR) + "/examples/icub_walking.yaml",
                       {"robot.urdf=" + icubUrdf()}});
  for (const auto& [path, base] : configs) {
    SCOPED_TRACE(path);
    for (const std::string forces : {"at_rest", "equal_share"}) {
      std::vector<std::string> sets = base;
      sets.push_back("dynamics.1.initial_forces=" + forces);
      sets.push_back("mpc.first_plan_fallback=rest");
      ocelot::Setup s = load(path, sets);
      auto nlp = s.transcription->transcribe(s.problem);
      std::vector<double> x(nlp->structure().num_variables);
      nlp->initialGuess(x.data());
      const TranscribedNlp::Violation v = nlp->maxViolation(x.data());
      std::cout << forces << ": guess violation " << v.value << " (" << v.where << ")\n";
      const std::atomic<bool> stop{true};  // check the settings, solve nothing
      if (forces == "at_rest") {
        EXPECT_LT(v.value, 1e-9) << v.where;
        EXPECT_NO_THROW(runMpc(*nlp, *s.solver, s.mpc, s.hooks, nullptr, &stop));
      } else {
        EXPECT_GT(v.value, 1e-3);
        EXPECT_NE(v.where.find("centroidal_momentum"), std::string::npos) << v.where;
        try {
          runMpc(*nlp, *s.solver, s.mpc, s.hooks, nullptr, &stop);
          ADD_FAILURE() << "a guess that is not at rest was accepted";
        } catch (const ConfigError& e) {
          EXPECT_NE(std::string(e.what()).find("feasible rest"), std::string::npos) << e.what();
        }
      }
    }
  }
}

// Feet whose points all lie 40-50 cm ahead of the soles: the CoM is behind their
// support and no pushing forces hold the robot at rest.
TEST(WalkingConfigs, AtRestNamesThePointThatWouldHaveToPull) {
  try {
    load(std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/walking.yaml",
         {"robot.feet.left.rectangle.x=[0.5, 0.4]", "robot.feet.right.rectangle.x=[0.5, 0.4]",
          "dynamics.1.initial_forces=at_rest"});
    FAIL() << "a robot that cannot stand was accepted";
  } catch (const ConfigError& e) {
    for (const std::string piece : {"contact_points", "would have to pull", "not above"})
      EXPECT_NE(std::string(e.what()).find(piece), std::string::npos) << e.what();
  }
}

TEST(WalkingConfigs, LynxHasThePapersSize) {
  ocelot::Setup s = load(std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/walking.yaml", {});
  EXPECT_EQ(s.problem->layout.numStates(), 87);
  EXPECT_EQ(s.problem->layout.numControls(), 78);
  EXPECT_EQ(s.problem->horizon.numKnots(), 21);
  auto nlp = s.transcription->transcribe(s.problem);
  EXPECT_EQ(nlp->structure().num_variables, 21 * 165);
  EXPECT_TRUE(s.solver->capabilities().uses_exact_hessian);
}

TEST(WalkingConfigs, LynxPassesTheDerivativeChecks) {
  checkConfig(std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/walking.yaml",
              {"horizon.intervals=1"});
}

TEST(WalkingConfigs, IcubPassesTheDerivativeChecks) {
  if (!std::filesystem::exists(icubUrdf()))
    GTEST_SKIP() << "iCub model not found at " << icubUrdf();
  checkConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/icub_walking.yaml",
              {"horizon.intervals=1", "robot.urdf=" + icubUrdf()});
}

TEST(WalkingConfigs, RobotUrdfCanBeOverridden) {
  const std::string bogus = "/nonexistent/robot.urdf";
  try {
    load(std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/walking.yaml", {"robot.urdf=" + bogus});
    FAIL() << "no error for a missing URDF";
  } catch (const std::exception& e) {
    EXPECT_NE(std::string(e.what()).find(bogus), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("urdf"), std::string::npos) << e.what();
  }
}
