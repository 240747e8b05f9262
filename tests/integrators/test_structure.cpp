// Declared patterns (complete, lower-triangular, not dense when f is sparse),
// the plugin descriptions and schemas, and the errors users see.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <cmath>
#include <random>
#include <set>
#include <utility>

#include "integrator_support.hpp"
#include "mock_dynamics.hpp"
#include "ocelot/error.hpp"
#include "ocelot/params.hpp"

namespace ocelot::test {
namespace {

TEST(Registry, EveryIntegratorPluginIsLoaded) {
  std::set<std::string> names;
  for (const std::string& n : integratorNames()) names.insert(n);
  for (const char* expected : {"euler", "rk4", "trapezoidal", "theta"})
    EXPECT_EQ(names.count(expected), 1u);
#ifdef OCELOT_TEST_HAVE_CVODES
  EXPECT_EQ(names.count("cvodes"), 1u);
#endif
  for (const PluginClass* c : integratorRegistry().classes(PluginKind::Integrator)) {
    EXPECT_FALSE(c->description.empty()) << c->name;
    EXPECT_EQ(c->description.find('\n'), std::string::npos) << c->name << ": one line";
    EXPECT_FALSE(c->example_config.empty()) << c->name;
    EXPECT_NO_THROW(YAML::Load(c->example_config)) << c->name;
    EXPECT_NE(c->library.find("libocelot_" + c->name + ".so"), std::string::npos) << c->library;
  }
}

TEST(Registry, SchemasAreDocumentedAndBounded) {
  for (const PluginClass* c : integratorRegistry().classes(PluginKind::Integrator)) {
    for (const ParamSpec& p : c->schema.params()) {
      SCOPED_TRACE(c->name + "." + p.name);
      EXPECT_FALSE(p.doc.empty());
      if (p.type == ParamType::Double || p.type == ParamType::Int) {
        EXPECT_TRUE(p.min.has_value());
        EXPECT_TRUE(p.max.has_value());
      }
      if (p.type == ParamType::String) {
        EXPECT_FALSE(p.choices.empty());
      }
      EXPECT_FALSE(p.default_value.empty());
    }
    // Defaults validate and build.
    EXPECT_NO_THROW(makeIntegrator(c->name)) << c->name;
    // Unknown keys are refused.
    EXPECT_THROW(makeIntegrator(c->name, "{no_such_option: 1}"), ConfigError) << c->name;
  }
}

#ifdef OCELOT_TEST_HAVE_CVODES
TEST(Registry, CvodesOptionsAreChecked) {
  try {
    makeIntegrator("cvodes", "{rtoll: 1.0e-6}");
    FAIL() << "a misspelt key was accepted";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("did you mean 'rtol'"), std::string::npos) << e.what();
  }
  EXPECT_THROW(makeIntegrator("cvodes", "{rtol: -1.0}"), ConfigError);
  EXPECT_THROW(makeIntegrator("cvodes", "{atol: 0.0}"), ConfigError);
  EXPECT_THROW(makeIntegrator("cvodes", "{max_steps: 0}"), ConfigError);
  EXPECT_THROW(makeIntegrator("cvodes", "{method: rk45}"), ConfigError);
  EXPECT_THROW(makeIntegrator("cvodes", "{linear_solver: gmres}"), ConfigError);
  EXPECT_NO_THROW(makeIntegrator("cvodes",
                                 "{method: adams, linear_solver: sparse, "
                                 "sensitivity_method: simultaneous, "
                                 "sensitivity_error_control: false}"));
}

TEST(Errors, CvodesHasNoHessian) {
  auto integ = makeIntegrator("cvodes");
  const auto dyn = pendulum();
  integ->setup(*dyn);
  EXPECT_FALSE(integ->providesExactHessian());
  EXPECT_EQ(integ->defectHessianSparsity().nnz(), 0);
  auto data = integ->createData();
  std::vector<double> w(integ->intervalLayout().size(), 0.1), l(2, 1.0), v(1);
  try {
    integ->defectHessian(w.data(), intervalContext(0, 0.1), *data, l.data(), v.data());
    FAIL() << "defectHessian did not throw";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("limited-memory"), std::string::npos) << e.what();
  }
}

TEST(Errors, CvodesReportsAFailedIntegration) {
  // x' = x^2 blows up before s = 1 from x0 = 1 with h = 2.
  const auto dyn = makeAdDynamics(
      "blowup", 1, 0, 0, [](const auto* z, const KnotContext&, auto* xd) { xd[0] = z[0] * z[0]; });
  auto [integ, data] = prepare("cvodes", *dyn, "{max_steps: 200}");
  const std::vector<double> w = {1.0, 1.0, 2.0};
  double d = 0.0;
  try {
    integ->defect(w.data(), intervalContext(0.0, 2.0, 4), *data, &d);
    FAIL() << "no error for a solution that blows up";
  } catch (const EvaluationError& e) {
    const std::string msg = e.what();
    EXPECT_NE(msg.find("cvodes"), std::string::npos) << msg;
    EXPECT_NE(msg.find("knot 4"), std::string::npos) << msg;
  }
  // The same data works again afterwards.
  const std::vector<double> ok = {0.1, 0.1, 0.5};
  EXPECT_NO_THROW(integ->defect(ok.data(), intervalContext(0.0, 0.5), *data, &d));
  EXPECT_NEAR(d, 0.1 - 0.1 / (1.0 - 0.1 * 0.5), 1e-7);
}
#endif

