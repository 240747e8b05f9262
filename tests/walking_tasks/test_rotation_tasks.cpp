// frame_orientation and foot_yaw, and the quaternion algebra behind them.
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "ocelot/robot/model.hpp"
#include "rotation_math.hpp"
#include "task_test_support.hpp"

using namespace ocelot;
using namespace ocelot::walking;
using namespace ocelot::walking::test;

namespace {

void setYaw(Knot& k, double theta) {
  k.set(kBaseQuaternion, {std::cos(theta / 2), 0.0, 0.0, std::sin(theta / 2)});
}

double quaternionTaskOf(const Eigen::Matrix3d& M) {
  // quaternionError(R, Rs) with Rs = I and R = M.
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  return walking::tasks::quaternionError(M.data(), I.data());
}

}  // namespace

// ---- the quaternion of a rotation -----------------------------------------------------

TEST(RotationToQuaternion, MatchesEigenWithPositiveRealPartOnEveryBranch) {
  const unsigned seed = 8101;
  std::printf("[ seed     ] %u\n", seed);
  std::mt19937 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> angle(0.0, M_PI);
  int branch[4] = {0, 0, 0, 0};
  for (int trial = 0; trial < 2000; ++trial) {
    Eigen::Vector3d axis(n(rng), n(rng), n(rng));
    axis.normalize();
    // Include angles close to pi, where the trace branch is not taken.
    const double a = trial % 4 == 0 ? M_PI - 1e-3 * angle(rng) : angle(rng);
    const Eigen::Matrix3d R = Eigen::AngleAxisd(a, axis).toRotationMatrix();
    double m[3][3];
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) m[i][j] = R(i, j);
    double q[4];
    walking::tasks::rotationToQuaternion(m, q);
    Eigen::Quaterniond e(R);
    if (e.w() < 0) e.coeffs() *= -1.0;
    EXPECT_GE(q[0], 0.0);
    EXPECT_NEAR(q[0], e.w(), 1e-12);
    EXPECT_NEAR(q[1], e.x(), 1e-12);
    EXPECT_NEAR(q[2], e.y(), 1e-12);
    EXPECT_NEAR(q[3], e.z(), 1e-12);
    const double t = R.trace();
    const int b = (t >= R(0, 0) && t >= R(1, 1) && t >= R(2, 2)) ? 0
                  : (R(0, 0) >= R(1, 1) && R(0, 0) >= R(2, 2))   ? 1
                  : R(1, 1) >= R(2, 2)                           ? 2
                                                                 : 3;
    ++branch[b];
    // The task value: 1 - w = 1 - cos(angle / 2).
    EXPECT_NEAR(quaternionTaskOf(R), 1.0 - std::cos(a / 2), 1e-12);
  }
  for (int b = 0; b < 4; ++b) EXPECT_GT(branch[b], 10) << "branch " << b << " not exercised";
}

// ---- frame_orientation ----------------------------------------------------------------

TEST(FrameOrientation, ValueIsOneMinusCosHalfAngleOfTheError) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: frame_orientation}\n"));
  const CostTerm& t = costOf(s, "frame_orientation");
  EXPECT_DOUBLE_EQ(t.weight.weight, 900.0);
  Knot k = standingKnot(s);
  // Minimum at the standing orientation (the default R*).
  expectMinimum(*s.problem, *t.function, k.z, 0.0, 1e-14, 1e-12);
  // The whole robot yawed by theta: R*^T R is a rotation by theta.
  for (double theta : {0.1, -0.7, 2.0, 3.0}) {
    setYaw(k, theta);
    EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 1.0 - std::cos(theta / 2), 1e-12)
        << theta;
  }
  // Past pi the positive-real-part quaternion is the short way round.
  setYaw(k, 1.5 * M_PI);
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 1.0 - std::cos(M_PI / 4), 1e-12);
}

