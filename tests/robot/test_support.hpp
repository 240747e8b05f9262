// Shared helpers of the ocelot_robot tests: model paths, seeded random configurations,
// central finite differences and quaternion utilities.
#pragma once

#include <gtest/gtest.h>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdlib>
#include <fstream>
#include <functional>
#include <ocelot/robot/model.hpp>
#include <random>
#include <string>
#include <vector>

namespace ocelot::robot::test {

/// iCub URDF: $OCELOT_ICUB_URDF, else ../shared/robots/iCubGazeboV2_5/model.urdf relative to
/// the source root. Never copied into the repository.
inline std::string icubPath() {
  if (const char* env = std::getenv("OCELOT_ICUB_URDF")) return env;
  return std::string(OCELOT_SOURCE_DIR) + "/../shared/robots/iCubGazeboV2_5/model.urdf";
}
inline std::string lynxPath() {
  return std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/model.urdf";
}
inline std::string branchyPath() {
  return std::string(OCELOT_ROBOT_TEST_DATA) + "/branchy.urdf";
}
inline bool fileExists(const std::string& path) {
  return std::ifstream(path).good();
}

/// The 23 joints of reference-settings.md, in the planner's order.
inline std::vector<std::string> icubJoints() {
  return {"torso_pitch",     "torso_roll",     "torso_yaw",   "l_shoulder_pitch",
          "l_shoulder_roll", "l_shoulder_yaw", "l_elbow",     "r_shoulder_pitch",
          "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",     "l_hip_pitch",
          "l_hip_roll",      "l_hip_yaw",      "l_knee",      "l_ankle_pitch",
          "l_ankle_roll",    "r_hip_pitch",    "r_hip_roll",  "r_hip_yaw",
          "r_knee",          "r_ankle_pitch",  "r_ankle_roll"};
}

inline ModelOptions icubOptions() {
  ModelOptions o;
  o.urdf_path = icubPath();
  o.base_link = "root_link";
  o.joints = icubJoints();
  o.frames = {"l_sole", "r_sole", "neck_2"};
  return o;
}

/// Joints of branchy.urdf (deliberately not in tree order); leg_lock is locked at 0.4.
inline ModelOptions branchyOptions(const std::string& base = "trunk") {
  ModelOptions o;
  o.urdf_path = branchyPath();
  o.base_link = base;
  o.joints = {"leg_3", "arm_1", "arm_2", "slider", "arm_slide", "arm_spin", "leg_1", "leg_2"};
  o.locked_joint_positions = {{"leg_lock", 0.4}};
  return o;
}

/// Seeded generator; the seed is $OCELOT_TEST_SEED or a fixed default, and is printed.
class SeededRng {
 public:
  explicit SeededRng(unsigned default_seed = 20240611u) {
    seed_ = default_seed;
    if (const char* env = std::getenv("OCELOT_TEST_SEED"))
      seed_ = static_cast<unsigned>(std::stoul(env));
    gen_.seed(seed_);
    ::testing::Test::RecordProperty("seed", static_cast<int>(seed_));
    std::printf("[ seed     ] %u (set OCELOT_TEST_SEED to reproduce)\n", seed_);
  }
  unsigned seed() const { return seed_; }
  double uniform(double lo, double hi) {
    return std::uniform_real_distribution<double>(lo, hi)(gen_);
  }
  Eigen::VectorXd uniformVector(int n, double lo, double hi) {
    Eigen::VectorXd v(n);
    for (int i = 0; i < n; ++i) v[i] = uniform(lo, hi);
    return v;
  }
  /// Random configuration: base in a 1 m box, random quaternion with norm `rho_norm`, joints
  /// uniform in [-1, 1] rad (prismatic joints of the test model: [-0.1, 0.1] m via limits).
  Eigen::VectorXd configuration(const Model& model, double rho_norm = 1.0) {
    Eigen::VectorXd q(model.nq());
    q.head<3>() = uniformVector(3, -0.5, 0.5);
    Eigen::Vector4d rho = uniformVector(4, -1.0, 1.0);
    q.segment<4>(3) = rho_norm * rho.normalized();
    for (int j = 0; j < model.numJoints(); ++j) {
      const double lo = std::max(-1.0, model.jointLowerLimits()[j]);
      const double hi = std::min(1.0, model.jointUpperLimits()[j]);
      q[7 + j] = uniform(lo, hi);
    }
    return q;
  }

 private:
  unsigned seed_;
  std::mt19937 gen_;
};

/// Central difference of f: R^n -> R^m at x along every coordinate (columns).
inline Eigen::MatrixXd centralDifference(
    const std::function<Eigen::VectorXd(const Eigen::VectorXd&)>& f, const Eigen::VectorXd& x,
    double h) {
  const Eigen::VectorXd f0 = f(x);
  Eigen::MatrixXd J(f0.size(), x.size());
  for (int i = 0; i < x.size(); ++i) {
    Eigen::VectorXd xp = x, xm = x;
    xp[i] += h;
    xm[i] -= h;
    J.col(i) = (f(xp) - f(xm)) / (2 * h);
  }
  return J;
}

/// Tolerance of a central difference with step h on quantities of magnitude `scale`:
/// truncation O(h^2) plus rounding O(eps / h), with a safety factor.
inline double fdTolerance(double h, double scale) {
  return 100.0 * (h * h + 2.2e-16 / h) * std::max(1.0, scale);
}

/// rho * exp(delta / 2) (Hamilton product, w first).
inline Eigen::Vector4d quatRightExp(const Eigen::Vector4d& rho, const Eigen::Vector3d& delta) {
  const double a = 0.5 * delta.norm();
  Eigen::Vector4d e;
  e[0] = std::cos(a);
  e.tail<3>() =
      a > 0 ? Eigen::Vector3d(std::sin(a) / (2 * a) * delta) : Eigen::Vector3d(0.5 * delta);
  Eigen::Vector4d r;
  r[0] = rho[0] * e[0] - rho.tail<3>().dot(e.tail<3>());
  r.tail<3>() = rho[0] * e.tail<3>() + e[0] * rho.tail<3>() + rho.tail<3>().cross(e.tail<3>());
  return r;
}

/// d (rho * exp(delta/2)) / d delta at delta = 0 (4 x 3).
inline Eigen::Matrix<double, 4, 3> quatRightExpJacobian(const Eigen::Vector4d& rho) {
  const double w = rho[0], x = rho[1], y = rho[2], z = rho[3];
  Eigen::Matrix<double, 4, 3> E;
  E << -x, -y, -z, w, -z, y, z, w, -x, -y, x, w;
  return 0.5 * E;
}

/// qdot for the velocity nu: [R v_B; rho * (0, omega_B / 2); sdot].
inline Eigen::VectorXd configurationRate(const Eigen::VectorXd& q, const Eigen::VectorXd& nu) {
  Eigen::VectorXd qd(q.size());
  const Eigen::Vector4d rho = q.segment<4>(3);
  Eigen::Quaterniond quat(rho[0], rho[1], rho[2], rho[3]);
  qd.head<3>() = quat.toRotationMatrix() * nu.head<3>();
  qd.segment<4>(3) = quatRightExpJacobian(rho) * nu.segment<3>(3);
  qd.tail(q.size() - 7) = nu.tail(nu.size() - 6);
  return qd;
}

}  // namespace ocelot::robot::test
