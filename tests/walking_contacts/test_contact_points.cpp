// contact_points: variables, initial state and guess, the tanh velocity gate, the
// sech force-rate bounds, the friction formulation vs the true cone (also at an
// Ipopt solution), derivative checks on every surface, and bad inputs.
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "ocelot/robot/centroidal.hpp"
#include "ocelot/robot/model.hpp"
#include "ocelot/walking/variables.hpp"
#include "support.hpp"

namespace ocelot::test {
namespace {

constexpr double kM = 100.0, kKf = 200.0, kKh = 300.0, kKt = 10.0, kMu = 0.3;

Eigen::Vector3d centerOfMassAt(const walking::RobotResource& robot, const Eigen::VectorXd& q) {
  robot::Data data(*robot.model);
  robot::computeKinematics(*robot.model, data, q);
  robot::computeCentroidal(*robot.model, data);
  return robot::centerOfMass(*robot.model, data);
}

std::vector<double> cat(const Eigen::Vector3d& a, const Eigen::Vector3d& b,
                        const Eigen::Vector3d& c) {
  return {a[0], a[1], a[2], b[0], b[1], b[2], c[0], c[1], c[2]};
}

// Evaluates "point_dynamics left_0" at p, u_f, u_p.
std::vector<double> pointRate(const ocelot::Setup& s, const Eigen::Vector3d& p,
                              const Eigen::Vector3d& uf, const Eigen::Vector3d& up) {
  return evaluate(*findFunction(*s.problem, "point_dynamics left_0").bound.function,
                  cat(p, uf, up));
}
// Evaluates "contact left_0" at f, p, u_f.
std::vector<double> contactRows(const ocelot::Setup& s, const Eigen::Vector3d& f,
                                const Eigen::Vector3d& p, const Eigen::Vector3d& uf) {
  return evaluate(*findFunction(*s.problem, "contact left_0").bound.function, cat(f, p, uf));
}
bool feasible(const ocelot::Setup& s, const std::vector<double>& rows, double tol = 0.0) {
  const auto* t = findFunction(*s.problem, "contact left_0").constraint;
  for (size_t i = 0; i < rows.size(); ++i)
    if (rows[i] < t->term.lower[i] - tol || rows[i] > t->term.upper[i] + tol) return false;
  return true;
}

TEST(ContactPoints, DeclaresTheWalkingVariablesWithBoundsAndColumns) {
  ocelot::Setup s =
      buildProblem("dynamics: [{plugin: contact_points, M_f: [10, 20, 30], M_V: [1, 2, 3]}]\n");
  const VariableLayout& L = s.problem->layout;
  EXPECT_EQ(L.numStates(), 8 * 6);
  EXPECT_EQ(L.numControls(), 8 * 6);
  for (const std::string foot : {"left", "right"})
    for (int i = 0; i < 4; ++i) {
      const auto& f = L.get(walking::pointForce(foot, i)).spec;
      const auto& p = L.get(walking::pointPosition(foot, i)).spec;
      const auto& uf = L.get(walking::pointForceControl(foot, i)).spec;
      const auto& up = L.get(walking::pointVelocityControl(foot, i)).spec;
      const std::string b = foot + "_" + std::to_string(i) + "_";
      EXPECT_EQ(f.kind, VariableKind::State);
      EXPECT_EQ(p.kind, VariableKind::State);
      EXPECT_EQ(uf.kind, VariableKind::Control);
      EXPECT_EQ(up.kind, VariableKind::Control);
      EXPECT_EQ(columnNames(f), (std::vector<std::string>{b + "fx", b + "fy", b + "fz"}));
      EXPECT_EQ(columnNames(p), (std::vector<std::string>{b + "px", b + "py", b + "pz"}));
      EXPECT_EQ(columnNames(uf), (std::vector<std::string>{b + "ufx", b + "ufy", b + "ufz"}));
      EXPECT_EQ(columnNames(up), (std::vector<std::string>{b + "upx", b + "upy", b + "upz"}));
      EXPECT_EQ(uf.lower, (std::vector<double>{-10, -20, -30}));
      EXPECT_EQ(uf.upper, (std::vector<double>{10, 20, 30}));
      EXPECT_EQ(up.lower, (std::vector<double>{-1, -2, -3}));
      EXPECT_EQ(up.upper, (std::vector<double>{1, 2, 3}));
      EXPECT_TRUE(f.lower.empty());
      EXPECT_EQ(f.owner, "contact_points");
    }
  // One dynamics term and one 5-row constraint per point.
  EXPECT_EQ(s.problem->dynamics_terms.size(), 8u);
  EXPECT_EQ(s.problem->constraints.size(), 8u);
  const auto* c = findFunction(*s.problem, "contact right_3").constraint;
  EXPECT_EQ(c->term.function->outputName(2), "right_3 friction_cone");
}

TEST(ContactPoints, InitialStateIsTheStandingRobotCarryingItsWeight) {
  // lynx in its walking posture has flat, level soles 0.14 m apart (hip axes at y = +-0.07),
  // so the corners are at (+-0.08, +-0.07 +- 0.04, 0) once centred.
  ocelot::Setup s = buildProblem("dynamics: [{plugin: contact_points}]\n", 2,
                                 "{plugin: test_robot, guess_translation: [0.1, -0.02, 0.0]}");
  const OcpProblem& P = *s.problem;
  auto robot = s.resources.get<walking::RobotResource>("robot", "test");
  const double share = robot->weight() / 8;
  EXPECT_NEAR(robot->mass(), 30.0, 1e-9);
  const double xs[4] = {0.08, 0.08, -0.08, -0.08}, ys[4] = {0.04, -0.04, 0.04, -0.04};
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const std::string foot : {"left", "right"})
    for (int i = 0; i < 4; ++i) {
      SCOPED_TRACE(foot + std::to_string(i));
      const int p = P.layout.get(walking::pointPosition(foot, i)).offset;
      const int f = P.layout.get(walking::pointForce(foot, i)).offset;
      const Eigen::Vector3d expected(xs[i], (foot == "left" ? 0.07 : -0.07) + ys[i], 0.0);
      for (int a = 0; a < 3; ++a) {
        EXPECT_NEAR(P.initial_state[p + a], expected[a], 1e-9);
        EXPECT_TRUE(P.initial_state_fixed[p + a]);
        EXPECT_TRUE(P.initial_state_fixed[f + a]);
        total[a] += P.initial_state[f + a];
        // Guess: same at knot 0, translated at knots >= 1; controls zero.
        EXPECT_EQ(P.initial_guess[0][p + a], P.initial_state[p + a]);
        EXPECT_NEAR(P.initial_guess[2][p + a], P.initial_state[p + a] + robot->guess_translation[a],
                    1e-15);
        EXPECT_EQ(P.initial_guess[2][f + a], P.initial_state[f + a]);
        EXPECT_EQ(P.initial_guess[1][P.layout.get(walking::pointForceControl(foot, i)).offset + a],
                  0.0);
      }
      EXPECT_NEAR(P.initial_state[f + 2], share, 1e-12);
    }
  EXPECT_NEAR(total.z(), robot->weight(), 1e-9);
  EXPECT_NEAR(total.head<2>().norm(), 0.0, 1e-12);
}

TEST(ContactPoints, InitialForcesFollowTheNormalOfASlope) {
  ocelot::Setup s = buildProblem(
      "resources: [{plugin: slope, name: ramp, angle: 0.05, height: -0.01}]\n"
      "dynamics: [{plugin: contact_points, surface: ramp}]\n");
  const OcpProblem& P = *s.problem;
  const int f = P.layout.get("left_2_f").offset;
  const Eigen::Vector3d n(-std::sin(0.05), 0, std::cos(0.05));
  const double share = 30.0 * walking::kGravity / 8;
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(P.initial_state[f + a], share * n[a], 1e-9);
}

// initial_forces: at_rest: the initial forces carry the weight with no moment about
// the CoM, so neither the initial state nor a standing plan turns the robot.
TEST(ContactPoints, AtRestInitialForcesHaveNoMomentAboutTheCom) {
  ocelot::Setup s = buildProblem("dynamics: [{plugin: contact_points, initial_forces: at_rest}]\n");
  const OcpProblem& P = *s.problem;
  auto robot = s.resources.get<walking::RobotResource>("robot", "test");
  const Eigen::Vector3d com = centerOfMassAt(*robot, robot->initial_q);
  const double share = robot->weight() / 8;
  Eigen::Vector3d total = Eigen::Vector3d::Zero(), moment = Eigen::Vector3d::Zero();
  double largest_change = 0.0;
  for (const std::string foot : {"left", "right"})
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d f(&P.initial_state[P.layout.get(walking::pointForce(foot, i)).offset]);
      const Eigen::Vector3d p(
          &P.initial_state[P.layout.get(walking::pointPosition(foot, i)).offset]);
      total += f;
      moment += (p - com).cross(f);
      EXPECT_NEAR(f.head<2>().norm(), 0.0, 1e-12) << "level ground: vertical forces";
      EXPECT_GT(f.z(), 0.0);
      largest_change = std::max(largest_change, std::abs(f.z() - share));
      for (int k : {0, 1, 2})  // the guess holds them
        EXPECT_EQ(P.initial_guess[size_t(k)][P.layout.get(walking::pointForce(foot, i)).offset + 2],
                  f.z());
    }
  EXPECT_NEAR((total - Eigen::Vector3d(0, 0, robot->weight())).norm(), 0.0, 1e-9);
  EXPECT_LT(moment.norm(), 1e-10) << moment.transpose();
  // lynx's CoM is not above the points' centroid: the shares differ from equal ones.
  std::cout << "largest change from the equal share: " << largest_change << " N of " << share
            << "\n";
  EXPECT_GT(largest_change, 1e-3);
  EXPECT_LT(largest_change, 0.5 * share);
}

