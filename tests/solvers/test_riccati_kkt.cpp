// The Riccati recursion of the riccati_ipm solver against a dense LU solve of
// the same KKT system: random stage-structured systems (with and without
// parameters, free initial states, Hessian coupling between knots, dropped
// and regularised rows) and the transcribed example problems.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <random>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "ocelot/registry.hpp"
#include "riccati_kkt.hpp"
#include "stage_layout.hpp"

namespace ocelot::test {
namespace {

using riccati::FactorStatus;
using riccati::RiccatiKkt;
using riccati::StageLayout;

constexpr double kInf = std::numeric_limits<double>::infinity();

// A stage-structured NLP with only a structure: values are set by the tests.
class StageOnlyNlp : public SparseNlp {
 public:
  struct Shape {
    int N = 4, nx = 3, nu = 2, np = 0;
    std::vector<int> path_rows;    // per knot; default 2 each
    std::vector<bool> fixed_init;  // per state; default all fixed
    bool cross = false;
  };
  explicit StageOnlyNlp(Shape shape, std::mt19937& rng) : sh_(std::move(shape)) {
    const int nz = sh_.nx + sh_.nu, K = sh_.N + 1;
    if (sh_.path_rows.empty()) sh_.path_rows.assign(K, 2);
    if (sh_.fixed_init.empty()) sh_.fixed_init.assign(sh_.nx, true);
    s_.num_variables = K * nz + sh_.np;
    int row = 0;
    for (int i = 0; i < sh_.nx; ++i)
      if (sh_.fixed_init[i]) {
        st_.initial_state_rows.push_back({row, i});
        s_.jac_rows.push_back(row++);
        s_.jac_cols.push_back(i);
      }
    std::bernoulli_distribution coin(0.6);
    for (int k = 0; k < K; ++k) {
      StageStructure::Knot kn;
      kn.state = {k * nz, sh_.nx};
      kn.control = {k * nz + sh_.nx, sh_.nu};
      if (k > 0) {
        st_.intervals.push_back({{row, sh_.nx}});
        for (int i = 0; i < sh_.nx; ++i, ++row) {
          for (int c = (k - 1) * nz; c < (k + 1) * nz; ++c) {
            // E (the next state's block) dense, the rest random.
            const bool next_state = c >= k * nz && c < k * nz + sh_.nx;
            if (next_state || coin(rng)) {
              s_.jac_rows.push_back(row);
              s_.jac_cols.push_back(c);
            }
          }
          for (int p = 0; p < sh_.np; ++p) {
            s_.jac_rows.push_back(row);
            s_.jac_cols.push_back(K * nz + p);
          }
        }
      }
      kn.path_rows = {row, sh_.path_rows[k]};
      for (int r = 0; r < sh_.path_rows[k]; ++r, ++row) {
        for (int c = k * nz; c < (k + 1) * nz; ++c)
          if (coin(rng)) {
            s_.jac_rows.push_back(row);
            s_.jac_cols.push_back(c);
          }
        if (sh_.np > 0 && coin(rng)) {
          s_.jac_rows.push_back(row);
          s_.jac_cols.push_back(K * nz);
        }
      }
      st_.knots.push_back(kn);
    }
    s_.num_constraints = row;
    for (int p = 0; p < sh_.np; ++p) st_.parameters.push_back(K * nz + p);
    // Hessian: each knot's lower triangle, cross blocks, parameter rows.
    for (int k = 0; k < K; ++k)
      for (int a = 0; a < nz; ++a)
        for (int b = 0; b <= a; ++b) {
          s_.hess_rows.push_back(k * nz + a);
          s_.hess_cols.push_back(k * nz + b);
        }
    if (sh_.cross)
      for (int k = 0; k + 1 < K; ++k)
        for (int a = 0; a < nz; ++a)
          for (int b = 0; b < nz; ++b)
            if (coin(rng)) {
              s_.hess_rows.push_back((k + 1) * nz + a);
              s_.hess_cols.push_back(k * nz + b);
            }
    for (int p = 0; p < sh_.np; ++p) {
      for (int v = 0; v < K * nz; ++v)
        if (coin(rng)) {
          s_.hess_rows.push_back(K * nz + p);
          s_.hess_cols.push_back(v);
        }
      for (int q = 0; q <= p; ++q) {
        s_.hess_rows.push_back(K * nz + p);
        s_.hess_cols.push_back(K * nz + q);
      }
    }
  }
  const Shape& shape() const { return sh_; }
  const NlpStructure& structure() const override { return s_; }
  const StageStructure* stageStructure() const override { return &st_; }
  void bounds(double*, double*, double*, double*) const override {}
  void initialGuess(double*) const override {}
  bool hasExactHessian() const override { return true; }
  bool objective(const double*, double&) override { return false; }
  bool gradient(const double*, double*) override { return false; }
  bool constraints(const double*, double*) override { return false; }
  bool jacobian(const double*, double*) override { return false; }
  bool hessian(const double*, double, const double*, double*) override { return false; }
  std::string variableName(int i) const override { return "x[" + std::to_string(i) + "]"; }
  std::string constraintName(int j) const override { return "row " + std::to_string(j); }
  const std::string& lastError() const override { return error_; }