TEST(FrameOrientation, RollPitchYawReference) {
  // lynx stands with a level pelvis and torso_pitch 0.1 about +y: neck_2 is at Ry(0.1).
  ocelot::Setup s =
      build(problemYaml("lynx",
                        "  - {plugin: frame_orientation, rpy: [0, 0.1, 0]}\n"
                        "  - {plugin: frame_orientation, name: level, rpy: [0, 0, 0]}\n"
                        "  - {plugin: frame_orientation, name: turned, rpy: [0.2, 0.1, 0.4]}\n"));
  Knot k = standingKnot(s);
  EXPECT_NEAR(evaluate(*s.problem, *costOf(s, "frame_orientation").function, k.z).value, 0.0,
              1e-14);
  EXPECT_NEAR(evaluate(*s.problem, *costOf(s, "level").function, k.z).value, 1.0 - std::cos(0.05),
              1e-12);
  // Against an independent R* = Rz(0.4) Ry(0.1) Rx(0.2) with Eigen's angle-axis.
  const Eigen::Matrix3d Rs = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) *
                              Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()) *
                              Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()))
                                 .toRotationMatrix();
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.1, Eigen::Vector3d::UnitY()).toRotationMatrix();
  const double angle = Eigen::AngleAxisd(Rs.transpose() * R).angle();
  EXPECT_NEAR(evaluate(*s.problem, *costOf(s, "turned").function, k.z).value,
              1.0 - std::cos(angle / 2), 1e-12);
}

TEST(FrameOrientation, Derivatives) {
  ocelot::Setup s = build(problemYaml(
      "lynx",
      "  - {plugin: frame_orientation}\n"
      "  - {plugin: frame_orientation, name: hand, frame: l_hand, rpy: [0.3, -0.2, 1.0]}\n"));
  expectDerivativesPass(s, 8201);
  expectDerivativesPass(s, 8202, 0.3);
  if (!haveIcub()) GTEST_SKIP() << "iCub model not found at " << icubPath();
  ocelot::Setup i =
      build(problemYaml("icub", "  - {plugin: frame_orientation, rpy: [0.1, 0.2, 0.3]}\n"));
  expectDerivativesPass(i, 8203, 0.1);
}

TEST(FrameOrientation, BadInput) {
  expectBuildError("lynx", "  - {plugin: frame_orientation, frame: neck_3}\n",
                   {"key 'frame'", "neck_3", "neck_2"});
  expectBuildError("lynx", "  - {plugin: frame_orientation, rpy: [0, 1]}\n", {"key 'rpy'"});
  std::string y = problemYaml("lynx", "  - {plugin: frame_orientation}\n");
  replaceOnce(y, "name: base_q, kind: state, size: 4", "name: base_quat, kind: state, size: 4");
  replaceOnce(y, "state: base_q,", "state: base_quat,");
  expectErrorContaining<ConfigError>([&] { build(y); }, {"base_q", "frame_orientation"});
}

// ---- foot_yaw ---------------------------------------------------------------------------

TEST(FootYaw, ValueMinimumAndRuntimeParameter) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: foot_yaw}\n"));
  const CostTerm& t = costOf(s, "foot_yaw");
  EXPECT_DOUBLE_EQ(t.weight.weight, 10000.0);
  Knot k = standingKnot(s);
  expectMinimum(*s.problem, *t.function, k.z, 0.0, 1e-14, 1e-12);
  // Both soles yawed by theta: 2 x 1/2 sin^2 theta.
  for (double theta : {0.2, -0.5, 1.2}) {
    setYaw(k, theta);
    EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, std::pow(std::sin(theta), 2), 1e-12);
  }
  // With the left leg straight, its hip yaw turns only that sole about the vertical:
  // 1/2 sin^2.
  Knot h = standingKnot(s);
  const robot::Model& m = *lynxRobot()->model;
  for (const char* j : {"l_hip_pitch", "l_knee", "l_ankle_pitch"})
    h.var(kJoints)[m.jointIndex(j)] = 0.0;
  h.var(kJoints)[m.jointIndex("l_hip_yaw")] = 0.3;
  EXPECT_NEAR(evaluate(*s.problem, *t.function, h.z).value, 0.5 * std::pow(std::sin(0.3), 2),
              1e-12);
  // A heading of theta: the yawed robot is at the minimum again.
  ProblemComponent& c = s.problem->component("foot_yaw");
  EXPECT_EQ(c.runtimeParameterNames(), std::vector<std::string>{"yaw"});
  EXPECT_EQ(c.runtimeParameter("yaw"), std::vector<double>{0.0});
  c.setRuntimeParameter("yaw", {1.2});
  EXPECT_EQ(c.runtimeParameter("yaw"), std::vector<double>{1.2});
  EXPECT_NEAR(evaluate(*s.problem, *t.function, k.z).value, 0.0, 1e-14);
  expectErrorContaining<ConfigError>(
      [&] {
        c.setRuntimeParameter("yaw", {1.0, 2.0});
      },
      {"'yaw'", "needs 1 values, got 2"});
  ocelot::Setup y = build(problemYaml("lynx", "  - {plugin: foot_yaw, yaw: -0.4}\n"));
  Knot ky = standingKnot(y);
  setYaw(ky, -0.4);
  EXPECT_NEAR(evaluate(*y.problem, *costOf(y, "foot_yaw").function, ky.z).value, 0.0, 1e-14);
}

