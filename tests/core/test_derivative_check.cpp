#include "ocelot/autodiff.hpp"
#include "ocelot/derivative_check.hpp"
#include "test_support.hpp"

using namespace ocelot;

namespace {

// A function whose hand-written Jacobian is wrong in one entry, or misses a
// nonzero in its declared sparsity.
class Faulty final : public KnotFunction {
 public:
  enum class Fault { None, WrongValue, MissingSparsity, WrongHessian };
  explicit Faulty(Fault f) : fault_(f) {
    jac_.add(0, 0);
    jac_.add(1, 1);
    if (fault_ != Fault::MissingSparsity) jac_.add(1, 0);
    hes_.add(0, 0);
    hes_.add(1, 0);
  }
  std::string name() const override { return "faulty"; }
  std::vector<FunctionInput> inputs() const override { return {{"q", 2}}; }
  int outputSize() const override { return 2; }
  std::string outputName(int r) const override { return r == 0 ? "square" : "product"; }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }
  // out = [q0^2, q0 q1]
  void evaluate(const double* z, const KnotContext&, FunctionData*, double* out) const override {
    out[0] = z[0] * z[0];
    out[1] = z[0] * z[1];
  }
  void jacobian(const double* z, const KnotContext&, FunctionData*, double* v) const override {
    v[0] = 2 * z[0];
    v[1] = fault_ == Fault::WrongValue ? 1.5 * z[0] : z[0];
    if (fault_ != Fault::MissingSparsity) v[2] = z[1];
  }
  void hessian(const double*, const KnotContext&, FunctionData*, const double* w,
               double* v) const override {
    v[0] = 2 * w[0];
    v[1] = fault_ == Fault::WrongHessian ? 0.0 : w[1];
  }

 private:
  Fault fault_;
  Sparsity jac_, hes_;
};

CheckReport run(Faulty::Fault f) {
  Faulty fn(f);
  CheckOptions opt;
  opt.seed = 3;
  std::cout << "seed " << opt.seed << "\n";
  return checkFunction(fn, {"q_0", "q_1"}, "my_plugin", {0.3, -0.7}, KnotContext{}, opt);
}

}  // namespace

TEST(DerivativeCheck, PassesOnCorrectDerivatives) {
  CheckReport r = run(Faulty::Fault::None);
  EXPECT_TRUE(r.passed) << r.summary();
  EXPECT_EQ(r.functions_checked, 1);
}

TEST(DerivativeCheck, CatchesAWrongJacobianAndNamesIt) {
  CheckReport r = run(Faulty::Fault::WrongValue);
  ASSERT_FALSE(r.passed);
  EXPECT_EQ(r.worst.what, "jacobian");
  EXPECT_EQ(r.worst.owner, "my_plugin");
  EXPECT_EQ(r.worst.function, "faulty");
  EXPECT_NE(r.worst.location.find("row 'product'"), std::string::npos) << r.worst.location;
  EXPECT_NE(r.worst.location.find("variable q_1"), std::string::npos) << r.worst.location;
  EXPECT_NE(r.summary().find("plugin 'my_plugin'"), std::string::npos);
}

TEST(DerivativeCheck, CatchesANonzeroOutsideTheDeclaredSparsity) {
  CheckReport r = run(Faulty::Fault::MissingSparsity);
  ASSERT_FALSE(r.passed);
  bool found = false;
  for (const auto& f : r.failures)
    found = found ||
            (f.what == "sparsity-jacobian" && f.location.find("variable q_0") != std::string::npos);
  EXPECT_TRUE(found) << r.summary();
}

TEST(DerivativeCheck, CatchesAWrongHessian) {
  CheckReport r = run(Faulty::Fault::WrongHessian);
  ASSERT_FALSE(r.passed);
  EXPECT_EQ(r.worst.what, "hessian");
  EXPECT_NE(r.worst.location.find("q_1 x q_0"), std::string::npos) << r.worst.location;
}

#include "ocelot/config.hpp"

namespace {
ocelot::PluginRegistry& loadedRegistry() {
  static ocelot::PluginRegistry* r = [] {
    auto* reg = new ocelot::PluginRegistry;
    reg->loadAll();
    return reg;
  }();
  return *r;
}
}  // namespace