  NlpStructure s_;
  StageStructure st_;

 private:
  Shape sh_;
  std::string error_;
};

// The reduced KKT matrix assembled densely from the coordinate values.
Eigen::MatrixXd denseKkt(const NlpStructure& s, const std::vector<double>& jac,
                         const std::vector<double>& hess, const std::vector<double>& diag,
                         const std::vector<double>& gamma, const StageLayout& layout) {
  const int n = s.num_variables, m = s.num_constraints;
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  for (size_t e = 0; e < hess.size(); ++e) {
    K(s.hess_rows[e], s.hess_cols[e]) += hess[e];
    if (s.hess_rows[e] != s.hess_cols[e]) K(s.hess_cols[e], s.hess_rows[e]) += hess[e];
  }
  for (int i = 0; i < n; ++i) K(i, i) += diag[i];
  std::vector<bool> dropped(m, false);
  for (int j = 0; j < m; ++j)
    dropped[j] = layout.rowKind(j) == riccati::RowKind::Path && !(gamma[j] < kInf);
  for (size_t e = 0; e < jac.size(); ++e) {
    const int j = s.jac_rows[e], v = s.jac_cols[e];
    if (dropped[j]) continue;
    const double val = layout.rowKind(j) == riccati::RowKind::Initial ? 1.0 : jac[e];
    K(n + j, v) += val;
    K(v, n + j) += val;
  }
  for (int j = 0; j < m; ++j) {
    if (dropped[j])
      K(n + j, n + j) = 1.0;
    else if (layout.rowKind(j) == riccati::RowKind::Path)
      K(n + j, n + j) = -gamma[j];
  }
  return K;
}

struct Values {
  std::vector<double> jac, hess, diag, gamma, rhs;
};

Values randomValues(const SparseNlp& nlp, const StageLayout& layout, std::mt19937& rng,
                    double diag_shift) {
  const NlpStructure& s = nlp.structure();
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Values v;
  v.jac.resize(s.jac_rows.size());
  for (size_t e = 0; e < v.jac.size(); ++e) {
    const int j = s.jac_rows[e];
    v.jac[e] = u(rng);
    // A well-conditioned E block: identity plus noise.
    if (layout.rowKind(j) == riccati::RowKind::Defect) {
      const int k = layout.rowStage(j), var = s.jac_cols[e];
      if (layout.variableKnot(var) == k + 1 && layout.variableLocal(var) == layout.rowLocal(j))
        v.jac[e] += 3.0;
    }
  }
  v.hess.resize(s.hess_rows.size());
  for (auto& h : v.hess) h = 0.3 * u(rng);
  v.diag.resize(s.num_variables);
  for (auto& d : v.diag) d = diag_shift + std::abs(u(rng));
  v.gamma.assign(s.num_constraints, 0.0);
  for (int j = 0; j < s.num_constraints; ++j)
    if (layout.rowKind(j) == riccati::RowKind::Path) v.gamma[j] = 0.1 + std::abs(u(rng));
  v.rhs.resize(s.num_variables + s.num_constraints);
  for (auto& r : v.rhs) r = u(rng);
  return v;
}

struct Comparison {
  double forward = kInf;   // |x - x_dense| / max(1, |x_dense|)
  double backward = kInf;  // |K x - b| / (|K| |x| + |b|)
  double cond = kInf;      // of the dense KKT matrix
};

// The Riccati solution against the dense LU solution of the same system.
Comparison compareWithDense(const SparseNlp& nlp, const StageLayout& layout, Values& v,
                            FactorStatus* status_out = nullptr) {
  Comparison c;
  std::vector<double> blocks(layout.numBlockValues());
  layout.scatterJacobian(v.jac.data(), blocks.data());
  layout.scatterHessian(v.hess.data(), blocks.data());
  RiccatiKkt kkt(layout);
  const FactorStatus f = kkt.factorize(blocks.data(), v.diag.data(), v.gamma.data());
  if (status_out) *status_out = f;
  if (!f.ok()) return c;
  std::vector<double> sol(v.rhs.size()), back(v.rhs.size());
  kkt.solve(v.rhs.data(), sol.data());
  const Eigen::MatrixXd K = denseKkt(nlp.structure(), v.jac, v.hess, v.diag, v.gamma, layout);
  const Eigen::VectorXd rhs = Eigen::Map<const Eigen::VectorXd>(v.rhs.data(), v.rhs.size());
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(K);
  const Eigen::VectorXd dense = lu.solve(rhs);
  const Eigen::VectorXd ric = Eigen::Map<const Eigen::VectorXd>(sol.data(), sol.size());
  c.forward = (ric - dense).norm() / std::max(1.0, dense.norm());
  c.backward = (K * ric - rhs).norm() / (K.norm() * ric.norm() + rhs.norm());
  c.cond = 1.0 / lu.rcond();
  // multiply() is the same operator.
  kkt.multiply(v.gamma.data(), sol.data(), back.data());
  const Eigen::VectorXd Kx = Eigen::Map<const Eigen::VectorXd>(back.data(), back.size());
  EXPECT_LT((Kx - K * ric).norm(), 1e-12 * K.norm() * ric.norm()) << "multiply differs";
  return c;
}

unsigned seed() {
  const unsigned s = 20261220u;
  std::cout << "seed " << s << "\n";
  return s;
}

struct Case {
  const char* name;
  StageOnlyNlp::Shape shape;
};

class RiccatiVsDense : public ::testing::TestWithParam<Case> {};

TEST_P(RiccatiVsDense, NewtonStepMatchesDenseLu) {
  std::mt19937 rng(seed());
  for (int trial = 0; trial < 5; ++trial) {
    StageOnlyNlp nlp(GetParam().shape, rng);
    const StageLayout layout(nlp);
    EXPECT_EQ(layout.cross_coupling, GetParam().shape.cross);
    Values v = randomValues(nlp, layout, rng, 2.0);
    // Drop one path row (no bounds) and make one nearly an equality.
    for (int j = 0, seen = 0; j < nlp.structure().num_constraints; ++j)
      if (layout.rowKind(j) == riccati::RowKind::Path) {
        if (seen == 0) v.gamma[j] = kInf;
        if (seen == 1) v.gamma[j] = 1e-4;
        ++seen;
      }
    FactorStatus f;
    const Comparison c = compareWithDense(nlp, layout, v, &f);
    ASSERT_TRUE(f.ok()) << "stage " << f.stage;
    ASSERT_LT(c.cond, 1e8) << "an ill-conditioned test system says little";
    EXPECT_LT(c.forward, 1e-9) << GetParam().name << " trial " << trial;
    EXPECT_LT(c.backward, 1e-12) << GetParam().name << " trial " << trial;
  }
}

INSTANTIATE_TEST_SUITE_P(
    Shapes, RiccatiVsDense,
    ::testing::Values(
        Case{"plain", {6, 4, 2, 0, {}, {}, false}}, Case{"parameters", {5, 3, 2, 2, {}, {}, false}},
        Case{"free_initial_states", {5, 4, 3, 1, {}, {true, false, true, false}, false}},
        Case{"no_path_rows", {4, 3, 1, 0, {0, 0, 0, 0, 0}, {}, false}},
        Case{"many_path_rows", {3, 3, 2, 0, {6, 1, 5, 7}, {}, false}},
        Case{"single_knot", {0, 2, 3, 1, {2}, {false, true}, false}},
        Case{"cross_coupling", {5, 3, 2, 0, {}, {}, true}},
        Case{"cross_coupling_parameters", {4, 3, 2, 1, {}, {true, false, true}, true}}),
    [](const ::testing::TestParamInfo<Case>& i) { return std::string(i.param.name); });

// A negative definite control block: the recursion fails at that knot, as the
// KKT matrix's inertia says; a large enough diagonal fixes both.
TEST(RiccatiKkt, WrongInertiaFailsAtTheKnotAndARegularisationFixesIt) {
  std::mt19937 rng(seed());
  StageOnlyNlp nlp({5, 3, 2, 0, {}, {}, false}, rng);
  const StageLayout layout(nlp);
  Values v = randomValues(nlp, layout, rng, 0.5);
  const int bad_knot = 3;
  for (int l = layout.nx; l < layout.nz(); ++l) v.diag[layout.variable(bad_knot, l)] = -20.0;
  FactorStatus f;
  compareWithDense(nlp, layout, v, &f);
  EXPECT_EQ(f.kind, FactorStatus::NotPositiveDefinite);
  EXPECT_GE(f.stage, 0);
  EXPECT_LE(f.stage, bad_knot);
  const Eigen::MatrixXd K = denseKkt(nlp.structure(), v.jac, v.hess, v.diag, v.gamma, layout);
  const Eigen::VectorXd eig = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(K).eigenvalues();
  EXPECT_LT((eig.array() > 0).count(), nlp.structure().num_variables) << "wrong inertia expected";
  for (auto& d : v.diag) d += 40.0;
  EXPECT_LT(compareWithDense(nlp, layout, v, &f).forward, 1e-9);
  EXPECT_TRUE(f.ok());
}

// Knot regularisation: the same indefinite knot is regularised alone, and the
// step solves the system with delta_k on that knot's controls exactly.
TEST(RiccatiKkt, KnotRegularisationRegularisesOnlyTheIndefiniteKnot) {
  std::mt19937 rng(seed());
  StageOnlyNlp nlp({5, 3, 2, 0, {}, {}, false}, rng);
  const StageLayout layout(nlp);
  Values v = randomValues(nlp, layout, rng, 0.5);
  const int bad_knot = 3;
  for (int l = layout.nx; l < layout.nz(); ++l) v.diag[layout.variable(bad_knot, l)] = -20.0;
  std::vector<double> blocks(layout.numBlockValues());
  layout.scatterJacobian(v.jac.data(), blocks.data());
  layout.scatterHessian(v.hess.data(), blocks.data());
  RiccatiKkt kkt(layout);
  kkt.setKnotRegularization(true, 1e-4, 1e40);
  ASSERT_TRUE(kkt.factorize(blocks.data(), v.diag.data(), v.gamma.data()).ok());
  EXPECT_GT(kkt.knotRegularization(bad_knot), 0.0);
  for (int k = bad_knot + 1; k <= layout.N; ++k) EXPECT_EQ(kkt.knotRegularization(k), 0.0) << k;
  std::vector<double> sol(v.rhs.size());
  kkt.solve(v.rhs.data(), sol.data());
  // The dense system with each knot's regularisation on its controls.
  std::vector<double> diag = v.diag;
  for (int k = 0; k <= layout.N; ++k)
    for (int l = layout.nx; l < layout.nz(); ++l)
      diag[layout.variable(k, l)] += kkt.knotRegularization(k);
  const Eigen::MatrixXd K = denseKkt(nlp.structure(), v.jac, v.hess, diag, v.gamma, layout);
  const Eigen::VectorXd rhs = Eigen::Map<const Eigen::VectorXd>(v.rhs.data(), v.rhs.size());
  const Eigen::VectorXd dense = K.fullPivLu().solve(rhs);
  const Eigen::VectorXd ric = Eigen::Map<const Eigen::VectorXd>(sol.data(), sol.size());
  EXPECT_LT((ric - dense).norm() / std::max(1.0, dense.norm()), 1e-9);
  // multiply() includes the regularisation.
  std::vector<double> back(v.rhs.size());
  kkt.multiply(v.gamma.data(), sol.data(), back.data());
  EXPECT_LT((Eigen::Map<const Eigen::VectorXd>(back.data(), back.size()) - rhs).norm(),
            1e-9 * (1.0 + rhs.norm()));
}

TEST(RiccatiKkt, SingularImplicitBlockIsReportedWithItsInterval) {
  std::mt19937 rng(seed());
  StageOnlyNlp nlp({4, 3, 2, 0, {}, {}, false}, rng);
  const StageLayout layout(nlp);
  Values v = randomValues(nlp, layout, rng, 2.0);
  // Interval 2's E block: zero its first row.
  const NlpStructure& s = nlp.structure();
  for (size_t e = 0; e < s.jac_rows.size(); ++e) {
    const int j = s.jac_rows[e];
    if (layout.rowKind(j) == riccati::RowKind::Defect && layout.rowStage(j) == 2 &&
        layout.rowLocal(j) == 0 && layout.variableKnot(s.jac_cols[e]) == 3 &&
        layout.variableLocal(s.jac_cols[e]) < layout.nx)
      v.jac[e] = 0.0;
  }
  FactorStatus f;
  compareWithDense(nlp, layout, v, &f);
  EXPECT_EQ(f.kind, FactorStatus::SingularDefect);
  EXPECT_EQ(f.stage, 2);
}

TEST(StageLayout, RefusesAnNlpWithoutStageStructureNamingTheCapability) {
  std::mt19937 rng(seed());
  StageOnlyNlp nlp({2, 2, 1, 0, {}, {}, false}, rng);
  struct Flat : StageOnlyNlp {
    using StageOnlyNlp::StageOnlyNlp;
    const StageStructure* stageStructure() const override { return nullptr; }
  } flat({2, 2, 1, 0, {}, {}, false}, rng);
  try {
    StageLayout layout(flat);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("capability: stage_structure"), std::string::npos)
        << e.what();
  }
}

TEST(StageLayout, RefusesAHessianEntryBetweenKnotsNoDefectJoins) {
  std::mt19937 rng(seed());
  StageOnlyNlp nlp({4, 2, 1, 0, {}, {}, false}, rng);
  nlp.s_.hess_rows.push_back(3 * 3);  // knot 3
  nlp.s_.hess_cols.push_back(1 * 3);  // knot 1
  try {
    StageLayout layout(nlp);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("knots 3 and 1"), std::string::npos) << e.what();
  }
}

