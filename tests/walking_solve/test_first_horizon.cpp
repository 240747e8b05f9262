// One 2 s horizon from standing, centroid reference 10 cm ahead (the shipped
// robots/lynx/walking.yaml, solved once): Ipopt converges, and the plan is a
// step that nobody scripted: the weight shifts first, then all points of one
// foot rise at least 1 cm with normal forces under 1% of the weight, and the
// foot lands at least 5 cm ahead; the contact physics hold at every knot.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <iostream>

#include "ocelot/config.hpp"
#include "ocelot/walking/metrics.hpp"
#include "ocelot/walking/resources.hpp"

using namespace ocelot;
using namespace ocelot::walking;

namespace {

struct Plan {
  KnotTable table;
  double mass = 0.0;
  SolveResult result;
  TranscribedNlp::Violation violation;  // of every NLP row and bound, at the plan
};

// The iCub model, read by path: $OCELOT_ICUB_URDF or ../shared next to the source tree.
std::string icubUrdf() {
  if (const char* env = std::getenv("OCELOT_ICUB_URDF")) return env;
  return std::string(OCELOT_SOURCE_DIR) + "/../shared/robots/iCubGazeboV2_5/model.urdf";
}

Plan solveFirstHorizon(const std::string& config, const std::string& solver,
                       const std::vector<std::string>& sets = {}) {
  PluginRegistry registry;
  Config c = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/" + config);
  applyOverride(c, "solver.plugin=" + solver);
  for (const auto& set : sets) applyOverride(c, set);
  Setup s = buildSetup(c, registry);
  auto nlp = s.transcription->transcribe(s.problem);
  Plan plan;
  plan.result = s.solver->solve(*nlp, nullptr);
  plan.violation = nlp->maxViolation(plan.result.solution.x.data());
  plan.mass = s.resources.get<RobotResource>("robot", "test")->mass();
  const VariableLayout& L = s.problem->layout;
  for (int i = 0; i < L.knotSize(); ++i) plan.table.names.push_back(L.componentName(i));
  plan.table.source = config + " first horizon";
  std::vector<double> z(L.knotSize());
  for (int k = 0; k < nlp->numKnots(); ++k) {
    nlp->knotVector(plan.result.solution.x.data(), k, z.data());
    plan.table.time.push_back(nlp->knotTime(plan.result.solution.x.data(), k));
    plan.table.rows.push_back(z);
  }
  std::cout << config << " first horizon, " << solver << ": " << solveStatusName(plan.result.status)
            << ", " << plan.result.iterations << " iterations, " << plan.result.solve_time_s
            << " s\n";
  return plan;
}

double column(const KnotTable& t, int k, const std::string& name) {
  const int c = t.find(name);
  EXPECT_GE(c, 0) << name;
  return c >= 0 ? t.rows[static_cast<size_t>(k)][static_cast<size_t>(c)] : NAN;
}

double footForce(const KnotTable& t, int k, const std::string& foot) {
  double f = 0;
  for (int i = 0; i < 4; ++i) f += column(t, k, foot + "_" + std::to_string(i) + "_fz");
  return f;
}

}  // namespace

// The checks of a plan that steps: converged, a step after a weight shift,
// valid contact physics at every knot.
void expectAStepWithValidContactPhysics(const Plan& p) {
  EXPECT_TRUE(solveSucceeded(p.result.status)) << p.result.message;

  // A step after a weight shift.
  MetricsSettings settings;
  settings.mass = p.mass;
  const WalkingMetrics m = computeMetrics(p.table, settings);
  ASSERT_GE(m.steps.size(), 1u) << metricsJson(m);
  const Step& step = m.steps.front();
  std::cout << "step: " << stepsJson(m.steps) << "\n";
  EXPECT_GE(step.advance_m, 0.05);
  // The lifted knots: every point of the foot >= 1 cm up, each normal force < 1% of m g
  // (the detector's definition of a lifted foot); at least one such knot exists.
  const double weight = p.mass * kGravity;
  int lifted = 0;
  for (int k = 0; k < p.table.numKnots(); ++k) {
    bool all_up = true;
    for (int i = 0; i < 4; ++i) {
      const std::string pt = step.foot + "_" + std::to_string(i);
      all_up = all_up && column(p.table, k, pt + "_pz") >= 0.01 &&
               column(p.table, k, pt + "_fz") < 0.01 * weight;
    }
    lifted += all_up;
  }
  EXPECT_GE(lifted, 1);
  // Weight shift first: before lift-off the stance foot carries clearly more
  // than half of the weight at some knot.
  const std::string stance = step.foot == "right" ? "left" : "right";
  double most = 0;
  for (int k = 0;
       k < p.table.numKnots() && p.table.time[static_cast<size_t>(k)] <= step.liftoff_time; ++k)
    most = std::max(most, footForce(p.table, k, stance) / weight);
  EXPECT_GT(most, 0.75) << "largest share of the weight on the " << stance
                        << " foot before lift-off";

  // Contact physics at every knot.
  std::cout << metricsJson(m) << "\n";
  EXPECT_GT(m.lowest_height, -1e-3);
  EXPECT_LT(m.max_cone_excess, 1e-4);
  EXPECT_LT(m.max_negative_normal, 1e-4);
  EXPECT_LT(m.max_slide, 1e-3);
  EXPECT_LT(m.max_momentum_error, 1e-6);
  // Friction cones, force-rate inequalities (eq. 7), M_f, M_V and the other bounds are
  // NLP rows: all hold to 1e-4 of the weight.
  EXPECT_LT(p.violation.value, 1e-4 * p.mass * kGravity) << p.violation.where;
}

// One test per solve, so that ctest (a process per test) solves each horizon once.
TEST(LynxFirstHorizon, ConvergesAndPlansAStepWithValidContactPhysics) {
  expectAStepWithValidContactPhysics(solveFirstHorizon("robots/lynx/walking.yaml", "ipopt"));
}

TEST(LynxFirstHorizon, RiccatiIpmPlansAStepWithValidContactPhysics) {
  expectAStepWithValidContactPhysics(solveFirstHorizon("robots/lynx/walking.yaml", "riccati_ipm"));
}

TEST(IcubFirstHorizon, RiccatiIpmPlansAStepWithValidContactPhysics) {
  if (!std::ifstream(icubUrdf()).good())
    GTEST_SKIP() << "iCub model not found at " << icubUrdf() << " (set OCELOT_ICUB_URDF)";
  expectAStepWithValidContactPhysics(
      solveFirstHorizon("examples/icub_walking.yaml", "riccati_ipm", {"robot.urdf=" + icubUrdf()}));
}
