// swing_height and base_angular_velocity.
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "ocelot/robot/model.hpp"
#include "task_test_support.hpp"

using namespace ocelot;
using namespace ocelot::walking;
using namespace ocelot::walking::test;

// ---- swing_height -------------------------------------------------------------------

TEST(SwingHeight, ValueAndBothMinima) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: swing_height}\n"));
  const CostTerm& t = costOf(s, "swing_height");
  EXPECT_DOUBLE_EQ(t.weight.weight, 10000.0);
  Knot k = standingKnot(s);
  // Standing still: zero whatever the height.
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.0, 1e-15);
  // A point at z = 0.05 moving with planar velocity (0.3, 0.4) and normal velocity 1:
  // 1/2 ((0.05 - 0.02) 0.5)^2; the normal component does not count.
  k.set(pointPosition("right", 2), {0.1, -0.1, 0.05});
  k.set(pointVelocityControl("right", 2), {0.3, 0.4, 1.0});
  Evaluated e = evaluate(*s.problem, *t.function, k.z);
  EXPECT_NEAR(e.value, 0.5 * std::pow(0.03 * 0.5, 2), 1e-15);
  // Second point on the ground moving: 1/2 (0.02 * 0.1)^2.
  k.set(pointVelocityControl("left", 1), {0.0, -0.1, 0.0});
  e = evaluate(*s.problem, *t.function, k.z);
  EXPECT_NEAR(e.value, 0.5 * std::pow(0.03 * 0.5, 2) + 0.5 * std::pow(0.02 * 0.1, 2), 1e-15);
  // Minimum 2: at the desired height a moving point costs nothing.
  Knot h = standingKnot(s);
  h.set(pointPosition("right", 2), {0.1, -0.1, 0.02});
  h.set(pointVelocityControl("right", 2), {0.3, 0.4, 1.0});
  expectMinimum(*s.problem, *t.function, h.z, 0.0, 1e-15, 1e-14);
  ocelot::Setup o = build(problemYaml("lynx", "  - {plugin: swing_height, height: 0.05}\n"));
  h.z = standingKnot(o).z;
  h.problem = o.problem.get();
  h.set(pointPosition("right", 2), {0.1, -0.1, 0.05});
  h.set(pointVelocityControl("right", 2), {0.3, 0.4, 1.0});
  EXPECT_NEAR(evaluate(*o.problem, *costOf(o, "swing_height").function, h.z).value, 0.0, 1e-15);
}

TEST(SwingHeight, AboveASurface) {
  const std::string surface =
      "resources:\n  - {plugin: test_surface, name: raised, height: 0.1}\n"
      "  - {plugin: test_surface, name: bumpy, height: 0.01, amplitude: 0.05}\n";
  ocelot::Setup s = build(problemYaml("lynx",
                                      "  - {plugin: swing_height, surface: raised}\n"
                                      "  - {plugin: swing_height, name: bumps, surface: bumpy}\n",
                                      surface));
  Knot k = standingKnot(s);
  // On a surface raised by 0.1 the desired height is z = 0.12.
  k.set(pointPosition("left", 0), {0.0, 0.1, 0.12});
  k.set(pointVelocityControl("left", 0), {1.0, 0.0, 0.0});
  EXPECT_NEAR(evaluate(*s.problem, *costOf(s, "swing_height").function, k.z).value, 0.0, 1e-15);
  k.set(pointPosition("left", 0), {0.0, 0.1, 0.05});
  EXPECT_NEAR(evaluate(*s.problem, *costOf(s, "swing_height").function, k.z).value,
              0.5 * std::pow(0.05 - 0.1 - 0.02, 2), 1e-15);
  // Curved surface: h = z - 0.01 - 0.05 sin(x) cos(y).
  k.set(pointPosition("left", 0), {0.3, 0.2, 0.07});
  const double h = 0.07 - 0.01 - 0.05 * std::sin(0.3) * std::cos(0.2);
  EXPECT_NEAR(evaluate(*s.problem, *costOf(s, "bumps").function, k.z).value,
              0.5 * std::pow(h - 0.02, 2), 1e-15);
  expectDerivativesPass(s, 9101, 0.2);
}

