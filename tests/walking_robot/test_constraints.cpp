// The robot constraints: zero at the standing configuration, values against
// independent computations, the quaternion-rate map, derivative checks, sparsity,
// errors and a per-knot micro-benchmark on iCub.
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <set>

#include "quaternion.hpp"
#include "support.hpp"

namespace walking_test {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::Vector4d;
using Eigen::VectorXd;

Problem lynxAll() {
  return buildAll(lynxRobotConfig());
}
Problem icubAll() {
  return buildAll(icubRobot(kIcubFlatPosture));
}

// Hamilton product, w first.
Vector4d quatMul(const Vector4d& a, const Vector4d& b) {
  Vector4d r;
  r[0] = a[0] * b[0] - a.tail<3>().dot(b.tail<3>());
  r.tail<3>() = a[0] * b.tail<3>() + b[0] * a.tail<3>() + a.tail<3>().cross(b.tail<3>());
  return r;
}
Vector4d quatExp(const Vector3d& v) {  // exp(v / 2) for an angular displacement v
  const double a = 0.5 * v.norm();
  Vector4d e;
  e[0] = std::cos(a);
  e.tail<3>() = a > 0 ? Vector3d(std::sin(a) / v.norm() * v) : Vector3d(0.5 * v);
  return e;
}

struct Rng {
  std::mt19937 gen;
  explicit Rng(unsigned seed) : gen(seed) {}
  double operator()(double lo = -1, double hi = 1) {
    return std::uniform_real_distribution<double>(lo, hi)(gen);
  }
  VectorXd vec(int n, double lo = -1, double hi = 1) {
    VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = (*this)(lo, hi);
    return v;
  }
};

// The standing knot with consistent com and contact points (velocities are zero).
std::vector<double> consistentStandingKnot(const Problem& s) {
  auto robot = robotOf(s);
  std::vector<double> z = s.problem->initial_guess[0];
  robot::Data d(*robot->model);
  robot::computeKinematics(*robot->model, d, robot->initial_q);
  robot::computeCentroidal(*robot->model, d);
  set(s, z, kCom, robot::centerOfMass(*robot->model, d));
  set(s, z, kMomentum, VectorXd::Zero(6));
  for (const Foot& f : robot->feet)
    for (size_t i = 0; i < f.points.size(); ++i)
      set(s, z, pointPosition(f.name, static_cast<int>(i)),
          robot::framePosition(*robot->model, d, f.frame_index, f.points[i]));
  return z;
}

void expectSatisfiedAtStanding(const Problem& s, const std::string& robot_name) {
  const std::vector<double> z = consistentStandingKnot(s);
  int equalities = 0;
  for (const Fn& fn : allFunctions(s)) {
    if (!fn.term) continue;
    const std::vector<double> v = fn.eval(z);
    for (size_t r = 0; r < v.size(); ++r) {
      if (fn.term->lower[r] == fn.term->upper[r]) {
        ++equalities;
        EXPECT_NEAR(v[r], fn.term->lower[r], 1e-12)
            << robot_name << ": " << fn.f->name() << " " << fn.f->outputName(static_cast<int>(r));
      } else {
        EXPECT_GE(v[r], fn.term->lower[r]) << robot_name << ": " << fn.f->name();
        EXPECT_LE(v[r], fn.term->upper[r]) << robot_name << ": " << fn.f->name();
      }
    }
  }
  EXPECT_EQ(equalities, 3 + 3 + 24 + 1) << robot_name;
}

TEST(RobotConstraints, SatisfiedAtTheStandingConfigurationOfLynx) {
  expectSatisfiedAtStanding(lynxAll(), "lynx");
}

TEST(RobotConstraints, SatisfiedAtTheStandingConfigurationOfIcub) {
  SKIP_WITHOUT_ICUB();
  expectSatisfiedAtStanding(icubAll(), "iCub");
}

// ---- values against independent computations ---------------------------------------------

TEST(RobotConstraints, LynxStandingValuesMatchItsReadme) {
  Problem s = lynxAll();
  std::vector<double> z = s.problem->initial_guess[0];
  // robots/lynx/README.md: the CoM is 0.5265 m above the soles, 5.7 mm ahead of their centres.
  set(s, z, kCom, Vector3d(0.0057, 0, 0.5265));
  for (double v : constraintNamed(s, "com_consistency").eval(z)) EXPECT_NEAR(v, 0.0, 1e-4);
  // Sole centres at y = +-0.07, corners +-0.08 x +-0.04 around them, on the ground.
  for (const char* foot : {"left", "right"})
    for (int i = 0; i < 4; ++i)
      set(s, z, pointPosition(foot, i),
          Vector3d(i < 2 ? 0.08 : -0.08, (foot[0] == 'l' ? 0.07 : -0.07) + (i % 2 ? -0.04 : 0.04),
                   0.0));
  for (const char* foot : {"left", "right"})
    for (double v : constraintNamed(s, std::string(foot) + "_contact_kinematics").eval(z))
      EXPECT_NEAR(v, 0.0, 1e-9) << foot;
  // The left sole is 0.14 m to the left of the right one.
  const Fn lateral = constraintNamed(s, "feet_lateral_distance");
  EXPECT_NEAR(lateral.eval(z)[0], 0.14, 1e-9);
  EXPECT_DOUBLE_EQ(lateral.term->lower[0], 0.10);  // paper Sec. II-F default
  // Side by side: no sagittal distance; bounded both ways by the default 0.25 m.
  const Fn sagittal = constraintNamed(s, "feet_sagittal_distance");
  EXPECT_NEAR(sagittal.eval(z)[0], 0.0, 1e-9);
  EXPECT_DOUBLE_EQ(sagittal.term->lower[0], -0.25);
  EXPECT_DOUBLE_EQ(sagittal.term->upper[0], 0.25);
  // Half the standing CoM height.
  const Fn height = constraintNamed(s, "com_height");
  EXPECT_NEAR(height.term->lower[0], 0.5 * 0.5265, 1e-4);
  EXPECT_EQ(height.term->upper[0], kInf);
  EXPECT_DOUBLE_EQ(height.eval(z)[0], 0.5265);
}

TEST(RobotConstraints, ParametersSetTheBounds) {
  Problem s = build(problemConfig(lynxRobotConfig(),
                                  "constraints:\n  - {plugin: feet_lateral_distance, min_distance: "
                                  "0.2}\n  - {plugin: com_height_bound, fraction: 0.8}",
                                  {kCom}));
  EXPECT_DOUBLE_EQ(constraintNamed(s, "feet_lateral_distance").term->lower[0], 0.2);
  EXPECT_NEAR(constraintNamed(s, "com_height").term->lower[0], 0.8 * 0.5265, 1e-4);
}

// Random configurations (unit quaternion) for the independent checks.
struct RandomKnot {
  std::vector<double> z;
  VectorXd q;
  RandomKnot(const Problem& s, Rng& rng) : z(s.problem->initial_guess[0]) {
    auto robot = robotOf(s);
    const int n = robot->model->numJoints();
    q = robot->initial_q;
    q.head<3>() += rng.vec(3, -0.3, 0.3);
    q.segment<4>(3) = rng.vec(4).normalized();
    for (int j = 0; j < n; ++j)
      q[7 + j] = std::clamp(q[7 + j] + rng(-0.3, 0.3), robot->model->jointLowerLimits()[j],
                            robot->model->jointUpperLimits()[j]);
    set(s, z, kBasePosition, q.head<3>());
    set(s, z, kBaseQuaternion, q.segment<4>(3));
    set(s, z, kJoints, q.tail(n));
  }
};

TEST(RobotConstraints, KinematicValuesMatchTheWorldFormulas) {
  for (const bool icub : {false, true}) {
    if (icub && !haveIcub()) continue;
    Problem s = icub ? icubAll() : lynxAll();
    auto robot = robotOf(s);
    const robot::Model& m = *robot->model;
    Rng rng(testSeed(11));
    for (int trial = 0; trial < 5; ++trial) {
      RandomKnot k(s, rng);
      robot::Data d(m);
      robot::computeKinematics(m, d, k.q);
      robot::computeCentroidal(m, d);
      // Contact points: each point moved by the frame pose, one library call per point.
      for (const Foot& f : robot->feet) {
        for (size_t i = 0; i < f.points.size(); ++i)
          set(s, k.z, pointPosition(f.name, static_cast<int>(i)), Vector3d::Zero());
        const std::vector<double> v = constraintNamed(s, f.name + "_contact_kinematics").eval(k.z);
        const Matrix3d R = robot::frameRotation(m, d, f.frame_index);
        const Vector3d o = robot::framePosition(m, d, f.frame_index);
        for (size_t i = 0; i < f.points.size(); ++i)
          EXPECT_LT((Eigen::Map<const Vector3d>(&v[3 * i]) + o + R * f.points[i]).norm(), 1e-12);
      }
      // Lateral distance: e_2^T R_r^T (p_l - p_r) with world quantities.
      const Foot& l = robot->foot("left", "test");
      const Foot& r = robot->foot("right", "test");
      const Vector3d rel =
          robot::frameRotation(m, d, r.frame_index).transpose() *
          (robot::framePosition(m, d, l.frame_index) - robot::framePosition(m, d, r.frame_index));
      EXPECT_NEAR(constraintNamed(s, "feet_lateral_distance").eval(k.z)[0], rel.y(), 1e-12);
      EXPECT_NEAR(constraintNamed(s, "feet_sagittal_distance").eval(k.z)[0], rel.x(), 1e-12);
      // CoM.
      set(s, k.z, kCom, Vector3d::Zero());
      const std::vector<double> c = constraintNamed(s, "com_consistency").eval(k.z);
      EXPECT_LT((Eigen::Map<const Vector3d>(c.data()) + robot::centerOfMass(m, d)).norm(), 1e-12);
      // Unit quaternion.
      set(s, k.z, kBaseQuaternion, 2.0 * k.q.segment<4>(3));
      EXPECT_NEAR(constraintNamed(s, "unit_quaternion").eval(k.z)[0], 3.0, 1e-12);
    }
  }
}

// omega from the rotation itself: R(t)^T R'(t) = S(omega), R'(t) by central differences of
// the library's base rotation along rho(t) = rho + t u.
Vector3d omegaFromRotation(const robot::Model& m, const VectorXd& q, const Vector4d& u) {
  robot::Data d(m);
  const robot::FrameIndex base = m.frameIndex(m.baseLink());
  auto R = [&](double t) {
    VectorXd qt = q;
    qt.segment<4>(3) += t * u;
    robot::computeKinematics(m, d, qt);
    return Matrix3d(robot::frameRotation(m, d, base));
  };
  const double h = 1e-6;
  const Matrix3d S = R(0).transpose() * (R(h) - R(-h)) / (2 * h);
  return Vector3d(S(2, 1), S(0, 2), S(1, 0));
}

TEST(RobotConstraints, MomentumMatchesTheCmmWithTheBodyAngularVelocity) {
  for (const bool icub : {false, true}) {
    if (icub && !haveIcub()) continue;
    Problem s = icub ? icubAll() : lynxAll();
    auto robot = robotOf(s);
    const robot::Model& m = *robot->model;
    const int n = m.numJoints();
    Rng rng(testSeed(12));
    for (int trial = 0; trial < 5; ++trial) {
      RandomKnot k(s, rng);
      // A rate tangent to the unit sphere: rho' = rho (x) (0, omega / 2).
      const Vector3d omega0 = rng.vec(3, -2, 2);
      const Vector4d rho = k.q.segment<4>(3);
      const Vector4d u = quatMul(rho, Vector4d(0, omega0[0] / 2, omega0[1] / 2, omega0[2] / 2));
      const VectorXd v = rng.vec(3), sdot = rng.vec(n), h = rng.vec(6);
      set(s, k.z, kBaseQuaternionRate, u);
      set(s, k.z, kBaseVelocity, v);
      set(s, k.z, kJointVelocities, sdot);
      set(s, k.z, kMomentum, h);
      const Vector3d omega = omegaFromRotation(m, k.q, u);
      EXPECT_LT((omega - omega0).norm(), 1e-7);
      robot::Data d(m);
      robot::computeKinematics(m, d, k.q);
      robot::computeCentroidal(m, d);
      MatrixXd cmm(6, m.nv());
      robot::centroidalMomentumMatrix(m, d, cmm);
      VectorXd nu(m.nv());
      nu << v, omega, sdot;  // the base linear velocity too: it has no angular effect
      const Vector3d expected = h.tail<3>() - (cmm * nu).tail<3>();
      const std::vector<double> value = constraintNamed(s, "momentum_consistency").eval(k.z);
      EXPECT_LT((Eigen::Map<const Vector3d>(value.data()) - expected).norm(),
                1e-6 * (1 + expected.norm()))
          << (icub ? "iCub" : "lynx") << " trial " << trial;
    }
  }
}

TEST(QuaternionRateMap, OmegaIsTwiceGTimesTheQuaternionRate) {
  Rng rng(testSeed(13));
  for (int trial = 0; trial < 10; ++trial) {
    const Vector4d rho0 = rng.vec(4).normalized();
    const Vector3d omega = rng.vec(3, -3, 3);
    auto rho = [&](double t) { return quatMul(rho0, quatExp(omega * t)); };
    for (double t : {0.0, 0.3, 1.1}) {
      const double h = 1e-6;
      const Vector4d rate = (rho(t + h) - rho(t - h)) / (2 * h);
      EXPECT_LT((2.0 * quat::rateMap(rho(t)) * rate - omega).norm(), 1e-8) << trial << " " << t;
    }
    // G G^T = |rho|^2 I for any rho.
    const Vector4d any = 1.7 * rng.vec(4);
    EXPECT_LT((quat::rateMap(any) * quat::rateMap(any).transpose() -
               any.squaredNorm() * Matrix3d::Identity())
                  .norm(),
              1e-12);
  }
}

TEST(QuaternionRateMap, HelperDerivativesMatchFiniteDifferences) {
  Rng rng(testSeed(14));
  const double h = 1e-6, tol = 1e-7;
  for (int trial = 0; trial < 5; ++trial) {
    const Vector4d rho = 1.3 * rng.vec(4), u = rng.vec(4);
    const Vector3d v = rng.vec(3), l = rng.vec(3), g = rng.vec(3);
    quat::Mat34 Jr, Jt, Jg;
    quat::Mat4 Hr, Hg;
    for (int a = 0; a < 4; ++a) {
      const Vector4d e = Vector4d::Unit(a) * h;
      Jr.col(a) = (quat::rotate(rho + e, v) - quat::rotate(rho - e, v)) / (2 * h);
      Jt.col(a) = (quat::rotate(Vector4d(rho + e).cwiseProduct(Vector4d(1, -1, -1, -1)), l) -
                   quat::rotate(Vector4d(rho - e).cwiseProduct(Vector4d(1, -1, -1, -1)), l)) /
                  (2 * h);
      Jg.col(a) = (quat::rateMap(rho + e) * u - quat::rateMap(rho - e) * u) / (2 * h);
      Hr.col(a) = (quat::rotateJacobian(rho + e, v).transpose() * l -
                   quat::rotateJacobian(rho - e, v).transpose() * l) /
                  (2 * h);
      // d/d rho of d(g^T G(rho) u)/du = G(rho)^T g: rows u, columns rho.
      Hg.col(a) =
          (quat::rateMap(rho + e).transpose() * g - quat::rateMap(rho - e).transpose() * g) /
          (2 * h);
    }
    EXPECT_LT((quat::rotateJacobian(rho, v) - Jr).norm(), tol);
    EXPECT_LT((quat::rotateTransposeJacobian(rho, l) - Jt).norm(), tol);
    EXPECT_LT((quat::rateMapJacobian(u) - Jg).norm(), tol);
    EXPECT_LT((quat::rotateHessian(l, v) - Hr).norm(), tol);
    EXPECT_LT((quat::rateMapCross(g) - Hg).norm(), tol);
  }
}

// ---- derivatives ------------------------------------------------------------------------------

TEST(RobotConstraints, DerivativeCheckAtRandomPointsFarFromTheGuess) {
  for (const bool icub : {false, true}) {
    if (icub && !haveIcub()) continue;
    Problem s = icub ? icubAll() : lynxAll();
    std::vector<double> z0 = consistentStandingKnot(s);
    CheckOptions opt;
    opt.seed = testSeed(21);
    opt.points = 4;
    opt.sample_scale = 0.3;  // non-unit quaternions, large joint angles and rates
    for (const Fn& fn : allFunctions(s)) {
      CheckReport r = checkFunction(*fn.f, fn.bound.input_names, fn.f->name(), fn.local(z0),
                                    KnotContext{}, opt);
      EXPECT_TRUE(r.passed) << (icub ? "iCub: " : "lynx: ") << r.summary();
      EXPECT_EQ(r.functions_checked, 1);
    }
  }
}

TEST(RobotConstraints, WholeProblemPassesTheDerivativeChecker) {
  for (const bool icub : {false, true}) {
    if (icub && !haveIcub()) continue;
    Problem s = icub ? icubAll() : lynxAll();
    CheckOptions opt;
    opt.seed = testSeed(22);
    opt.sample_scale = 0.1;
    CheckReport r = checkProblem(*s.problem, opt);
    EXPECT_TRUE(r.passed) << r.summary();
  }
}

// ---- sparsity
// -------------------------------------------------------------------------------------

std::set<std::string> jacobianColumns(const Fn& fn) {
  std::set<std::string> cols;
  const Sparsity& J = fn.f->jacobianSparsity();
  for (int k = 0; k < J.nnz(); ++k) cols.insert(fn.bound.input_names[J.cols[k]]);
  return cols;
}

TEST(RobotConstraints, ContactJacobianReachesTheBaseAndThatLegOnly) {
  Problem s = lynxAll();
  const std::vector<std::string> leg = {"hip_pitch", "hip_roll",    "hip_yaw",
                                        "knee",      "ankle_pitch", "ankle_roll"};
  for (const std::string side : {"l", "r"}) {
    const Fn fn =
        constraintNamed(s, (side == "l" ? "left" : "right") + std::string("_contact_kinematics"));
    std::set<std::string> joints;
    for (const auto& c : jacobianColumns(fn)) {
      if (c.rfind("joint.", 0) == 0)
        joints.insert(c);
      else
        EXPECT_TRUE(c.rfind("base_", 0) == 0 || c.find("_p") != std::string::npos) << c;
    }
    std::set<std::string> expected;
    for (const auto& j : leg) expected.insert("joint." + side + "_" + j);
    EXPECT_EQ(joints, expected) << side;
    // 12 rows x (1 point column + 3 base + 4 quaternion + 6 joints).
    EXPECT_EQ(fn.f->jacobianSparsity().nnz(), 12 * (1 + 3 + 4 + 6));
    // No Hessian entry involves the point variables or the base position.
    const Sparsity& H = fn.f->hessianSparsity();
    for (int k = 0; k < H.nnz(); ++k)
      for (int c : {H.rows[k], H.cols[k]}) {
        const std::string& name = fn.bound.input_names[c];
        EXPECT_TRUE(name.rfind("base_q", 0) == 0 || name.rfind("joint.", 0) == 0) << name;
      }
  }
  // The lateral distance depends on both legs' joints only.
  const auto lateral = jacobianColumns(constraintNamed(s, "feet_lateral_distance"));
  EXPECT_EQ(lateral.size(), 12u);
  for (const auto& c : lateral)
    EXPECT_TRUE(c.find("hip") != std::string::npos || c.find("knee") != std::string::npos ||
                c.find("ankle") != std::string::npos)
        << c;
  // The angular momentum does not read the base position nor the base linear velocity.
  for (const auto& c : jacobianColumns(constraintNamed(s, "momentum_consistency")))
    EXPECT_FALSE(c.rfind("base_", 0) == 0 && c.rfind("base_q", 0) != 0) << c;
}

// ---- errors
// ---------------------------------------------------------------------------------------

TEST(RobotConstraintErrors, MissingVariablesFeetAndRanges) {
  // com is declared by another plugin: without it the constraint names what is missing.
  expectErrorContaining<ConfigError>(
      [] {
        build(problemConfig(lynxRobotConfig(), "constraints: [{plugin: com_consistency}]", {}));
      },
      {"com_consistency", "'com'"});
  expectErrorContaining<ConfigError>(
      [] {
        build(problemConfig(lynxRobotConfig(), "constraints: [{plugin: contact_kinematics}]",
                            {"left_0_p"}));
      },
      {"contact_kinematics", "left_1_p"});
  const std::string one_foot =
      "robot:\n  plugin: urdf_robot\n  urdf: $DATA/robots/lynx/model.urdf\n  joints: [l_knee]\n"
      "  feet: {left: {frame: l_sole, points: [[0, 0, 0]]}}\n";
  expectErrorContaining<ConfigError>(
      [&] { build(problemConfig(one_foot, "constraints: [{plugin: feet_lateral_distance}]", {})); },
      {"feet_lateral_distance", "no foot named 'right'"});
  expectErrorContaining<ConfigError>(
      [] {
        build(problemConfig(lynxRobotConfig(),
                            "constraints: [{plugin: com_height_bound, fraction: 1.5}]", {kCom}));
      },
      {"key 'fraction'", "out of range", "<= 1"});
  expectErrorContaining<ConfigError>(
      [] {
        build(problemConfig(lynxRobotConfig(),
                            "constraints: [{plugin: feet_lateral_distance, min_distance: .nan}]",
                            {}));
      },
      {"key 'min_distance'", "NaN"});
  expectErrorContaining<ConfigError>(
      [] {
        build(
            problemConfig(lynxRobotConfig(), "constraints: [{plugin: unit_quaternion, x: 1}]", {}));
      },
      {"unknown key 'x'"});
}

// ---- timing
// ------------------------------------------------------------------------------------------

TEST(RobotConstraintsBenchmark, PerKnotJacobianAndHessianOnIcub) {
  SKIP_WITHOUT_ICUB();
  Problem s = icubAll();
  ASSERT_EQ(robotOf(s)->model->numJoints(), 23);
  struct Timed {
    Fn fn;
    std::unique_ptr<FunctionData> data;
    std::vector<double> za, zb, out, jac, hes, w;
  };
  std::vector<Timed> fns;
  Rng rng(testSeed(31));
  const std::vector<double> z0 = consistentStandingKnot(s);
  for (const Fn& fn : allFunctions(s)) {
    Timed t{fn,
            fn.f->createData(),
            fn.local(z0),
            fn.local(z0),
            std::vector<double>(fn.f->outputSize()),
            std::vector<double>(fn.f->jacobianSparsity().nnz()),
            std::vector<double>(fn.f->hessianSparsity().nnz()),
            std::vector<double>(fn.f->outputSize(), 0.5)};
    for (auto& v : t.zb) v += 0.01 * rng();
    fns.push_back(std::move(t));
  }
  // Each function alone in a tight loop, alternating two points so that the kinematics is
  // recomputed every time (as in a solver: value, Jacobian and Hessian at each new point).
  // The best of several batches is reported: the machine is shared.
  using Clock = std::chrono::steady_clock;
  const int batches = 7, reps = 300;
  auto best = [&](Timed& t, bool with_values) {
    double b = 1e9;
    for (int batch = 0; batch < batches; ++batch) {
      const auto start = Clock::now();
      for (int rep = 0; rep < reps; ++rep) {
        const std::vector<double>& z = rep % 2 ? t.zb : t.za;
        if (with_values) t.fn.f->evaluate(z.data(), KnotContext{}, t.data.get(), t.out.data());
        t.fn.f->jacobian(z.data(), KnotContext{}, t.data.get(), t.jac.data());
        t.fn.f->hessian(z.data(), KnotContext{}, t.data.get(), t.w.data(), t.hes.data());
      }
      b = std::min(b, std::chrono::duration<double>(Clock::now() - start).count() / reps);
    }
    return 1e6 * b;
  };
  double total = 0, total_with_values = 0;
  std::printf("[ timing   ] iCub, 23 joints, 4 points per foot, per knot (best of %d x %d):\n",
              batches, reps);
  for (auto& t : fns) {
    const double us = best(t, false), all = best(t, true);
    total += us;
    total_with_values += all;
    std::printf(
        "[ timing   ] %-26s jac+hess %6.2f us, value+jac+hess %6.2f us (jac nnz %4d, "
        "hess nnz %4d)\n",
        t.fn.f->name().c_str(), us, all, t.fn.f->jacobianSparsity().nnz(),
        t.fn.f->hessianSparsity().nnz());
  }
  std::printf(
      "[ timing   ] all robot functions: jacobian + hessian %.2f us per knot; "
      "value + jacobian + hessian %.2f us per knot\n",
      total, total_with_values);
  RecordProperty("us_per_knot_jacobian_hessian", std::to_string(total));
  // No wall-clock bound (the host's load decides it): after the alternating calls
  // (the last at zb), the values at zb equal those of one call on fresh data.
  for (auto& t : fns) {
    auto fresh = t.fn.f->createData();
    std::vector<double> out(t.out.size()), jac(t.jac.size()), hes(t.hes.size());
    t.fn.f->evaluate(t.zb.data(), KnotContext{}, fresh.get(), out.data());
    t.fn.f->jacobian(t.zb.data(), KnotContext{}, fresh.get(), jac.data());
    t.fn.f->hessian(t.zb.data(), KnotContext{}, fresh.get(), t.w.data(), hes.data());
    EXPECT_EQ(t.out, out) << t.fn.f->name();
    EXPECT_EQ(t.jac, jac) << t.fn.f->name();
    EXPECT_EQ(t.hes, hes) << t.fn.f->name();
  }
}

}  // namespace
}  // namespace walking_test