TEST(ContactPoints, AtRestOnASlopeFrictionCarriesTheWeightVertically) {
  ocelot::Setup s = buildProblem(
      "resources: [{plugin: slope, name: ramp, angle: 0.05, height: -0.01}]\n"
      "dynamics: [{plugin: contact_points, surface: ramp, initial_forces: at_rest}]\n");
  const OcpProblem& P = *s.problem;
  const Eigen::Vector3d n(-std::sin(0.05), 0, std::cos(0.05));
  Eigen::Vector3d total = Eigen::Vector3d::Zero();
  for (const std::string foot : {"left", "right"})
    for (int i = 0; i < 4; ++i) {
      const Eigen::Vector3d f(&P.initial_state[P.layout.get(walking::pointForce(foot, i)).offset]);
      total += f;
      const double normal = n.dot(f);
      EXPECT_GT(normal, 0.0);
      EXPECT_NEAR((f - normal * n).norm() / normal, std::tan(0.05), 0.02) << "inside the cone";
    }
  EXPECT_NEAR((total - Eigen::Vector3d(0, 0, 30.0 * walking::kGravity)).norm(), 0.0, 1e-9);
  // Too steep for the friction: tan 0.4 = 0.42 > 0.3.
  expectErrorContaining(
      [] {
        buildProblem(
            "resources: [{plugin: slope, name: ramp, angle: 0.4, height: -0.2}]\n"
            "dynamics: [{plugin: contact_points, surface: ramp, initial_forces: at_rest}]\n");
      },
      {"contact_points", "friction force", "too steep"});
  expectErrorContaining(
      [] { buildProblem("dynamics: [{plugin: contact_points, initial_forces: resting}]\n"); },
      {"initial_forces", "at_rest"});
}