TEST(SwingHeight, DerivativesAndBadInput) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: swing_height, height: 0.03}\n"));
  expectDerivativesPass(s, 9201, 0.1);
  expectDerivativesPass(s, 9202, 1.0);
  expectBuildError("lynx", "  - {plugin: swing_height, height: -0.01}\n", {"key 'height'"});
  expectBuildError("lynx", "  - {plugin: swing_height, surface: ground}\n",
                   {"key 'surface'", "needs resource 'ground'"});
  expectBuildError("lynx", "  - {plugin: swing_height, surface: robot}\n",
                   {"key 'surface'", "not of the kind"});
}

// ---- base_angular_velocity ----------------------------------------------------------

// omega_B = 2 G(rho) rho' against R(rho) from the robot library: R^T R' = S(omega_B) for
// |rho| = 1 and rho' tangent (rho . rho' = 0), R' by central differences.
TEST(BaseAngularVelocity, GMapIsTheBodyAngularVelocityOfR) {
  const unsigned seed = 9301;
  std::printf("[ seed     ] %u\n", seed);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto robot = lynxRobot();
  const robot::Model& m = *robot->model;
  robot::Data d(m);
  const robot::FrameIndex base = m.frameIndex(m.baseLink());
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: base_angular_velocity}\n"));
  const KnotFunction& f = *costOf(s, "base_angular_velocity").function;
  for (int trial = 0; trial < 20; ++trial) {
    Eigen::Vector4d rho(n(rng), n(rng), n(rng), n(rng));
    rho.normalize();
    Eigen::Vector4d rate(n(rng), n(rng), n(rng), n(rng));
    rate -= rho.dot(rate) * rho;
    auto R = [&](const Eigen::Vector4d& r) {
      Eigen::VectorXd q = robot->initial_q;
      q.segment<4>(3) = r;
      robot::computeKinematics(m, d, q);
      return Eigen::Matrix3d(robot::frameRotation(m, d, base));
    };
    const double h = 1e-6;
    const Eigen::Matrix3d S =
        R(rho).transpose() * (R(rho + h * rate) - R(rho - h * rate)) / (2 * h);
    const Eigen::Vector3d omega(S(2, 1), S(0, 2), S(1, 0));
    EXPECT_LT((S + S.transpose()).norm(), 1e-8);
    Knot k = standingKnot(s);
    k.set(kBaseQuaternion, Eigen::VectorXd(rho));
    k.set(kBaseQuaternionRate, Eigen::VectorXd(rate));
    // The cost with unit weights is 1/2 |omega|^2.
    EXPECT_NEAR(evaluate(*s.problem, f, k.z).value, 0.5 * omega.squaredNorm(),
                1e-7 * std::max(1.0, omega.squaredNorm()));
  }
}

TEST(BaseAngularVelocity, ValueMinimumAndDerivatives) {
  ocelot::Setup s =
      build(problemYaml("lynx", "  - {plugin: base_angular_velocity, weights: [1, 2, 3]}\n"));
  const CostTerm& t = costOf(s, "base_angular_velocity");
  EXPECT_DOUBLE_EQ(t.weight.weight, 1.0);
  Knot k = standingKnot(s);
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.0, 1e-15);
  // Identity orientation, rho' = (0, 0.5, 0, 0.25): omega = (1, 0, 0.5) (body x and z).
  k.set(kBaseQuaternion, {1.0, 0.0, 0.0, 0.0});
  k.set(kBaseQuaternionRate, {0.0, 0.5, 0.0, 0.25});
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.5 * (1.0 + 3.0 * 0.25), 1e-15);
  // Rotated by 90 degrees about z, rho' = (0, 0, 0, s/2): yaw rate 1 about body z.
  const double c = std::cos(M_PI / 4), sn = std::sin(M_PI / 4);
  k.set(kBaseQuaternion, {c, 0.0, 0.0, sn});
  k.set(kBaseQuaternionRate, {-sn / 2, 0.0, 0.0, c / 2});
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.5 * 3.0, 1e-15);
  // A change of the norm only (rho' parallel to rho) is no rotation: zero.
  k.set(kBaseQuaternionRate, {c, 0.0, 0.0, sn});
  Evaluated e = evaluate(*s.problem, *t.function, k.z);
  EXPECT_NEAR(e.value, 0.0, 1e-15);
  expectDerivativesPass(s, 9401, 0.5);
  expectBuildError("lynx", "  - {plugin: base_angular_velocity, weights: [1, 2]}\n",
                   {"key 'weights'"});
}
