#pragma once
// Synthetic walking trajectories with known answers: two feet of four points each
// (left at y = +0.1, right at y = -0.1, corners x +-0.08, y +-0.04), the CoM and
// the linear momentum, in the columns of trajectory.csv.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <array>
#include <fstream>
#include <string>
#include <vector>

#include "ocelot/walking/metrics.hpp"

namespace walking_test {

constexpr double kMass = 30.0;
constexpr double kWeight = kMass * ocelot::walking::kGravity;
constexpr int kLeft = 0, kRight = 1;
inline const char* footName(int foot) {
  return foot == kLeft ? "left" : "right";
}

struct Knot {
  double t = 0.0;
  std::array<std::array<Eigen::Vector3d, 4>, 2> p, f;  // [foot][point]
  Eigen::Vector3d com = Eigen::Vector3d(0, 0, 0.5);
  Eigen::Vector3d momentum = Eigen::Vector3d::Zero();
};

// The point offsets in a foot, and the foot centres.
inline Eigen::Vector3d corner(int i) {
  return Eigen::Vector3d(i < 2 ? 0.08 : -0.08, i % 2 == 0 ? 0.04 : -0.04, 0.0);
}
inline Eigen::Vector3d footCentre(int foot) {
  return Eigen::Vector3d(0, foot == kLeft ? 0.1 : -0.1, 0);
}

// Foot `foot` with its centre at footCentre + offset and `force` [N] up on each point.
inline void placeFoot(Knot& k, int foot, const Eigen::Vector3d& offset, double force) {
  for (int i = 0; i < 4; ++i) {
    k.p[foot][i] = footCentre(foot) + offset + corner(i);
    k.f[foot][i] = Eigen::Vector3d(0, 0, force);
  }
}

// Both feet down at the origin, each point carrying an eighth of the weight.
inline Knot standing(double t) {
  Knot k;
  k.t = t;
  placeFoot(k, kLeft, Eigen::Vector3d::Zero(), kWeight / 8);
  placeFoot(k, kRight, Eigen::Vector3d::Zero(), kWeight / 8);
  return k;
}

inline std::vector<std::string> columnNames() {
  std::vector<std::string> names;
  for (int foot = 0; foot < 2; ++foot)
    for (int i = 0; i < 4; ++i) {
      const std::string base = std::string(footName(foot)) + "_" + std::to_string(i) + "_";
      for (const char* s : {"px", "py", "pz", "fx", "fy", "fz"}) names.push_back(base + s);
    }
  for (const char* a : {"x", "y", "z"}) names.push_back(std::string("com_") + a);
  for (const char* a : {"x", "y", "z"}) names.push_back(std::string("momentum_lin_") + a);
  return names;
}

inline std::vector<double> values(const Knot& k) {
  std::vector<double> v;
  for (int foot = 0; foot < 2; ++foot)
    for (int i = 0; i < 4; ++i) {
      for (int a = 0; a < 3; ++a) v.push_back(k.p[foot][i][a]);
      for (int a = 0; a < 3; ++a) v.push_back(k.f[foot][i][a]);
    }
  for (int a = 0; a < 3; ++a) v.push_back(k.com[a]);
  for (int a = 0; a < 3; ++a) v.push_back(k.momentum[a]);
  return v;
}

inline ocelot::walking::KnotTable table(const std::vector<Knot>& knots) {
  ocelot::walking::KnotTable t;
  t.source = "synthetic";
  t.names = columnNames();
  for (const Knot& k : knots) t.addRow(k.t, values(k));
  return t;
}

inline void writeCsv(const std::string& path, const ocelot::walking::KnotTable& t) {
  std::ofstream out(path);
  out.precision(10);
  out << "time";
  for (const auto& n : t.names) out << "," << n;
  out << "\n";
  for (int k = 0; k < t.numKnots(); ++k) {
    out << t.time[k];
    for (double v : t.rows[k]) out << "," << v;
    out << "\n";
  }
}

// The CoM moves along x at `velocity` with the matching momentum m v.
inline void walkCom(std::vector<Knot>& knots, double velocity) {
  for (Knot& k : knots) {
    k.com.x() = velocity * k.t;
    k.momentum.x() = kMass * velocity;
  }
}

// A right step then a left step, dt = 0.1 s, 12 knots: the right foot is lifted
// 5 cm with no force at knots 2-4 and lands 0.2 m ahead at knot 5; the left foot
// likewise at knots 7-9, landing at knot 10. The CoM walks at 0.04 m/s.
inline std::vector<Knot> twoSteps() {
  std::vector<Knot> knots;
  for (int k = 0; k < 12; ++k) {
    Knot n = standing(0.1 * k);
    const Eigen::Vector3d ahead(0.2, 0, 0);
    if (k >= 2 && k <= 4) {
      placeFoot(n, kRight, Eigen::Vector3d(0.05 * (k - 1), 0, 0.05), 0.0);
      placeFoot(n, kLeft, Eigen::Vector3d::Zero(), kWeight / 4);
    }
    if (k >= 5) placeFoot(n, kRight, ahead, kWeight / 8);
    if (k >= 7 && k <= 9) {
      placeFoot(n, kLeft, Eigen::Vector3d(0.05 * (k - 6), 0, 0.05), 0.0);
      placeFoot(n, kRight, ahead, kWeight / 4);
    }
    if (k >= 10) placeFoot(n, kLeft, ahead, kWeight / 8);
    knots.push_back(n);
  }
  walkCom(knots, 0.04);
  return knots;
}

inline ocelot::walking::MetricsSettings settings() {
  ocelot::walking::MetricsSettings s;
  s.mass = kMass;
  s.friction = 0.3;
  return s;
}

}  // namespace walking_test