// An exception thrown by the dynamics reaches the caller unchanged, also from
// inside CVODES' callbacks, and the data stays usable.
TEST(Errors, DynamicsExceptionsPropagate) {
  const auto dyn =
      makeAdDynamics("fragile", 1, 0, 0, [](const auto* z, const KnotContext&, auto* xd) {
        if (ad::value(z[0]) > 2.0) throw EvaluationError("fragile: state above 2");
        xd[0] = z[0];
      });
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE(name);
    auto [integ, data] = prepare(name, *dyn);
    const std::vector<double> bad = {3.0, 3.0, 0.1}, good = {1.0, 1.1, 0.1};
    std::vector<double> d(1), jac(integ->defectJacobianSparsity().nnz());
    try {
      integ->defect(bad.data(), intervalContext(0.0, 0.1), *data, d.data());
      FAIL() << "no exception";
    } catch (const EvaluationError& e) {
      EXPECT_STREQ(e.what(), "fragile: state above 2");
    }
    EXPECT_THROW(integ->defectJacobian(bad.data(), intervalContext(0.0, 0.1), *data, jac.data()),
                 EvaluationError);
    integ->defect(good.data(), intervalContext(0.0, 0.1), *data, d.data());
    EXPECT_NEAR(d[0], 1.1 - std::exp(0.1), 0.01);
  }
}

TEST(Errors, UseBeforeSetupIsExplained) {
  for (const std::string& name : integratorNames()) {
    auto integ = makeIntegrator(name);
    try {
      integ->createData();
      FAIL() << name << ": createData() before setup() did not throw";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("setup"), std::string::npos) << e.what();
    }
  }
}

TEST(Errors, ExactHessianCapability) {
  for (const std::string& name : integratorNames())
    EXPECT_EQ(makeIntegrator(name)->providesExactHessian(), name != "cvodes") << name;
}

// Block-diagonal f: no declared entry may couple two blocks.
TEST(Sparsity, BlockDiagonalDynamicsGiveBlockPatterns) {
  const int blocks = 5;
  const auto dyn = pendulumBlocks(blocks);
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE(name);
    auto integ = makeIntegrator(name);
    integ->setup(*dyn);
    const IntervalLayout& L = integ->intervalLayout();
    // Block of a column of w, or -1 for p and h (shared by every block).
    auto block = [&](int c) {
      if (c >= L.p()) return -1;
      if (c < L.u0()) return (c - L.x0()) / 2;
      if (c < L.x1()) return c - L.u0();
      if (c < L.u1()) return (c - L.x1()) / 2;
      return c - L.u1();
    };
    const Sparsity& J = integ->defectJacobianSparsity();
    for (int k = 0; k < J.nnz(); ++k) {
      const int b = block(J.cols[k]);
      EXPECT_TRUE(b < 0 || b == J.rows[k] / 2)
          << "Jacobian entry (" << J.rows[k] << ", " << J.cols[k] << ") couples two blocks";
    }
    const Sparsity& H = integ->defectHessianSparsity();
    for (int k = 0; k < H.nnz(); ++k) {
      EXPECT_GE(H.rows[k], H.cols[k]);
      const int a = block(H.rows[k]), b = block(H.cols[k]);
      EXPECT_TRUE(a < 0 || b < 0 || a == b)
          << "Hessian entry (" << H.rows[k] << ", " << H.cols[k] << ") couples two blocks";
    }
    const double jdensity = J.nnz() / (double(L.nx) * L.size());
    EXPECT_LT(jdensity, 0.35);
    if (integ->providesExactHessian()) {
      const double hdensity = H.nnz() / (0.5 * L.size() * (L.size() + 1));
      EXPECT_LT(hdensity, 0.25);
    }
  }
}

// Patterns have no duplicate entries, and at the walking size they stay sparse.
void checkWalkingSized(const std::string& label, const ContinuousDynamics& dyn, double density) {
  for (const std::string& name : integratorNames()) {
    SCOPED_TRACE(name);
    auto integ = makeIntegrator(name);
    integ->setup(dyn);
    const IntervalLayout& L = integ->intervalLayout();
    for (const Sparsity* s : {&integ->defectJacobianSparsity(), &integ->defectHessianSparsity()}) {
      std::set<std::pair<int, int>> seen;
      for (int k = 0; k < s->nnz(); ++k)
        EXPECT_TRUE(seen.insert({s->rows[k], s->cols[k]}).second)
            << "duplicate entry (" << s->rows[k] << ", " << s->cols[k] << ")";
    }
    const int jn = integ->defectJacobianSparsity().nnz(), hn = integ->defectHessianSparsity().nnz();
    std::cout << "[ integrators ] " << name << " on the " << label << ": Jacobian " << jn
              << " nonzeros (" << 100.0 * jn / (double(L.nx) * L.size()) << "% of dense), Hessian "
              << hn << " (" << 100.0 * hn / (0.5 * L.size() * (L.size() + 1)) << "%)\n";
    if (name != "cvodes") {  // the chain closes a ring: the exact flow is dense in x0
      EXPECT_LT(jn, density * L.nx * L.size());
      EXPECT_LT(hn, density * 0.5 * L.size() * (L.size() + 1));
    }
  }
}

TEST(Sparsity, WalkingSizedSystemsStaySparse) {
  const std::shared_ptr<ContinuousDynamics> chain = std::make_shared<ChainDynamics>(87, 78, 2);
  const std::shared_ptr<ContinuousDynamics> walking = walkingLike();
  checkWalkingSized("87x78 chain", *chain, 0.1);
  checkWalkingSized("walking-like system", *walking, 0.25);
}
}  // namespace
}  // namespace ocelot::test