TEST(ContactPoints, VelocityGateStopsPlanarMotionOnTheSurfaceOnly) {
  ocelot::Setup s = buildProblem("dynamics: [{plugin: contact_points}]\n");
  const Eigen::Vector3d uf(1, -2, 3), up(1.5, -1.0, 0.5);
  // On the ground (h = 0): tau = R diag(0, 0, 1): only the normal velocity passes.
  auto on = pointRate(s, {0.2, 0.1, 0.0}, uf, up);
  const std::vector<double> expected_on = {1, -2, 3, 0, 0, 0.5};
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(on[i], expected_on[i]) << i;
  // Above the ground the planar velocity is scaled by tanh(k_t h).
  for (double h : {0.001, 0.02, 0.1, 0.5}) {
    auto above = pointRate(s, {0.2, 0.1, h}, uf, up);
    const double g = std::tanh(kKt * h);
    EXPECT_NEAR(above[3], g * up.x(), 1e-15);
    EXPECT_NEAR(above[4], g * up.y(), 1e-15);
    EXPECT_NEAR(above[5], up.z(), 1e-15);
  }
  // Half a metre above, the gate is open (tanh(5) = 0.99991).
  EXPECT_NEAR(pointRate(s, {0, 0, 0.5}, uf, up)[3], up.x(), 2e-4);

  // On a slope, p' = tau u_p with tau = R_plane diag(g, g, 1).
  ocelot::Setup r = buildProblem(
      "resources: [{plugin: slope, name: surface, angle: 0.1, direction: 0.5, height: -0.02}]\n"
      "dynamics: [{plugin: contact_points}]\n");
  const double ang = 0.1, dir = 0.5;
  const Eigen::Vector3d n(-std::sin(ang) * std::cos(dir), -std::sin(ang) * std::sin(dir),
                          std::cos(ang));
  const Eigen::Vector3d t1 = (Eigen::Vector3d::UnitX() - n.x() * n).normalized();
  const Eigen::Vector3d t2 = n.cross(t1);
  const Eigen::Vector3d on_plane =
      Eigen::Vector3d(0.3, 0.2, -0.02) +
      Eigen::Vector3d(0, 0, std::tan(ang) * (0.3 * std::cos(dir) + 0.2 * std::sin(dir)));
  for (double h : {0.0, 0.01, 0.05}) {
    const Eigen::Vector3d p = on_plane + h / n.z() * Eigen::Vector3d::UnitZ();
    auto v = pointRate(r, p, uf, up);
    const double g = std::tanh(kKt * h);
    const Eigen::Vector3d expected = g * up.x() * t1 + g * up.y() * t2 + up.z() * n;
    for (int a = 0; a < 3; ++a) EXPECT_NEAR(v[3 + a], expected[a], 1e-12) << "h " << h;
  }
}

// planar_gate_floor eps: tau = R diag(tanh(k_t h) + eps, ..., 1); a point on the
// ground moves at eps u_p, and the floor adds to the gate above it too.
TEST(ContactPoints, PlanarGateFloorLetsAContactSlideAtMostEpsTimesTheControl) {
  const double eps = 1e-3;
  ocelot::Setup s =
      buildProblem("dynamics: [{plugin: contact_points, planar_gate_floor: 0.001}]\n");
  const Eigen::Vector3d uf(1, -2, 3), up(1.5, -1.0, 0.5);
  for (double h : {0.0, 0.001, 0.05}) {
    auto v = pointRate(s, {0.2, 0.1, h}, uf, up);
    const double g = std::tanh(kKt * h) + eps;
    EXPECT_NEAR(v[3], g * up.x(), 1e-15) << h;
    EXPECT_NEAR(v[4], g * up.y(), 1e-15) << h;
    EXPECT_NEAR(v[5], up.z(), 1e-15) << h;
  }
}