namespace walking_test {
namespace {

// End to end: lynx standing with every robot constraint, costs on the velocities; the
// optimum is to stand still. DISABLED until multiple_shooting writes its constraint Jacobian
// values in the order of its pattern (it writes all defects first, then the path constraints,
// while the pattern interleaves them knot by knot; only constraints at the final knot or with
// identical values, like variable_range, line up). Run it with --gtest_also_run_disabled_tests.
TEST(RobotConstraintsEndToEnd, LynxStandsStillWithIpopt) {
  std::string text = problemConfig(lynxRobotConfig(),
                                   std::string(kAllConstraints) +
                                       "\ncosts:\n"
                                       "  - {plugin: quadratic, variable: joints_velocity}\n"
                                       "  - {plugin: quadratic, name: qdot, variable: base_qdot}\n"
                                       "  - {plugin: quadratic, name: v, variable: base_v}",
                                   allStandIns());
  const std::string solver = "solver: {plugin: ipopt}";
  text.replace(text.find(solver), solver.size(),
               "solver: {plugin: ipopt, options: {max_iter: 200}}");
  Problem s = build(text);
  auto nlp = s.transcription->transcribe(s.problem);
  SolveResult r = s.solver->solve(*nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(r.status)) << solveStatusName(r.status) << ": " << r.message;
  std::vector<double> z(s.problem->layout.knotSize());
  auto robot = robotOf(s);
  for (int k = 0; k < nlp->numKnots(); ++k) {
    nlp->knotVector(r.solution.x.data(), k, z.data());
    EXPECT_LT((get(s, z, kBasePosition) - robot->initial_q.head<3>()).norm(), 1e-6) << k;
    EXPECT_LT(get(s, z, kJointVelocities).norm(), 1e-6) << k;
  }
  EXPECT_LT(nlp->maxViolation(r.solution.x.data()).value, 1e-6);
}

}  // namespace
}  // namespace walking_test
