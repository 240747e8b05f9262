// floating_base: variables, bounds, initial state and guess, dynamics values and
// derivatives, parameter errors.
#include <Eigen/Geometry>
#include <cmath>

#include "support.hpp"

namespace walking_test {
namespace {

using Eigen::Vector3d;
using Eigen::Vector4d;
using Eigen::VectorXd;

constexpr double kDeg = M_PI / 180.0;

// lynx with floating_base parameters `fb` (YAML map text, without braces).
Problem lynxBase(const std::string& fb, const std::string& robot = lynxRobotConfig()) {
  std::string text = problemConfig(robot, "", {});
  const std::string from = "{plugin: floating_base}";
  text.replace(text.find(from), from.size(),
               "{plugin: floating_base" + (fb.empty() ? "" : ", " + fb) + "}");
  return build(text);
}

double bound(const Problem& s, const std::string& var, const std::string& joint, bool upper) {
  const VariableInfo& v = s.problem->layout.get(var);
  const int j = robotOf(s)->model->jointIndex(joint);
  return upper ? v.spec.upper.at(j) : v.spec.lower.at(j);
}

TEST(FloatingBase, DeclaresTheWalkingVariables) {
  Problem s = lynxBase("");
  const VariableLayout& L = s.problem->layout;
  auto robot = robotOf(s);
  struct Expect {
    const char* name;
    VariableKind kind;
    int size;
    const char* first_column;
  };
  for (const Expect& e :
       {Expect{kBasePosition, VariableKind::State, 3, "base_x"},
        Expect{kBaseQuaternion, VariableKind::State, 4, "base_qw"},
        Expect{kJoints, VariableKind::State, 23, "joint.torso_pitch"},
        Expect{kBaseVelocity, VariableKind::Control, 3, "base_v_x"},
        Expect{kBaseQuaternionRate, VariableKind::Control, 4, "base_qdot_w"},
        Expect{kJointVelocities, VariableKind::Control, 23, "joint_velocity.torso_pitch"}}) {
    const VariableInfo& v = L.get(e.name);
    EXPECT_EQ(v.spec.kind, e.kind) << e.name;
    EXPECT_EQ(v.spec.size, e.size) << e.name;
    EXPECT_EQ(columnNames(v.spec).at(0), e.first_column) << e.name;
    EXPECT_EQ(v.spec.owner, "floating_base") << e.name;
    EXPECT_FALSE(v.spec.doc.empty()) << e.name;
  }
  EXPECT_EQ(columnNames(L.get(kBaseQuaternion).spec).back(), "base_qz");
  EXPECT_EQ(columnNames(L.get(kJoints).spec).back(), "joint.r_ankle_roll");
  // Joint bounds: the URDF limits (lynx README: knee [-2.1, 0], hip pitch [-0.5, 1.9]).
  EXPECT_DOUBLE_EQ(bound(s, kJoints, "l_knee", false), -2.1);
  EXPECT_DOUBLE_EQ(bound(s, kJoints, "l_knee", true), 0.0);
  EXPECT_DOUBLE_EQ(bound(s, kJoints, "r_hip_pitch", true), 1.9);
  for (int j = 0; j < robot->model->numJoints(); ++j) {
    EXPECT_EQ(L.get(kJoints).spec.lower[j], robot->model->jointLowerLimits()[j]);
    EXPECT_EQ(L.get(kJoints).spec.upper[j], robot->model->jointUpperLimits()[j]);
  }
  // Velocity bounds of reference-settings.md: legs 2, torso 0.6, arms 1 rad/s.
  for (const char* j : {"l_hip_pitch", "r_hip_yaw", "l_knee", "r_ankle_roll"}) {
    EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, j, true), 2.0) << j;
    EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, j, false), -2.0) << j;
  }
  for (const char* j : {"torso_pitch", "torso_roll", "torso_yaw"})
    EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, j, true), 0.6) << j;
  for (const char* j : {"l_shoulder_pitch", "r_shoulder_yaw", "l_elbow", "r_elbow"})
    EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, j, true), 1.0) << j;
  // The base is unbounded.
  EXPECT_TRUE(L.get(kBasePosition).spec.lower.empty());
  EXPECT_TRUE(L.get(kBaseQuaternionRate).spec.upper.empty());
}