// planar_velocity: bounded_velocity: p' = R u_p, and the rows g M_t -+ u_p,t >= 0 with
// g = tanh(k_t h) + eps: the same velocities as the gated control allows.
TEST(ContactPoints, BoundedVelocityMovesAtTheControlWithinTheGatedBounds) {
  const double eps = 1e-3, M_t1 = 2.0, M_t2 = 1.5;
  ocelot::Setup s = buildProblem(
      "dynamics: [{plugin: contact_points, planar_gate_floor: 0.001, M_V: [2, 1.5, 5], "
      "planar_velocity: bounded_velocity}]\n");
  const FoundFunction bound = findFunction(*s.problem, "planar_velocity_bound left_0");
  ASSERT_NE(bound.constraint, nullptr);
  const auto& t = bound.constraint->term;
  auto inside = [&](const Eigen::Vector3d& p, const Eigen::Vector3d& up) {
    const auto rows = evaluate(*bound.bound.function, {p[0], p[1], p[2], up[0], up[1], up[2]});
    for (size_t i = 0; i < rows.size(); ++i)
      if (rows[i] < t.lower[i] || rows[i] > t.upper[i]) return false;
    return true;
  };
  const Eigen::Vector3d uf(1, -2, 3);
  for (double h : {0.0, 0.001, 0.05}) {
    SCOPED_TRACE("h = " + std::to_string(h));
    const Eigen::Vector3d p(0.2, 0.1, h), up(0.3, -0.2, 0.5);
    const auto v = pointRate(s, p, uf, up);
    for (int a = 0; a < 3; ++a) EXPECT_DOUBLE_EQ(v[3 + a], up[a]);
    const double g = std::tanh(kKt * h) + eps;
    for (double sign : {1.0, -1.0}) {
      EXPECT_TRUE(inside(p, {sign * 0.999 * g * M_t1, 0, 4.9}));
      EXPECT_FALSE(inside(p, {sign * 1.001 * g * M_t1, 0, 0}));
      EXPECT_TRUE(inside(p, {0, sign * 0.999 * g * M_t2, -4.9}));
      EXPECT_FALSE(inside(p, {0, sign * 1.001 * g * M_t2, 0}));
    }
  }
  // The gated control's model has no such rows.
  ocelot::Setup gated =
      buildProblem("dynamics: [{plugin: contact_points, planar_gate_floor: 0.001}]\n");
  EXPECT_THROW(findFunction(*gated.problem, "planar_velocity_bound left_0"), std::exception);

  const uint64_t seed = testSeed();
  for (const char* resources :
       {"", "resources: [{plugin: slope, name: surface, angle: 0.2, height: -0.1}]\n"}) {
    ocelot::Setup sl = buildProblem(std::string(resources) +
                                    "dynamics: [{plugin: contact_points, planar_gate_floor: "
                                    "0.001, planar_velocity: bounded_velocity}]\n");
    for (const Eigen::Vector3d& p : {Eigen::Vector3d(0.1, 0.0, 0.002), Eigen::Vector3d(0, 0, 0.05)})
      for (const std::string name : {"point_dynamics left_0", "planar_velocity_bound left_0"}) {
        const FoundFunction fn = findFunction(*sl.problem, name);
        const std::vector<double> z = fn.dynamics
                                          ? cat(p, {5, -3, 20}, {0.5, -0.4, 0.3})
                                          : std::vector<double>{p[0], p[1], p[2], 0.5, -0.4, 0.3};
        const CheckReport rep = check(fn.bound, z, seed, 1e-2, name + " " + resources);
        EXPECT_TRUE(rep.passed) << rep.summary();
      }
  }
  expectErrorContaining(
      [] {
        buildProblem("dynamics: [{plugin: contact_points, planar_velocity: bounded_velocity}]\n");
      },
      {"planar_velocity", "planar_gate_floor > 0"});
  expectErrorContaining(
      [] { buildProblem("dynamics: [{plugin: contact_points, planar_velocity: bounded}]\n"); },
      {"planar_velocity", "bounded_velocity"});
}

// At knot 0 the height row of each point reads only the fixed initial position:
// multiple_shooting keeps it without bounds (it would be active together with
// the initial-state row of the same variable), and the other rows of the term,
// which read the force-rate control, keep theirs.
TEST(ContactPoints, HeightRowsAtKnotZeroReadingFixedStatesLoseTheirBounds) {
  ocelot::Setup s = buildProblem("dynamics: [{plugin: contact_points}]\n");
  auto nlp = s.transcription->transcribe(s.problem);
  const int m = nlp->structure().num_constraints, n = nlp->structure().num_variables;
  std::vector<double> xl(n), xu(n), gl(m), gu(m);
  nlp->bounds(xl.data(), xu.data(), gl.data(), gu.data());
  int relaxed = 0, bounded_heights = 0, bounded_rates = 0;
  for (int j = 0; j < m; ++j) {
    const std::string name = nlp->constraintName(j);
    const bool knot0 = name.find("knot 0,") != std::string::npos;
    if (name.find(" height'") != std::string::npos) {
      if (knot0) {
        EXPECT_TRUE(std::isinf(gl[j]) && std::isinf(gu[j])) << name;
        relaxed += knot0;
      } else {
        EXPECT_EQ(gl[j], 0.0) << name;
        ++bounded_heights;
      }
    }
    if (knot0 && name.find("force_rate_lower'") != std::string::npos) {
      EXPECT_EQ(gl[j], 0.0) << name;
      ++bounded_rates;
    }
  }
  EXPECT_EQ(relaxed, 8);
  EXPECT_EQ(bounded_heights, 16);
  EXPECT_EQ(bounded_rates, 8);
}

