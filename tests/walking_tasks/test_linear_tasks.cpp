// contact_centroid, com_velocity, force_regularization, joint_regularization,
// point_velocity_control: values against hand computations, minima, derivative
// checks, runtime parameters and bad input.
#include <cmath>

#include "task_test_support.hpp"

using namespace ocelot;
using namespace ocelot::walking;
using namespace ocelot::walking::test;

namespace {

const char* kPoints[8][2] = {{"left", "0"},  {"left", "1"},  {"left", "2"},  {"left", "3"},
                             {"right", "0"}, {"right", "1"}, {"right", "2"}, {"right", "3"}};

std::string pointName(int k, const char* suffix) {
  return std::string(kPoints[k][0]) + "_" + kPoints[k][1] + "_" + suffix;
}

}  // namespace

// ---- contact_centroid ---------------------------------------------------------------

TEST(ContactCentroid, ValueAtHandComputedPoints) {
  ocelot::Setup s = build(
      problemYaml("lynx",
                  "  - {plugin: contact_centroid, reference: [0.3, -0.1, 0.0], weights: [1, 2, 4], "
                  "growth: [30, 3, 1]}\n"));
  const CostTerm& t = costOf(s, "contact_centroid");
  EXPECT_DOUBLE_EQ(t.weight.weight, 1000.0);  // default: reference 100 x 10
  Knot k = standingKnot(s);
  // Points at x = k / 10, y = 0.2 - k / 20, z = 0.01 k: mean (0.35, 0.025, 0.035).
  for (int i = 0; i < 8; ++i) k.set(pointName(i, "p"), {0.1 * i, 0.2 - 0.05 * i, 0.01 * i});
  const double ex = 0.35 - 0.3, ey = 0.025 + 0.1, ez = 0.035;
  for (double t_rel : {0.0, 0.5, 1.7}) {
    const double fx = std::pow(30 * t_rel + 1, 2), fy = std::pow(3 * t_rel + 1, 2),
                 fz = std::pow(t_rel + 1, 2);
    const double expected = 0.5 * (1 * fx * ex * ex + 2 * fy * ey * ey + 4 * fz * ez * ez);
    const Evaluated e = evaluate(*s.problem, *t.function, k.z, t_rel);
    EXPECT_NEAR(e.value, expected, 1e-12 * std::max(1.0, expected)) << "t_rel " << t_rel;
    // Gradient wrt left_0_p x: w_x f_x e_x / 8.
    EXPECT_NEAR(e.gradient[0], fx * ex / 8.0, 1e-12 * std::max(1.0, fx));
    // Hessian is w f / 64 between any two points' same axis.
    EXPECT_NEAR(e.hessian(3 * 7 + 1, 1), 2 * fy / 64.0, 1e-12 * fy);
    EXPECT_NEAR(e.hessian(3 * 7 + 1, 0), 0.0, 1e-15);
  }
}

TEST(ContactCentroid, DefaultReferenceIsStandingCentroidPlusOffsetOnTheGround) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: contact_centroid}\n"));
  // The test robot stands with its soles centred at x = y = 0 and its lowest point
  // at z = 0; lynx's corners are symmetric about the sole centres and at z = 0.
  const auto ref = s.problem->component("contact_centroid").runtimeParameter("reference");
  ASSERT_EQ(ref.size(), 3u);
  EXPECT_NEAR(ref[0], 0.1, 1e-9);
  EXPECT_NEAR(ref[1], 0.0, 1e-9);
  EXPECT_NEAR(ref[2], 0.0, 1e-9);
  ocelot::Setup o =
      build(problemYaml("lynx", "  - {plugin: contact_centroid, reference_offset: [0, 0.2, 0]}\n"));
  const auto ref2 = o.problem->component("contact_centroid").runtimeParameter("reference");
  EXPECT_NEAR(ref2[0], 0.0, 1e-9);
  EXPECT_NEAR(ref2[1], 0.2, 1e-9);
}