TEST(FloatingBase, InitialStateIsTheStandingConfigurationAndTheGuessIsTranslated) {
  Problem s = lynxBase("");
  const OcpProblem& P = *s.problem;
  auto robot = robotOf(s);
  const VectorXd& q = robot->initial_q;
  auto state = [&](const std::vector<double>& z) {
    VectorXd x(q.size());
    x << get(s, z, kBasePosition), get(s, z, kBaseQuaternion), get(s, z, kJoints);
    return x;
  };
  std::vector<double> x0 = P.initial_state;
  x0.resize(P.layout.knotSize());
  EXPECT_EQ(state(x0), q);
  for (const char* v : {kBasePosition, kBaseQuaternion, kJoints}) {
    const VariableInfo& info = P.layout.get(v);
    for (int i = 0; i < info.spec.size; ++i)
      EXPECT_TRUE(P.initial_state_fixed[info.offset + i]) << v;
  }
  ASSERT_EQ(P.initial_guess.size(), 4u);
  EXPECT_EQ(state(P.initial_guess[0]), q);
  for (int k = 1; k < 4; ++k) {
    VectorXd expected = q;
    expected.head<3>() += Vector3d(0.05, 0, 0);  // guess_translation
    EXPECT_EQ(state(P.initial_guess[k]), expected) << "knot " << k;
  }
  for (const auto& z : P.initial_guess)
    for (const char* v : {kBaseVelocity, kBaseQuaternionRate, kJointVelocities})
      EXPECT_EQ(get(s, z, v).norm(), 0.0) << v;
}

TEST(FloatingBase, DynamicsValues) {
  Problem s = lynxBase("");
  const OcpProblem& P = *s.problem;
  std::mt19937 rng(testSeed());
  std::uniform_real_distribution<double> u(-1, 1);
  auto random = [&](int n) {
    VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = u(rng);
    return v;
  };
  auto data = P.dynamics->createData();
  for (double norm : {1.0, 0.8, 1.3}) {
    std::vector<double> z(P.layout.knotSize(), 0.0);
    const Vector4d rho = norm * random(4).normalized();
    const Vector3d v = random(3);
    const VectorXd qdot = random(4), sdot = random(23);
    set(s, z, kBaseQuaternion, rho);
    set(s, z, kBaseVelocity, v);
    set(s, z, kBaseQuaternionRate, qdot);
    set(s, z, kJointVelocities, sdot);
    set(s, z, kJoints, random(23));
    std::vector<double> xdot(P.layout.numStates());
    P.dynamics->evaluate(z.data(), KnotContext{}, *data, xdot.data());
    // R(rho) is homogeneous of degree 2: |rho|^2 times the rotation of rho / |rho|.
    const Eigen::Quaterniond unit(rho[0] / norm, rho[1] / norm, rho[2] / norm, rho[3] / norm);
    const Vector3d expected = norm * norm * (unit.toRotationMatrix() * v);
    EXPECT_LT((get(s, xdot, kBasePosition) - expected).norm(), 1e-12) << norm;
    EXPECT_EQ(get(s, xdot, kBaseQuaternion), qdot);
    EXPECT_EQ(get(s, xdot, kJoints), sdot);
  }
}

TEST(FloatingBase, DynamicsDerivativesAwayFromTheGuess) {
  for (const bool icub : {false, true}) {
    if (icub && !haveIcub()) continue;
    Problem s = icub ? build(problemConfig(icubRobot(kIcubFlatPosture), "", {})) : lynxBase("");
    CheckOptions opt;
    opt.seed = testSeed(7);
    opt.sample_scale = 0.5;
    opt.points = 4;
    for (const Fn& fn : allFunctions(s)) {
      CheckReport r = checkFunction(*fn.f, fn.bound.input_names, "floating_base",
                                    fn.local(s.problem->initial_guess[1]), KnotContext{}, opt);
      EXPECT_TRUE(r.passed) << (icub ? "iCub: " : "lynx: ") << r.summary();
    }
    CheckOptions whole;
    whole.seed = testSeed(8);
    whole.sample_scale = 0.1;
    CheckReport r = checkProblem(*s.problem, whole);
    EXPECT_TRUE(r.passed) << r.summary();
  }
}

TEST(FloatingBase, PositionLimitsOverrideTheUrdfInDegrees) {
  Problem s = lynxBase("position_limits: {l_shoulder_roll: [10, 150], r_knee: [-90, 0]}");
  EXPECT_NEAR(bound(s, kJoints, "l_shoulder_roll", false), 10 * kDeg, 1e-15);
  EXPECT_NEAR(bound(s, kJoints, "l_shoulder_roll", true), 150 * kDeg, 1e-15);
  EXPECT_NEAR(bound(s, kJoints, "r_knee", false), -90 * kDeg, 1e-15);
  EXPECT_DOUBLE_EQ(bound(s, kJoints, "r_shoulder_roll", false), 0.0);  // untouched
}