TEST(ContactPoints, ForceRateIsFreeWithinMfInContactAndDissipatesAwayFromIt) {
  ocelot::Setup s = buildProblem("dynamics: [{plugin: contact_points}]\n");
  const Eigen::Vector3d f(3.0, -2.0, 50.0);
  // In contact (h = 0, delta = 1): M_f,z <= u_n <= M_f,z whatever f_n.
  for (double fz : {0.0, 50.0, 500.0}) {
    const Eigen::Vector3d fc(0.0, 0.0, fz);
    EXPECT_TRUE(feasible(s, contactRows(s, fc, {0, 0, 0}, {0, 0, 99.9})));
    EXPECT_TRUE(feasible(s, contactRows(s, fc, {0, 0, 0}, {0, 0, -99.9})));
    EXPECT_FALSE(feasible(s, contactRows(s, fc, {0, 0, 0}, {0, 0, 100.1})));
    EXPECT_FALSE(feasible(s, contactRows(s, fc, {0, 0, 0}, {0, 0, -100.1})));
    // Tangential force rates are not constrained by these rows.
    auto rows = contactRows(s, fc, {0, 0, 0}, {80, -80, 0});
    EXPECT_DOUBLE_EQ(rows[0], kM);
    EXPECT_DOUBLE_EQ(rows[1], -kM);
  }
  // Far above (h = 0.1 m, k_h h = 30, delta = 1.9e-13): u_n = -K_f f_n, up to
  // delta (K_f f_n + M_f,z) = 2e-9.
  const Eigen::Vector3d high(0.1, 0.0, 0.1);
  auto rows = contactRows(s, f, high, {0, 0, -kKf * f.z()});
  EXPECT_NEAR(rows[0], 0.0, 3e-9);
  EXPECT_NEAR(rows[1], 0.0, 3e-9);
  EXPECT_FALSE(feasible(s, contactRows(s, f, high, {0, 0, -kKf * f.z() + 1e-3})));
  EXPECT_FALSE(feasible(s, contactRows(s, f, high, {0, 0, -kKf * f.z() - 1e-3})));
  // In between: the interval is centred at -K_f (1 - delta) f_n with half-width delta M_f,z.
  for (double h : {1e-4, 1e-3, 3e-3, 1e-2}) {
    const double delta = 1.0 / std::cosh(kKh * h);
    const double centre = -kKf * (1 - delta) * f.z(), half = delta * kM;
    SCOPED_TRACE("h = " + std::to_string(h));
    const Eigen::Vector3d p(0.0, 0.0, h);
    EXPECT_TRUE(feasible(s, contactRows(s, f, p, {0, 0, centre + 0.999 * half})));
    EXPECT_TRUE(feasible(s, contactRows(s, f, p, {0, 0, centre - 0.999 * half})));
    EXPECT_FALSE(feasible(s, contactRows(s, f, p, {0, 0, centre + 1.001 * half})));
    EXPECT_FALSE(feasible(s, contactRows(s, f, p, {0, 0, centre - 1.001 * half})));
    auto r = contactRows(s, f, p, {1, 2, 3});
    EXPECT_NEAR(r[0], 3 + kKf * (1 - delta) * f.z() + delta * kM, 1e-9);
    EXPECT_NEAR(r[1], 3 + kKf * (1 - delta) * f.z() - delta * kM, 1e-9);
    EXPECT_NEAR(r[2], kMu * kMu * f.z() * f.z() - f.x() * f.x() - f.y() * f.y(), 1e-9);
    EXPECT_DOUBLE_EQ(r[3], f.z());
    EXPECT_DOUBLE_EQ(r[4], h);
  }
  // Non-penetration and non-negative normal force.
  EXPECT_FALSE(feasible(s, contactRows(s, f, {0, 0, -1e-3}, {0, 0, 0})));
  EXPECT_FALSE(feasible(s, contactRows(s, {0, 0, -1}, {0, 0, 0}, {0, 0, 0})));
}