TEST(ContactCentroid, MinimumAtTheReferenceAndRuntimeParameter) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: contact_centroid}\n"));
  ProblemComponent& c = s.problem->component("contact_centroid");
  EXPECT_EQ(c.runtimeParameterNames(), std::vector<std::string>{"reference"});
  const CostTerm& t = costOf(s, "contact_centroid");
  Knot k = standingKnot(s);
  // Standing: centroid at the origin, reference 0.1 ahead -> 1/2 * 0.01 at t = 0.
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.005, 1e-9);
  // Move the target onto the feet: minimum (value and gradient zero).
  c.setRuntimeParameter("reference", {0.0, 0.0, 0.0});
  EXPECT_EQ(c.runtimeParameter("reference"), (std::vector<double>{0.0, 0.0, 0.0}));
  expectMinimum(*s.problem, *t.function, k.z, 1.0, 1e-15, 1e-12);
  // Shift every point by (0.2, -0.1, 0): the new target there is a minimum again.
  for (int i = 0; i < 8; ++i) {
    double* p = k.var(pointName(i, "p"));
    p[0] += 0.2;
    p[1] -= 0.1;
  }
  c.setRuntimeParameter("reference", {0.2, -0.1, 0.0});
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z, 2.0).value, 0.0, 1e-15);
  expectErrorContaining<ConfigError>(
      [&] {
        c.setRuntimeParameter("reference", {1.0, 2.0});
      },
      {"'reference'", "needs 3 values, got 2"});
  expectErrorContaining<ConfigError>(
      [&] {
        c.setRuntimeParameter("target", {1, 2, 3});
      },
      {"no runtime parameter 'target'"});
  expectErrorContaining<ConfigError>(
      [&] {
        c.setRuntimeParameter("reference", {1.0, NAN, 0.0});
      },
      {"must be finite"});
}

TEST(ContactCentroid, Derivatives) {
  ocelot::Setup s = build(
      problemYaml("lynx",
                  "  - {plugin: contact_centroid}\n  - {plugin: contact_centroid, name: other, "
                  "weights: [3, 0.5, 2], growth: [1, 2, 3]}\n",
                  "", 4));
  expectDerivativesPass(s, 7001);
  expectDerivativesPass(s, 7002, 0.3);
}

TEST(ContactCentroid, BadInput) {
  expectBuildError("lynx", "  - {plugin: contact_centroid, weights: [1, 2]}\n",
                   {"key 'weights'", "3"});
  expectBuildError("lynx", "  - {plugin: contact_centroid, growth: [1, -2, 0]}\n",
                   {"key 'growth'"});
  expectBuildError("lynx", "  - {plugin: contact_centroid, reference: [1, x, 0]}\n",
                   {"key 'reference'"});
  expectBuildError("lynx", "  - {plugin: contact_centroid, weight: -3}\n",
                   {"key 'weight'", ">= 0"});
  expectBuildError("lynx", "  - {plugin: contact_centroid, weight: heavy}\n",
                   {"key 'weight'", "finite number"});
  // A missing or mis-sized variable names the variable and the plugin instance.
  std::string y = problemYaml("lynx", "  - {plugin: contact_centroid}\n");
  replaceOnce(y, "name: right_3_p,", "name: right_3_q,");
  replaceOnce(y, "state: right_3_p,", "state: right_3_q,");
  expectErrorContaining<ConfigError>([&] { build(y); }, {"right_3_p", "contact_centroid"});
  // Without a robot.
  expectErrorContaining<ConfigError>(
      [] {
        std::string t = problemYaml("lynx", "  - {plugin: contact_centroid}\n");
        replaceOnce(t, "robot: {plugin: test_robot, model: lynx}\n", "");
        build(t);
      },
      {"needs resource 'robot'"});
}

TEST(ContactCentroid, ConfigWeightReplacesTheDefault) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: contact_centroid, weight: 7}\n"));
  EXPECT_DOUBLE_EQ(costOf(s, "contact_centroid").weight.weight, 7.0);
}

// ---- com_velocity -------------------------------------------------------------------