TEST(FloatingBase, VelocityLimitsByNameAndPattern) {
  // A name wins over a pattern; unmatched joints get the default; never above the URDF (6).
  Problem s = lynxBase(
      "velocity_limits: {l_knee: 1.5, '*_knee': 3, '*_hip_*': 100}, default_velocity_limit: 0.7");
  EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, "l_knee", true), 1.5);
  EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, "r_knee", true), 3.0);
  EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, "l_hip_roll", true), 6.0);
  EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, "torso_yaw", true), 0.7);
  EXPECT_DOUBLE_EQ(bound(s, kJointVelocities, "l_elbow", false), -0.7);
  // The default patterns may match nothing: a legs-only robot builds with the defaults.
  const std::string legs =
      "robot:\n  plugin: urdf_robot\n  urdf: $DATA/robots/lynx/model.urdf\n"
      "  joints: [l_knee, r_knee]\n"
      "  feet: {left: {frame: l_sole, points: [[0, 0, 0]]}, right: {frame: r_sole, points: "
      "[[0, 0, 0]]}}\n";
  Problem l = lynxBase("", legs);
  EXPECT_DOUBLE_EQ(bound(l, kJointVelocities, "r_knee", true), 2.0);
}

TEST(FloatingBaseErrors, PositionLimits) {
  expectErrorContaining<ConfigError>(
      [] { lynxBase("position_limits: {l_knee: [0, -90]}"); },
      {"key 'position_limits'", "joint 'l_knee'", "lower 0 must be below upper -90"});
  expectErrorContaining<ConfigError>(
      [] { lynxBase("position_limits: {l_kne: [-90, 0]}"); },
      {"key 'position_limits'", "'l_kne' is not a controlled joint", "did you mean 'l_knee'"});
  expectErrorContaining<ConfigError>([] { lynxBase("position_limits: {l_knee: -90}"); },
                                     {"key 'position_limits'", "expected [lower, upper]"});
  expectErrorContaining<ConfigError>([] { lynxBase("position_limits: {l_knee: [.nan, 0]}"); },
                                     {"key 'position_limits'", "not a finite number"});
  // The standing posture (shoulder roll 0.2 rad = 11.46 deg) must stay inside.
  expectErrorContaining<ConfigError>(
      [] { lynxBase("position_limits: {l_shoulder_roll: [15, 150]}"); },
      {"key 'position_limits'", "joint 'l_shoulder_roll' = 11.4592 deg",
       "outside its limits [15, 150] deg"});
}

TEST(FloatingBaseErrors, VelocityLimits) {
  expectErrorContaining<ConfigError>(
      [] { lynxBase("velocity_limits: {'l_*': 1, '*_knee': 2}"); },
      {"key 'velocity_limits'", "joint 'l_knee' matches both", "own entry"});
  expectErrorContaining<ConfigError>(
      [] { lynxBase("velocity_limits: {'*_wrist': 1}"); },
      {"key 'velocity_limits'", "pattern '*_wrist' matches no controlled joint"});
  expectErrorContaining<ConfigError>(
      [] { lynxBase("velocity_limits: {l_knee: 0}"); },
      {"key 'velocity_limits'", "'l_knee': the bound must be positive"});
  expectErrorContaining<ConfigError>(
      [] { lynxBase("velocity_limits: {l_kne: 1}"); },
      {"key 'velocity_limits'", "'l_kne' is not a controlled joint", "did you mean 'l_knee'"});
  expectErrorContaining<ConfigError>([] { lynxBase("velocity_limits: {l_knee: fast}"); },
                                     {"key 'velocity_limits'", "expected a number, got 'fast'"});
  expectErrorContaining<ConfigError>([] { lynxBase("default_velocity_limit: -1"); },
                                     {"key 'default_velocity_limit'", "out of range"});
}

TEST(FloatingBaseErrors, NeedsTheRobot) {
  expectErrorContaining<ConfigError>(
      [] {
        build(
            "horizon: {intervals: 2, dt: 0.1}\ndynamics: [{plugin: floating_base}]\n"
            "integrator: {plugin: trapezoidal}\ntranscription: {plugin: multiple_shooting}\n"
            "solver: {plugin: ipopt}\n");
      },
      {"floating_base", "robot"});
}

}  // namespace
}  // namespace walking_test