// The squared cone with f_n >= 0 is exactly |t^T f| <= mu n^T f.
TEST(ContactPoints, FrictionRowsAreExactlyTheTrueCone) {
  const uint64_t seed = testSeed();
  std::cout << "friction cone sampling, seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  std::uniform_real_distribution<double> X(-0.3, 0.6), Fn(-20.0, 80.0), ratio(0.0, 0.6);
  for (const std::string surface :
       {"{plugin: flat_ground, name: surface}",
        "{plugin: slope, name: surface, angle: 0.3, "
        "direction: 2.0, height: -0.05}",
        "{plugin: smooth_step, name: surface, height: 0.05, position: 0.3, width: 0.02}"}) {
    SCOPED_TRACE(surface);
    ocelot::Setup s =
        buildProblem("resources: [" + surface + "]\ndynamics: [{plugin: contact_points}]\n");
    auto R = s.resources.get<walking::WalkingSurface>("surface", "test");
    int inside = 0, outside = 0;
    for (int k = 0; k < 4000; ++k) {
      const Eigen::Vector3d p(X(rng), X(rng), 0.4);
      walking::WalkingSurface::Scalar e[9];
      R->frame(p.data(), e);
      // The true cone from the normal alone: |f - (n.f) n| <= mu n.f.
      const Eigen::Vector3d n(e[2].value, e[5].value, e[8].value);
      // Normal part in [-20, 80] N, tangential part up to twice the cone's limit.
      Eigen::Vector3d t(N(rng), N(rng), N(rng));
      t = (t - t.dot(n) * n).normalized();
      const double a = Fn(rng);
      const Eigen::Vector3d f = a * n + ratio(rng) * std::abs(a) * t;
      const double fn = n.dot(f), ft = (f - fn * n).norm();
      if (std::abs(ft - kMu * fn) < 1e-6 * (1 + std::abs(fn))) continue;  // on the boundary
      const bool in_cone = ft <= kMu * fn;
      auto rows = contactRows(s, f, p, {0, 0, 0});
      EXPECT_EQ(rows[2] >= 0 && rows[3] >= 0, in_cone) << "f = " << f.transpose();
      (in_cone ? inside : outside)++;
    }
    EXPECT_GT(inside, 100);
    EXPECT_GT(outside, 100);
  }
}

// At an Ipopt solution that pushes a point's tangential force against the cone, the true
// cone |t^T f| <= mu f_n holds to 1e-4 relative at every point and knot.
TEST(ContactPoints, TrueConeHoldsAtASolution) {
  Config c = parseConfig(
      "horizon: {intervals: 4, dt: 0.1}\nrobot: {plugin: test_robot}\n"
      "dynamics: [{plugin: contact_points}]\n"
      "costs:\n"
      "  - {plugin: quadratic, name: push_left, variable: left_0_f, reference: [40, 20, 0], "
      "weights: [1, 1, 0]}\n"
      "  - {plugin: quadratic, name: push_right, variable: right_3_f, reference: [-40, 0, 0], "
      "weights: [1, 0, 0]}\n"
      "integrator: {plugin: trapezoidal}\ntranscription: {plugin: multiple_shooting}\n"
      "solver: {plugin: ipopt, options: {tol: 1e-8, constr_viol_tol: 1e-4}}\n",
      "cone.yaml", OCELOT_SOURCE_DIR);
  ocelot::Setup s = buildSetup(c, registry());
  auto nlp = s.transcription->transcribe(s.problem);
  OCELOT_SKIP_UNLESS_JACOBIAN_CONSISTENT(*nlp);
  const SolveResult r = s.solver->solve(*nlp, nullptr);
  ASSERT_TRUE(solveSucceeded(r.status)) << r.message;
  const OcpProblem& P = *s.problem;
  std::vector<double> z(P.layout.knotSize());
  double worst = 0, active = 0;
  for (int k = 0; k < nlp->numKnots(); ++k) {
    nlp->knotVector(r.solution.x.data(), k, z.data());
    for (const std::string foot : {"left", "right"})
      for (int i = 0; i < 4; ++i) {
        const int o = P.layout.get(walking::pointForce(foot, i)).offset;
        const Eigen::Vector3d f(z[o], z[o + 1], z[o + 2]);
        const double excess = (f.head<2>().norm() - kMu * f.z()) / std::max(kMu * f.z(), 1e-12);
        worst = std::max(worst, excess);
        if (foot == "left" && i == 0 && k == nlp->numKnots() - 1) active = excess;
      }
  }
  std::cout << "largest relative excess over the true cone at the solution: " << worst
            << " (left_0 at the last knot: " << active << ")\n";
  EXPECT_LT(worst, 1e-4);
  EXPECT_GT(active, -1e-3) << "the cost should push left_0 onto the cone";
}