TEST(ComVelocity, ValueMinimumAndRuntimeParameter) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: com_velocity}\n"));
  const CostTerm& t = costOf(s, "com_velocity");
  EXPECT_DOUBLE_EQ(t.weight.weight, 10.0);
  const double m = lynxRobot()->mass();
  EXPECT_NEAR(m, 30.0, 1e-9);
  Knot k = standingKnot(s);
  k.set(kMomentum, {1.0, 2.0, -3.0, 4.0, 5.0, 6.0});
  // 1/2 (10 (1 - 0.05 m)^2 + 0.1 * 4 + 1 * 9); the angular part is not weighted.
  const double expected = 0.5 * (10 * std::pow(1 - 0.05 * m, 2) + 0.1 * 4 + 9);
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, expected, 1e-12);
  // Minimum at h_lin = m v*.
  k.set(kMomentum, {0.05 * m, 0.0, 0.0, 4.0, 5.0, 6.0});
  expectMinimum(*s.problem, *t.function, k.z, 0.0, 1e-14, 1e-12);
  const Evaluated e = evaluate(*s.problem, *t.function, k.z);
  EXPECT_NEAR(e.hessian(0, 0), 10.0, 1e-14);
  EXPECT_NEAR(e.hessian(1, 1), 0.1, 1e-14);
  EXPECT_NEAR(e.hessian(3, 3), 0.0, 1e-14);
  // Runtime parameter: a new desired velocity moves the minimum.
  ProblemComponent& c = s.problem->component("com_velocity");
  EXPECT_EQ(c.runtimeParameterNames(), std::vector<std::string>{"desired_velocity"});
  EXPECT_EQ(c.runtimeParameter("desired_velocity"), (std::vector<double>{0.05, 0.0, 0.0}));
  c.setRuntimeParameter("desired_velocity", {0.0, 0.1, 0.0});
  EXPECT_EQ(c.runtimeParameter("desired_velocity"), (std::vector<double>{0.0, 0.1, 0.0}));
  k.set(kMomentum, {0.0, 0.1 * m, 0.0, 0, 0, 0});
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.0, 1e-14);
  expectErrorContaining<ConfigError>([&] { c.setRuntimeParameter("desired_velocity", {0.1}); },
                                     {"needs 3 values, got 1"});
}

TEST(ComVelocity, DerivativesAndBadInput) {
  ocelot::Setup s = build(problemYaml(
      "lynx",
      "  - {plugin: com_velocity, desired_velocity: [0.1, -0.02, 0.01], weights: [1, 2, 3]}\n"));
  expectDerivativesPass(s, 7101, 0.5);
  expectBuildError("lynx", "  - {plugin: com_velocity, weights: [1, -1, 1]}\n", {"key 'weights'"});
  expectBuildError("lynx", "  - {plugin: com_velocity, desired_velocity: 0.05}\n",
                   {"key 'desired_velocity'"});
  std::string y = problemYaml("lynx", "  - {plugin: com_velocity}\n");
  replaceOnce(y, "name: momentum, kind: state, size: 6, initial_guess: [0, 0, 0, 0, 0, 0]",
              "name: momentum, kind: state, size: 3, initial_guess: [0, 0, 0]");
  replaceOnce(y, "name: momentum_rate, kind: control, size: 6",
              "name: momentum_rate, kind: control, size: 3");
  expectErrorContaining<ConfigError>([&] { build(y); },
                                     {"com_velocity", "'momentum' has size 3, expected 6"});
}

// ---- force_regularization -----------------------------------------------------------