TEST(FootYaw, BadInput) {
  expectBuildError("lynx", "  - {plugin: foot_yaw, yaw: north}\n", {"key 'yaw'"});
  expectBuildError("lynx", "  - {plugin: foot_yaw, weight: [1, 2]}\n", {"key 'weight'"});
}

TEST(FootYaw, DerivativesAndIcub) {
  ocelot::Setup s = build(problemYaml("lynx", "  - {plugin: foot_yaw, yaw: 0.2}\n"));
  expectDerivativesPass(s, 8301);
  expectDerivativesPass(s, 8302, 0.3);
  // The Hessian pattern does not couple the two legs (the cost is a sum over feet).
  const KnotFunction& f = *costOf(s, "foot_yaw").function;
  const robot::Model& m = *lynxRobot()->model;
  const int l = 7 + m.jointIndex("l_knee"), r = 7 + m.jointIndex("r_knee");
  for (int k = 0; k < f.hessianSparsity().nnz(); ++k)
    EXPECT_FALSE(f.hessianSparsity().rows[k] == std::max(l, r) &&
                 f.hessianSparsity().cols[k] == std::min(l, r));
  if (!haveIcub()) GTEST_SKIP() << "iCub model not found at " << icubPath();
  // iCub's root x axis points backward; the test robot turns it so that the left sole is
  // flat along world x, and the task reads the sole frames: near zero at standing (the
  // posture's hip yaws of -0.131 deg turn the right sole by about 0.26 deg).
  ocelot::Setup i = build(problemYaml("icub", "  - {plugin: foot_yaw}\n"));
  const KnotFunction& fi = *costOf(i, "foot_yaw").function;
  Knot k = standingKnot(i);
  EXPECT_LT(evaluate(*i.problem, fi, k.z).value, 1e-4);
  // The whole robot turned by 0.5 rad about world z: sum of 1/2 (Rz(0.5) x_sole)_y^2 with
  // the standing sole axes from forward kinematics.
  const auto robot = icubRobot();
  robot::Data d(*robot->model);
  robot::computeKinematics(*robot->model, d, robot->initial_q);
  const Eigen::Matrix3d Rz = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double expected = 0.0;
  for (const Foot& f : robot->feet) {
    const Eigen::Vector3d x = Rz * robot::frameRotation(*robot->model, d, f.frame_index).col(0);
    expected += 0.5 * x.y() * x.y();
  }
  const Eigen::Quaterniond q0(k.var(kBaseQuaternion)[0], k.var(kBaseQuaternion)[1],
                              k.var(kBaseQuaternion)[2], k.var(kBaseQuaternion)[3]);
  const Eigen::Quaterniond q = Eigen::Quaterniond(Rz) * q0;
  k.set(kBaseQuaternion, {q.w(), q.x(), q.y(), q.z()});
  EXPECT_NEAR(evaluate(*i.problem, fi, k.z).value, expected, 1e-12);
  EXPECT_NEAR(expected, std::pow(std::sin(0.5), 2), 5e-3);
  expectDerivativesPass(i, 8303, 0.1);
}