TEST(StageLayout, RefusesAPathRowReadingAnotherKnot) {
  std::mt19937 rng(seed());
  StageOnlyNlp nlp({3, 2, 1, 0, {}, {}, false}, rng);
  const int row = nlp.st_.knots[1].path_rows.begin;
  nlp.s_.jac_rows.push_back(row);
  nlp.s_.jac_cols.push_back(2 * 3);  // knot 2's first state
  try {
    StageLayout layout(nlp);
    FAIL() << "accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("path row of knot 1"), std::string::npos) << e.what();
  }
}

// The transcribed examples: the layout read from multiple_shooting, values at
// the initial guess with random multipliers.
PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry;
    reg->setSearchPath({});
    reg->loadAll();
    return reg;
  }();
  return *r;
}

class TranscribedKkt : public ::testing::TestWithParam<std::pair<const char*, const char*>> {};

TEST_P(TranscribedKkt, NewtonStepMatchesDenseLu) {
  const auto [file, integrator] = GetParam();
  Config config = loadConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/" + file);
  applyOverride(config, std::string("integrator.plugin=") + integrator);
  applyOverride(config, "horizon.intervals=6");
  ocelot::Setup setup = buildSetup(config, registry());
  auto nlp = setup.transcription->transcribe(setup.problem);
  const StageLayout layout(*nlp);
  std::mt19937 rng(seed());
  const NlpStructure& s = nlp->structure();
  std::vector<double> x(s.num_variables), lambda(s.num_constraints);
  nlp->initialGuess(x.data());
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (auto& l : lambda) l = u(rng);
  Values v = randomValues(*nlp, layout, rng, 0.0);
  ASSERT_TRUE(nlp->jacobian(x.data(), v.jac.data())) << nlp->lastError();
  ASSERT_TRUE(nlp->hessian(x.data(), 1.0, lambda.data(), v.hess.data())) << nlp->lastError();
  // A diagonal of the size of the Hessian, as an interior-point iterate has.
  double hmax = 1.0;
  for (double h : v.hess) hmax = std::max(hmax, std::abs(h));
  for (auto& d : v.diag) d += hmax;
  FactorStatus f;
  const Comparison c = compareWithDense(*nlp, layout, v, &f);
  ASSERT_TRUE(f.ok()) << "stage " << f.stage;
  std::cout << file << " x " << integrator << ": nx " << layout.nx << ", nu " << layout.nu
            << ", np " << layout.np << ", cross coupling " << layout.cross_coupling
            << ", condition " << c.cond << ", forward " << c.forward << ", backward " << c.backward
            << "\n";
  // Backward stable whatever the conditioning; the same solution where it is well posed.
  EXPECT_LT(c.backward, 1e-12);
  if (c.cond < 1e8) {
    EXPECT_LT(c.forward, 1e-9) << file << " " << integrator;
  }
}

INSTANTIATE_TEST_SUITE_P(Examples, TranscribedKkt,
                         ::testing::Values(std::make_pair("double_integrator.yaml", "trapezoidal"),
                                           std::make_pair("double_integrator.yaml", "euler"),
                                           std::make_pair("double_integrator.yaml", "rk4"),
                                           std::make_pair("goddard.yaml", "trapezoidal"),
                                           std::make_pair("goddard.yaml", "rk4"),
                                           std::make_pair("goddard.yaml", "theta")));

}  // namespace
}  // namespace ocelot::test