TEST(ForceRegularization, ValueMinimumAndDerivatives) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: force_regularization}\n"));
  const CostTerm& t = costOf(s, "force_regularization");
  EXPECT_DOUBLE_EQ(t.weight.weight, 1.0);
  Knot k = standingKnot(s);
  // Standing: equal forces on every point -> minimum.
  expectMinimum(*s.problem, *t.function, k.z, 0.0, 1e-12, 1e-10);
  // Equal within each foot but different across feet: still zero (per-foot mean).
  for (int i = 0; i < 4; ++i) k.set(pointName(i, "f"), {1.0, 2.0, 50.0});
  for (int i = 4; i < 8; ++i) k.set(pointName(i, "f"), {-1.0, 0.0, 100.0});
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.0, 1e-12);
  // One point of the left foot differs by (1, 0, 4): the mean moves by a quarter;
  // 1/2 ((3/4)^2 + 3 (1/4)^2) |d|^2 = 3/8 |d|^2.
  k.set(pointName(2, "f"), {2.0, 2.0, 54.0});
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 3.0 / 8.0 * 17.0, 1e-12);
  expectDerivativesPass(s, 7201, 0.5);
  // A force variable missing from the problem is named with the plugin.
  std::string y = problemYaml("lynx", "  - {plugin: force_regularization}\n");
  replaceOnce(y, "name: left_2_f,", "name: left_2_force,");
  replaceOnce(y, "state: left_2_f,", "state: left_2_force,");
  expectErrorContaining<ConfigError>([&] { build(y); },
                                     {"'left_2_f' is not declared", "force_regularization"});
  expectBuildError("lynx", "  - {plugin: force_regularization, feet: [left]}\n",
                   {"unknown key 'feet'"});
}

// ---- joint_regularization -----------------------------------------------------------

TEST(JointRegularization, GroupGainsAndHandValues) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: joint_regularization}\n"));
  const CostTerm& t = costOf(s, "joint_regularization");
  EXPECT_DOUBLE_EQ(t.weight.weight, 1.0);
  const robot::Model& m = *lynxRobot()->model;
  Knot k = standingKnot(s);
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.0, 1e-15);  // standing, at rest
  // s - s* = 0.2 on one joint, at rest: 1/2 (K 0.2)^2 with K of its group.
  const std::pair<const char*, double> cases[] = {
      {"torso_pitch", 0.1}, {"torso_yaw", 0.1}, {"l_shoulder_roll", 10.0}, {"r_elbow", 10.0},
      {"l_hip_yaw", 1.0},   {"r_knee", 1.0},    {"l_ankle_roll", 1.0}};
  for (const auto& [joint, K] : cases) {
    Knot p = standingKnot(s);
    p.var(kJoints)[m.jointIndex(joint)] += 0.2;
    EXPECT_NEAR(evaluate(*s.problem, *t.function, p.z).value, 0.5 * std::pow(0.2 * K, 2), 1e-14)
        << joint;
    // The paper's minimum: s' = -K (s - s*), exponential convergence to s*.
    p.var(kJointVelocities)[m.jointIndex(joint)] = -K * 0.2;
    SCOPED_TRACE(joint);
    expectMinimum(*s.problem, *t.function, p.z, 0.0, 1e-14, 1e-12);
  }
}

TEST(JointRegularization, OverridesAndDerivatives) {
  ocelot::Setup s = build(problemYaml(
      "lynx",
      "  - {plugin: joint_regularization, gains_legs: 2, gains: {l_knee: 5, torso_roll: 0}, "
      "weights: {l_knee: 3, r_elbow: 0.5}, posture: {l_knee: -0.4}}\n"));
  const CostTerm& t = costOf(s, "joint_regularization");
  const robot::Model& m = *lynxRobot()->model;
  Knot k = standingKnot(s);
  // l_knee: standing -0.6, target -0.4, K 5, W 3, at rest: 1/2 3 (5 (-0.2))^2.
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.5 * 3 * 1.0, 1e-12);
  k.var(kJoints)[m.jointIndex("l_knee")] = -0.4;
  k.var(kJoints)[m.jointIndex("r_knee")] += 0.1;              // legs K 2
  k.var(kJoints)[m.jointIndex("torso_roll")] += 0.3;          // K 0: only s' counts
  k.var(kJointVelocities)[m.jointIndex("torso_roll")] = 0.4;  // 1/2 0.16
  k.var(kJointVelocities)[m.jointIndex("r_elbow")] = 1.0;     // W 0.5: 1/2 0.5
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.5 * 0.04 + 0.08 + 0.25, 1e-12);
  expectDerivativesPass(s, 7301, 0.3);
}