// The assembled NLP (placement of every block in the Jacobian and Hessian),
// with nonlinear path constraints at every knot and coupled dynamics.
TEST(NlpCheck, AssembledJacobianAndHessianOfMultipleShooting) {
  for (const char* integrator : {"trapezoidal", "rk4", "euler"}) {
    const std::string text = std::string(R"(
horizon: {intervals: 3, dt: 0.1}
dynamics: [{plugin: synthetic_banded, chunks: 2, constraint_rows: 3}]
integrator: {plugin: )") + integrator +
                             R"(}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";
    ocelot::Config c = ocelot::parseConfig(text, "nlp check", ".");
    ocelot::Setup s = ocelot::buildSetup(c, loadedRegistry());
    auto nlp = s.transcription->transcribe(s.problem);
    std::vector<double> x(nlp->structure().num_variables);
    nlp->initialGuess(x.data());
    CheckOptions opt;
    opt.seed = 11;
    opt.points = 2;
    opt.sample_scale = 0.1;
    std::cout << integrator << ": seed " << opt.seed << "\n";
    CheckReport r = checkNlp(*nlp, x, opt);
    EXPECT_TRUE(r.passed) << integrator << ": " << r.summary();
  }
}

TEST(NlpCheck, FreeFinalTimeColumns) {
  ocelot::Config c = ocelot::loadConfig(std::string(OCELOT_SOURCE_DIR) + "/examples/goddard.yaml");
  ocelot::applyOverride(c, "horizon.intervals=4");
  ocelot::Setup s = ocelot::buildSetup(c, loadedRegistry());
  auto nlp = s.transcription->transcribe(s.problem);
  std::vector<double> x(nlp->structure().num_variables);
  nlp->initialGuess(x.data());
  CheckOptions opt;
  opt.seed = 12;
  opt.points = 2;
  opt.sample_scale = 0.01;
  std::cout << "seed " << opt.seed << "\n";
  CheckReport r = checkNlp(*nlp, x, opt);
  EXPECT_TRUE(r.passed) << r.summary();
}

// A path constraint at knot 0 that reads only fixed initial states is a constant
// there: multiple_shooting drops it (unless told to keep it), so the constraint
// Jacobian stays full rank; constraints that read a control stay.
TEST(NlpCheck, ConstraintsOnFixedInitialStatesAreDroppedAtKnotZero) {
  auto build = [](const std::string& mode) {
    const std::string text = R"(
horizon: {intervals: 4, dt: 0.1}
dynamics: [{plugin: double_integrator}]
initial_state: {position: [0], velocity: [0]}
constraints:
  - {plugin: variable_range, name: position_range, variable: position, lower: [-1], upper: [2]}
  - {plugin: variable_range, name: acceleration_range, variable: acceleration, lower: [-3], upper: [3]}
costs: [{plugin: quadratic, variable: acceleration, weights: [1]}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting, fixed_initial_constraints: )" +
                             mode + R"(}
solver: {plugin: ipopt}
)";
    ocelot::Config c = ocelot::parseConfig(text, "initial constraints", ".");
    return ocelot::buildSetup(c, loadedRegistry());
  };
  ocelot::Setup keep = build("keep"), drop = build("drop");
  auto nk = keep.transcription->transcribe(keep.problem);
  auto nd = drop.transcription->transcribe(drop.problem);
  ASSERT_EQ(nk->structure().num_constraints, nd->structure().num_constraints + 1);
  auto rowsAtKnot0 = [](ocelot::TranscribedNlp& n, const std::string& plugin) {
    int count = 0;
    for (int j = 0; j < n.structure().num_constraints; ++j) {
      const std::string name = n.constraintName(j);
      if (name.find("'" + plugin + "'") != std::string::npos &&
          name.find("knot 0,") != std::string::npos)
        ++count;
    }
    return count;
  };
  EXPECT_EQ(rowsAtKnot0(*nk, "position_range"), 1);
  EXPECT_EQ(rowsAtKnot0(*nd, "position_range"), 0);
  EXPECT_EQ(rowsAtKnot0(*nd, "acceleration_range"), 1);
  std::vector<double> x(nd->structure().num_variables);
  nd->initialGuess(x.data());
  CheckOptions opt;
  opt.seed = 13;
  opt.points = 2;
  std::cout << "seed " << opt.seed << "\n";
  CheckReport r = checkNlp(*nd, x, opt);
  EXPECT_TRUE(r.passed) << r.summary();
}
