// centroidal_momentum: values against an independent sum, the hand-written
// Jacobian and Hessian against automatic differentiation of the same formula
// (values and exact sparsity) and finite differences, initial state and guess,
// bad inputs, and per-knot timing.
#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <iostream>
#include <random>

#include "ocelot/autodiff.hpp"
#include "ocelot/walking/variables.hpp"
#include "support.hpp"

namespace ocelot::test {
namespace {

constexpr int kPoints = 8;
constexpr int kInputs = 9 + 6 * kPoints;

ocelot::Setup centroidalProblem(const std::string& robot = "{plugin: test_robot}") {
  return buildProblem("dynamics: [{plugin: contact_points}, {plugin: centroidal_momentum}]\n", 2,
                      robot);
}

std::vector<double> randomInput(std::mt19937_64& rng) {
  std::normal_distribution<double> N(0.0, 1.0);
  std::vector<double> z(kInputs);
  for (double& v : z) v = N(rng);
  for (int k = 0; k < kPoints; ++k)
    for (int a = 0; a < 3; ++a) z[9 + 6 * k + a] *= 40.0;  // forces ~ 40 N
  return z;
}

// The same dynamics written independently as a templated formula, differentiated by AD.
KnotFunctionPtr referenceFunction(const KnotFunction& f, double mass) {
  return makeAutoDiffFunction(
      "reference", f.inputs(), 9, [mass](const auto* z, const KnotContext&, auto* out) {
        using T = std::decay_t<decltype(*z)>;
        T F[3] = {T(0.0), T(0.0), T(-mass * walking::kGravity)}, M[3] = {T(0.0), T(0.0), T(0.0)};
        for (int k = 0; k < kPoints; ++k) {
          const T* f = z + 9 + 6 * k;
          const T* p = z + 12 + 6 * k;
          T r[3];
          for (int a = 0; a < 3; ++a) r[a] = p[a] - z[6 + a];
          for (int a = 0; a < 3; ++a) {
            F[a] = F[a] + f[a];
            const int b = (a + 1) % 3, c = (a + 2) % 3;
            M[a] = M[a] + r[b] * f[c] - r[c] * f[b];
          }
        }
        for (int a = 0; a < 3; ++a) {
          out[a] = F[a];
          out[3 + a] = M[a];
          out[6 + a] = z[a] / mass;
        }
      });
}

std::vector<std::pair<int, int>> entries(const Sparsity& s) {
  std::vector<std::pair<int, int>> e;
  for (int k = 0; k < s.nnz(); ++k) e.emplace_back(s.rows[k], s.cols[k]);
  std::sort(e.begin(), e.end());
  return e;
}

TEST(CentroidalMomentum, DeclaresMomentumAndComWithColumns) {
  ocelot::Setup s = centroidalProblem();
  const VariableLayout& L = s.problem->layout;
  const auto& h = L.get(walking::kMomentum).spec;
  const auto& c = L.get(walking::kCom).spec;
  EXPECT_EQ(h.kind, VariableKind::State);
  EXPECT_EQ(c.kind, VariableKind::State);
  EXPECT_EQ(columnNames(h),
            (std::vector<std::string>{"momentum_lin_x", "momentum_lin_y", "momentum_lin_z",
                                      "momentum_ang_x", "momentum_ang_y", "momentum_ang_z"}));
  EXPECT_EQ(columnNames(c), (std::vector<std::string>{"com_x", "com_y", "com_z"}));
  const auto& f = *findFunction(*s.problem, "centroidal_dynamics").bound.function;
  EXPECT_EQ(f.inputSize(), kInputs);
  EXPECT_EQ(f.outputName(4), "momentum_ang_y'");
}

TEST(CentroidalMomentum, ValuesMatchAnIndependentSum) {
  ocelot::Setup s = centroidalProblem();
  const FoundFunction fn = findFunction(*s.problem, "centroidal_dynamics");
  const double m = s.resources.get<walking::RobotResource>("robot", "t")->mass();
  const uint64_t seed = testSeed();
  std::cout << "centroidal values, seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  for (int trial = 0; trial < 20; ++trial) {
    const std::vector<double> z = randomInput(rng);
    const Eigen::Map<const Eigen::Vector3d> com(z.data() + 6);
    Eigen::Vector3d force(0, 0, -m * 9.81), torque = Eigen::Vector3d::Zero();
    for (int k = 0; k < kPoints; ++k) {
      const Eigen::Map<const Eigen::Vector3d> f(z.data() + 9 + 6 * k), p(z.data() + 12 + 6 * k);
      force += f;
      torque += (p - com).cross(f);
    }
    const std::vector<double> out = evaluate(*fn.bound.function, z);
    for (int a = 0; a < 3; ++a) {
      EXPECT_NEAR(out[a], force[a], 1e-12 * m * 10);
      EXPECT_NEAR(out[3 + a], torque[a], 1e-11);
      EXPECT_NEAR(out[6 + a], z[a] / m, 1e-15);
    }
  }
  // The standing robot: forces balance the weight exactly.
  const std::vector<double> z0 = gather(fn.bound, s.problem->initial_guess[0]);
  const std::vector<double> out0 = evaluate(*fn.bound.function, z0);
  for (int a = 0; a < 3; ++a) EXPECT_NEAR(out0[a], 0.0, 1e-10);
}

TEST(CentroidalMomentum, HandWrittenDerivativesEqualAutomaticDifferentiation) {
  ocelot::Setup s = centroidalProblem();
  const KnotFunction& f = *findFunction(*s.problem, "centroidal_dynamics").bound.function;
  const double m = s.resources.get<walking::RobotResource>("robot", "t")->mass();
  KnotFunctionPtr ref = referenceFunction(f, m);
  // Exactly the structural pattern, no more, no less.
  EXPECT_EQ(entries(f.jacobianSparsity()), entries(ref->jacobianSparsity()));
  EXPECT_EQ(entries(f.hessianSparsity()), entries(ref->hessianSparsity()));
  EXPECT_EQ(f.jacobianSparsity().nnz(), 3 * kPoints + 6 + 12 * kPoints + 3);
  EXPECT_EQ(f.hessianSparsity().nnz(), 12 * kPoints);
  const uint64_t seed = testSeed();
  std::cout << "centroidal vs AD, seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> N(0.0, 1.0);
  auto dense = [](const Sparsity& s, const std::vector<double>& v) {
    std::map<std::pair<int, int>, double> d;
    for (int k = 0; k < s.nnz(); ++k) d[{s.rows[k], s.cols[k]}] += v[k];
    return d;
  };
  for (int trial = 0; trial < 10; ++trial) {
    const std::vector<double> z = randomInput(rng);
    std::vector<double> w(9);
    for (double& v : w) v = N(rng);
    std::vector<double> j1(f.jacobianSparsity().nnz()), j2(ref->jacobianSparsity().nnz());
    std::vector<double> h1(f.hessianSparsity().nnz()), h2(ref->hessianSparsity().nnz());
    f.jacobian(z.data(), KnotContext(), nullptr, j1.data());
    ref->jacobian(z.data(), KnotContext(), nullptr, j2.data());
    f.hessian(z.data(), KnotContext(), nullptr, w.data(), h1.data());
    ref->hessian(z.data(), KnotContext(), nullptr, w.data(), h2.data());
    auto J1 = dense(f.jacobianSparsity(), j1), J2 = dense(ref->jacobianSparsity(), j2);
    for (const auto& [rc, v] : J2) EXPECT_NEAR(J1[rc], v, 1e-12 * std::max(1.0, std::abs(v)));
    auto H1 = dense(f.hessianSparsity(), h1), H2 = dense(ref->hessianSparsity(), h2);
    for (const auto& [rc, v] : H2) EXPECT_NEAR(H1[rc], v, 1e-14);
  }
}

TEST(CentroidalMomentum, PassesTheDerivativeChecker) {
  ocelot::Setup s = centroidalProblem("{plugin: test_robot, guess_translation: [0.1, 0.0, 0.0]}");
  const FoundFunction fn = findFunction(*s.problem, "centroidal_dynamics");
  const uint64_t seed = testSeed();
  for (int knot : {0, 2}) {
    const std::vector<double> z = gather(fn.bound, s.problem->initial_guess[knot]);
    for (double scale : {0.01, 1.0}) {
      const CheckReport r =
          check(fn.bound, z, seed + knot, scale, "guess at knot " + std::to_string(knot));
      EXPECT_TRUE(r.passed) << r.summary();
    }
  }
  CheckOptions opt;
  opt.seed = seed;
  opt.sample_scale = 0.05;
  std::cout << "derivative check of the whole contacts + centroidal problem, seed " << seed << "\n";
  const CheckReport all = checkProblem(*s.problem, opt);
  EXPECT_TRUE(all.passed) << all.summary();
  EXPECT_EQ(all.functions_checked, 8 + 8 + 1 + 1);  // dynamics, constraints, centroidal, integrator
}

TEST(CentroidalMomentum, InitialStateIsTheRobotsComAtRest) {
  ocelot::Setup s = centroidalProblem("{plugin: test_robot, guess_translation: [0.1, 0.05, 0.0]}");
  const OcpProblem& P = *s.problem;
  const int h = P.layout.get(walking::kMomentum).offset, c = P.layout.get(walking::kCom).offset;
  // robots/lynx/README.md, walking posture: the CoM is 0.5265 m above the soles and 5.7 mm
  // ahead of the midpoint of the sole centres (here at x = y = 0).
  EXPECT_NEAR(P.initial_state[c + 0], 0.0057, 1e-4);
  EXPECT_NEAR(P.initial_state[c + 1], 0.0, 1e-9);
  EXPECT_NEAR(P.initial_state[c + 2], 0.5265, 1e-4);
  for (int i = 0; i < 6; ++i) {
    EXPECT_EQ(P.initial_state[h + i], 0.0);
    EXPECT_TRUE(P.initial_state_fixed[h + i]);
    EXPECT_EQ(P.initial_guess[2][h + i], 0.0);
  }
  const Eigen::Vector3d t(0.1, 0.05, 0.0);
  for (int i = 0; i < 3; ++i) {
    EXPECT_TRUE(P.initial_state_fixed[c + i]);
    EXPECT_EQ(P.initial_guess[0][c + i], P.initial_state[c + i]);
    EXPECT_NEAR(P.initial_guess[1][c + i], P.initial_state[c + i] + t[i], 1e-15);
  }
}

TEST(CentroidalMomentum, RequiresTheContactVariablesAndARobot) {
  expectErrorContaining([] { buildProblem("dynamics: [{plugin: centroidal_momentum}]\n"); },
                        {"centroidal_momentum", "left_0_f", "contact_points"});
  expectErrorContaining(
      [] {
        Config c = parseConfig(
            "horizon: {intervals: 2, dt: 0.1}\ndynamics: [{plugin: centroidal_momentum}]\n"
            "integrator: {plugin: trapezoidal}\ntranscription: {plugin: multiple_shooting}\n"
            "solver: {plugin: ipopt}\n",
            "norobot.yaml", OCELOT_SOURCE_DIR);
        buildSetup(c, registry());
      },
      {"robot", "centroidal_momentum"});
  expectErrorContaining(
      [] { buildProblem("dynamics: [{plugin: centroidal_momentum, mass: 3}]\n"); }, {"mass"});
}

TEST(CentroidalMomentum, PerKnotTiming) {
  ocelot::Setup s = centroidalProblem();
  const KnotFunction& f = *findFunction(*s.problem, "centroidal_dynamics").bound.function;
  std::mt19937_64 rng(testSeed());
  const std::vector<double> z = randomInput(rng);
  std::vector<double> out(9), jac(f.jacobianSparsity().nnz()), hes(f.hessianSparsity().nnz()),
      w(9, 0.5);
  auto data = f.createData();
  using Clock = std::chrono::steady_clock;
  const int reps = 200000;
  auto time = [&](auto&& call) {
    const auto t0 = Clock::now();
    for (int i = 0; i < reps; ++i) call();
    return std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / reps;
  };
  const double te = time([&] { f.evaluate(z.data(), KnotContext(), data.get(), out.data()); });
  const double tj = time([&] { f.jacobian(z.data(), KnotContext(), data.get(), jac.data()); });
  const double th =
      time([&] { f.hessian(z.data(), KnotContext(), data.get(), w.data(), hes.data()); });
  std::cout << "centroidal_dynamics per knot (8 points, " << kInputs << " inputs): evaluate " << te
            << " ns, jacobian " << tj << " ns (" << jac.size() << " nnz), hessian " << th << " ns ("
            << hes.size() << " nnz)\n";
  KnotFunctionPtr ref = referenceFunction(f, 30.0);
  const int ref_reps = 200;
  const auto t0 = Clock::now();
  std::vector<double> href(ref->hessianSparsity().nnz());
  for (int i = 0; i < ref_reps; ++i)
    ref->hessian(z.data(), KnotContext(), nullptr, w.data(), href.data());
  const double tref =
      std::chrono::duration<double, std::nano>(Clock::now() - t0).count() / ref_reps;
  std::cout << "  (the same Hessian by forward AD: " << tref << " ns)\n";
  // No wall-clock bound (the host's load decides it): the repeated calls must
  // leave the same values as one call on fresh data.
  std::vector<double> out1(out.size()), jac1(jac.size()), hes1(hes.size());
  auto fresh = f.createData();
  f.evaluate(z.data(), KnotContext(), fresh.get(), out1.data());
  f.jacobian(z.data(), KnotContext(), fresh.get(), jac1.data());
  f.hessian(z.data(), KnotContext(), fresh.get(), w.data(), hes1.data());
  EXPECT_EQ(out, out1);
  EXPECT_EQ(jac, jac1);
  EXPECT_EQ(hes, hes1);
}

}  // namespace
}  // namespace ocelot::test