TEST(JointRegularization, BadInput) {
  expectBuildError("lynx", "  - {plugin: joint_regularization, gains: {l_kne: 1}}\n",
                   {"key 'gains'", "l_kne", "l_knee"});
  expectBuildError("lynx", "  - {plugin: joint_regularization, gains: {l_knee: -1}}\n",
                   {"key 'gains'", "l_knee", ">= 0"});
  expectBuildError("lynx", "  - {plugin: joint_regularization, weights: {l_knee: x}}\n",
                   {"key 'weights'", "l_knee", "finite number"});
  expectBuildError("lynx", "  - {plugin: joint_regularization, posture: [0, 1]}\n",
                   {"key 'posture'"});
  expectBuildError("lynx", "  - {plugin: joint_regularization, gains_arms: -1}\n",
                   {"key 'gains_arms'"});
  // A joint in no group needs an explicit gain.
  expectBuildError("neck", "  - {plugin: joint_regularization}\n",
                   {"key 'gains'", "joint 'neck_pitch' belongs to no group"});
  ocelot::Setup s =
      build(problemYaml("neck", "  - {plugin: joint_regularization, gains: {neck_pitch: 2}}\n"));
  Knot k = standingKnot(s);
  k.var(kJoints)[1] += 0.1;
  EXPECT_NEAR(evaluate(*s.problem, *costOf(s, "joint_regularization").function, k.z).value,
              0.5 * 0.04, 1e-14);
}

// ---- point_velocity_control ---------------------------------------------------------

TEST(PointVelocityControl, ValueAndDerivatives) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: point_velocity_control}\n"));
  const CostTerm& t = costOf(s, "point_velocity_control");
  EXPECT_DOUBLE_EQ(t.weight.weight, 50.0);
  Knot k = standingKnot(s);
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.0, 1e-15);
  k.set(pointName(1, "up"), {1.0, 2.0, 3.0});
  k.set(pointName(6, "up"), {0.0, -1.0, 0.5});
  const double expected = 0.5 * (1 + 4 + 5 * 9) + 0.5 * (1 + 5 * 0.25);
  Evaluated e = evaluate(*s.problem, *t.function, k.z);
  EXPECT_NEAR(e.value, expected, 1e-13);
  EXPECT_NEAR(e.hessian(3 * 6 + 2, 3 * 6 + 2), 5.0, 1e-15);
  expectBuildError("lynx", "  - {plugin: point_velocity_control, weights: [1, 1, 1, 1]}\n",
                   {"key 'weights'"});
  ocelot::Setup w =
      build(problemYaml("lynx", "  - {plugin: point_velocity_control, weights: [2, 0, 1]}\n"));
  expectDerivativesPass(w, 7401, 0.5);
}

// ---- force_rate_control ---------------------------------------------------------------

TEST(ForceRateControl, ValueAndDerivatives) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: force_rate_control}\n"));
  const CostTerm& t = costOf(s, "force_rate_control");
  EXPECT_DOUBLE_EQ(t.weight.weight, 1.0e-3);
  Knot k = standingKnot(s);
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.0, 1e-15);
  k.set(pointName(2, "uf"), {10.0, -20.0, 30.0});
  k.set(pointName(5, "uf"), {0.0, 4.0, 0.0});
  const double expected = 0.5 * (100 + 400 + 900) + 0.5 * 16;
  Evaluated e = evaluate(*s.problem, *t.function, k.z);
  EXPECT_NEAR(e.value, expected, 1e-11);
  EXPECT_NEAR(e.hessian(3 * 2 + 1, 3 * 2 + 1), 1.0, 1e-15);
  expectBuildError("lynx", "  - {plugin: force_rate_control, weights: [1, 1]}\n",
                   {"key 'weights'"});
  expectBuildError("lynx", "  - {plugin: force_rate_control, weights: [1, -1, 1]}\n",
                   {"key 'weights'"});
  ocelot::Setup w =
      build(problemYaml("lynx", "  - {plugin: force_rate_control, weights: [2, 0, 1]}\n"));
  expectDerivativesPass(w, 7402, 0.5);
}