TEST(ContactPoints, DerivativesOnEverySurfaceNearAndAwayFromTheGround) {
  const uint64_t seed = testSeed();
  struct Case {
    std::string label, resources;
    std::vector<Eigen::Vector3d> points;
  };
  const std::vector<Case> cases = {
      {"flat ground", "", {{0.0, 0.1, 0.0}, {0.1, 0.0, 0.004}, {0.0, 0.0, 0.05}}},
      {"slope",
       "resources: [{plugin: slope, name: surface, angle: 0.2, direction: 1.0, height: -0.1}]\n",
       {{0.0, 0.1, -0.08}, {0.3, 0.2, 0.0}}},
      {"smooth step",
       "resources: [{plugin: smooth_step, name: surface, height: 0.05, position: 0.3, width: "
       "0.02}]\n",
       // On the riser at the surface, just above it, on the flat part, and high above.
       {{0.3, 0.0, 0.025},
        {0.31, 0.0, 0.03},
        {0.28, 0.1, 0.01},
        {-0.2, 0.0, 0.0},
        {0.6, 0.0, 0.05},
        {0.35, 0.0, 0.2}}}};
  for (const Case& c : cases) {
    ocelot::Setup s = buildProblem(c.resources + "dynamics: [{plugin: contact_points}]\n");
    for (const Eigen::Vector3d& p : c.points)
      for (const std::string name : {"point_dynamics left_0", "contact left_0"}) {
        const FoundFunction fn = findFunction(*s.problem, name);
        // Local inputs: dynamics (p, u_f, u_p), contact (f, p, u_f).
        std::vector<double> z =
            fn.dynamics ? cat(p, {5, -3, 20}, {0.5, -0.4, 0.3}) : cat({4, -2, 40}, p, {5, -3, 20});
        for (double scale : {1e-3, 1e-2}) {
          const CheckReport rep = check(
              fn.bound, z, seed, scale,
              c.label + " at x = " + std::to_string(p.x()) + ", z = " + std::to_string(p.z()));
          EXPECT_TRUE(rep.passed) << rep.summary();
        }
      }
  }
}

TEST(ContactPoints, FlatGroundHasTheMinimalSparsity) {
  ocelot::Setup s = buildProblem("dynamics: [{plugin: contact_points}]\n");
  // point dynamics: f' = u_f (3 entries); p' = [g up_x; g up_y; up_z] with g(p_z):
  // d/dp_z and d/dup_x, d/dup_y for the first two rows, d/dup_z for the third.
  const auto& dyn = *findFunction(*s.problem, "point_dynamics left_0").bound.function;
  EXPECT_EQ(dyn.jacobianSparsity().nnz(), 3 + 2 * 2 + 1);
  // Hessian: (p_z, p_z), (up_x, p_z), (up_y, p_z).
  EXPECT_EQ(dyn.hessianSparsity().nnz(), 3);
  const auto& con = *findFunction(*s.problem, "contact left_0").bound.function;
  // rows 0, 1: f_z, p_z, uf_z; row 2: f_x, f_y, f_z; row 3: f_z; row 4: p_z.
  EXPECT_EQ(con.jacobianSparsity().nnz(), 3 + 3 + 3 + 1 + 1);
}

TEST(ContactPoints, BadInputsAreConfigErrorsNamingTheKey) {
  for (const std::string key : {"friction", "k_h", "k_t", "K_f"}) {
    expectErrorContaining(
        [&] { buildProblem("dynamics: [{plugin: contact_points, " + key + ": 0}]\n"); },
        {key, "> 0"});
    expectErrorContaining(
        [&] { buildProblem("dynamics: [{plugin: contact_points, " + key + ": -1.5}]\n"); },
        {key, "> 0"});
  }
  for (const std::string key : {"M_f", "M_V"}) {
    expectErrorContaining(
        [&] { buildProblem("dynamics: [{plugin: contact_points, " + key + ": [1, 2]}]\n"); },
        {key, "3"});
    expectErrorContaining(
        [&] { buildProblem("dynamics: [{plugin: contact_points, " + key + ": [1, 0, 2]}]\n"); },
        {key, "> 0"});
    expectErrorContaining(
        [&] { buildProblem("dynamics: [{plugin: contact_points, " + key + ": 5}]\n"); }, {key});
  }
  expectErrorContaining(
      [] { buildProblem("dynamics: [{plugin: contact_points, frition: 0.5}]\n"); },
      {"frition", "friction"});
  // Surfaces: a missing name, the default name while another surface exists, a resource of
  // another type, and a point below the surface.
  expectErrorContaining(
      [] { buildProblem("dynamics: [{plugin: contact_points, surface: stairs}]\n"); },
      {"surface", "no resource named 'stairs'"});
  expectErrorContaining(
      [] {
        buildProblem(
            "resources: [{plugin: slope, name: ramp, height: -0.1}]\n"
            "dynamics: [{plugin: contact_points, surface: ramps}]\n");
      },
      {"surface", "'ramps'", "'ramp'"});
  expectErrorContaining(
      [] {
        buildProblem(
            "resources: [{plugin: slope, name: ramp, height: -0.1}]\n"
            "dynamics: [{plugin: contact_points}]\n");
      },
      {"surface", "'ramp'", "surface: <name>"});
  expectErrorContaining(
      [] { buildProblem("dynamics: [{plugin: contact_points, surface: robot}]\n"); },
      {"surface", "robot"});
  expectErrorContaining(
      [] {
        buildProblem(
            "resources: [{plugin: flat_ground, name: surface, height: 0.01}]\n"
            "dynamics: [{plugin: contact_points}]\n");
      },
      {"surface", "contact point left_0", "below the walking surface", "10.0"});
  expectErrorContaining(
      [] {
        buildProblem(
            "resources: [{plugin: smooth_step, name: surface, position: 0.0}]\n"
            "dynamics: [{plugin: contact_points}]\n");
      },
      {"surface", "contact point left_0", "below"});
  // No robot at all.
  expectErrorContaining(
      [] {
        Config c = parseConfig(
            "horizon: {intervals: 2, dt: 0.1}\ndynamics: [{plugin: contact_points}]\n"
            "integrator: {plugin: trapezoidal}\ntranscription: {plugin: multiple_shooting}\n"
            "solver: {plugin: ipopt}\n",
            "norobot.yaml", OCELOT_SOURCE_DIR);
        buildSetup(c, registry());
      },
      {"robot", "contact_points"});
}

// Time of one knot's contact functions (8 points: 8 dynamics terms and 8 constraint
// blocks), evaluated like the transcription does: values, Jacobian, Hessian.
TEST(ContactPoints, PerKnotTiming) {
  for (const std::string& resources :
       {std::string(""), std::string("resources: [{plugin: smooth_step, name: surface, height: "
                                     "0.04, position: 0.3}]\n")}) {
    ocelot::Setup s = buildProblem(resources + "dynamics: [{plugin: contact_points}]\n");
    const OcpProblem& P = *s.problem;
    struct Item {
      KnotFunctionPtr f;
      std::unique_ptr<FunctionData> data;
      std::vector<double> z, out, w, jac, hes;
    };
    std::vector<Item> items;
    auto add = [&](const KnotFunctionPtr& f) {
      Item it;
      it.f = f;
      it.data = f->createData();
      it.z = gather(BoundFunction::bind(f, P.layout, "t"), P.initial_guess[1]);
      it.out.resize(f->outputSize());
      it.w.assign(f->outputSize(), 0.5);
      it.jac.resize(f->jacobianSparsity().nnz());
      it.hes.resize(f->hessianSparsity().nnz());
      items.push_back(std::move(it));
    };
    for (const auto& t : P.dynamics_terms) add(t.term.function);
    for (const auto& t : P.constraints) add(t.term.function);
    using Clock = std::chrono::steady_clock;
    const int reps = 2000;
    auto time = [&](int what) {
      const auto t0 = Clock::now();
      for (int r = 0; r < reps; ++r)
        for (Item& it : items) {
          if (what == 0) it.f->evaluate(it.z.data(), KnotContext(), it.data.get(), it.out.data());
          if (what == 1) it.f->jacobian(it.z.data(), KnotContext(), it.data.get(), it.jac.data());
          if (what == 2)
            it.f->hessian(it.z.data(), KnotContext(), it.data.get(), it.w.data(), it.hes.data());
        }
      return std::chrono::duration<double, std::micro>(Clock::now() - t0).count() / reps;
    };
    const double te = time(0), tj = time(1), th = time(2);
    std::cout << "contact_points per knot (" << items.size() << " functions, "
              << (resources.empty() ? "flat ground" : "smooth step") << "): evaluate " << te
              << " us, jacobian " << tj << " us, hessian " << th << " us\n";
    // No wall-clock bound (the host's load decides it): the repeated calls must
    // leave the same values as one call on fresh data.
    for (Item& it : items) {
      auto fresh = it.f->createData();
      std::vector<double> out(it.out.size()), jac(it.jac.size()), hes(it.hes.size());
      it.f->evaluate(it.z.data(), KnotContext(), fresh.get(), out.data());
      it.f->jacobian(it.z.data(), KnotContext(), fresh.get(), jac.data());
      it.f->hessian(it.z.data(), KnotContext(), fresh.get(), it.w.data(), hes.data());
      EXPECT_EQ(it.out, out) << it.f->name();
      EXPECT_EQ(it.jac, jac) << it.f->name();
      EXPECT_EQ(it.hes, hes) << it.f->name();
    }
  }
}

TEST(ContactPoints, RunsOnICub) {
  if (icubUrdf().empty()) GTEST_SKIP() << "iCub URDF not found (set OCELOT_ICUB_URDF)";
  ocelot::Setup s = buildProblem("dynamics: [{plugin: contact_points}]\n", 2,
                                 "{plugin: test_robot, model: icub}");
  const OcpProblem& P = *s.problem;
  // The iCub foot box is 10 mm below the sole frame; the lowest corner is lifted to 0, and the
  // left sole is levelled exactly; the iCub model is not exactly left-right symmetric, and
  // the right sole's corners end up within 0.3 mm of z = 0.
  double total = 0;
  for (const std::string foot : {"left", "right"})
    for (int i = 0; i < 4; ++i) {
      const int p = P.layout.get(walking::pointPosition(foot, i)).offset;
      const int f = P.layout.get(walking::pointForce(foot, i)).offset;
      EXPECT_NEAR(P.initial_state[p + 2], 0.0, foot == "left" ? 1e-9 : 5e-4) << foot << i;
      EXPECT_GE(P.initial_state[p + 2], -1e-12) << foot << i;
      total += P.initial_state[f + 2];
    }
  EXPECT_NEAR(total, s.resources.get<walking::RobotResource>("robot", "t")->weight(), 1e-9);
  CheckOptions opt;
  opt.seed = testSeed();
  opt.sample_scale = 0.01;
  std::cout << "derivative check of contact_points on iCub, seed " << opt.seed << "\n";
  const CheckReport rep = checkProblem(P, opt);
  EXPECT_TRUE(rep.passed) << rep.summary();
}

}  // namespace
}  // namespace ocelot::test
