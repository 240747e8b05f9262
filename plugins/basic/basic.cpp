// Generic building blocks that apply to any variable: fixing values, ranges at
// selected knots, quadratic and linear costs.
#include <memory>

#include "ocelot/autodiff.hpp"
#include "ocelot/error.hpp"
#include "ocelot/plugin.hpp"

namespace ocelot {
namespace {

// Reads `key` as one value per component of `var` (a single value is broadcast).
std::vector<double> perComponent(const Params& p, const std::string& key, int size,
                                 double fallback) {
  if (!p.has(key)) return std::vector<double>(size, fallback);
  std::vector<double> v = p.getDoubles(key);
  if (v.size() == 1 && size > 1) v.assign(size, v[0]);
  if (static_cast<int>(v.size()) != size)
    p.fail(key, "expected " + std::to_string(size) + " values (the size of the variable), got " +
                    std::to_string(v.size()));
  return v;
}

// A constraint lo <= var - offset <= hi at selected knots (linear, so the
// Hessian pattern is empty).
class VariableConstraint final : public ProblemComponent {
 public:
  VariableConstraint(std::string instance, Params params, bool equality, KnotSelection knots)
      : instance_(std::move(instance)), p_(std::move(params)), equality_(equality), knots_(knots) {}

  void bind(const VariableLayout& layout) override {
    const std::string var = p_.getString("variable");
    const VariableInfo* info = nullptr;
    try {
      info = &layout.get(var, instance_);
    } catch (const ConfigError& e) {
      p_.fail("variable", e.what());
    }
    const int n = info->spec.size;
    if (equality_) {
      lower_ = upper_ = perComponent(p_, "value", n, 0.0);
    } else {
      lower_ = perComponent(p_, "lower", n, -kInf);
      upper_ = perComponent(p_, "upper", n, kInf);
      for (int i = 0; i < n; ++i)
        if (lower_[i] > upper_[i]) p_.fail("lower", "lower bound above upper bound");
    }
    std::vector<std::string> names = columnNames(info->spec);
    function_ = std::make_shared<Identity>(var, n, names);
  }
  std::vector<ConstraintTerm> constraints() const override {
    ConstraintTerm t;
    t.function = function_;
    t.lower = lower_;
    t.upper = upper_;
    t.knots = knots_;
    return {t};
  }

 private:
  // out = z: a linear function with an identity Jacobian and no Hessian.
  class Identity final : public KnotFunction {
   public:
    Identity(std::string var, int n, std::vector<std::string> names)
        : var_(std::move(var)), n_(n), names_(std::move(names)) {
      for (int i = 0; i < n; ++i) jac_.add(i, i);
    }
    std::string name() const override { return "value of " + var_; }
    std::vector<FunctionInput> inputs() const override { return {{var_, n_}}; }
    int outputSize() const override { return n_; }
    std::string outputName(int row) const override { return names_[row]; }
    const Sparsity& jacobianSparsity() const override { return jac_; }
    const Sparsity& hessianSparsity() const override { return hes_; }
    void evaluate(const double* z, const KnotContext&, FunctionData*, double* out) const override {
      std::copy(z, z + n_, out);
    }
    void jacobian(const double*, const KnotContext&, FunctionData*, double* v) const override {
      std::fill(v, v + n_, 1.0);
    }
    void hessian(const double*, const KnotContext&, FunctionData*, const double*,
                 double*) const override {}

   private:
    std::string var_;
    int n_;
    std::vector<std::string> names_;
    Sparsity jac_, hes_;
  };

  std::string instance_;
  Params p_;
  bool equality_;
  KnotSelection knots_;
  std::vector<double> lower_, upper_;
  KnotFunctionPtr function_;
};

// sum_i w_i (v_i - r_i)^2 / 2, or c . v for the linear cost.
class VariableCost final : public ProblemComponent {
 public:
  VariableCost(std::string instance, Params params, bool quadratic)
      : instance_(std::move(instance)), p_(std::move(params)), quadratic_(quadratic) {}

  void bind(const VariableLayout& layout) override {
    const std::string var = p_.getString("variable");
    const VariableInfo* info = nullptr;
    try {
      info = &layout.get(var, instance_);
    } catch (const ConfigError& e) {
      p_.fail("variable", e.what());
    }
    const int n = info->spec.size;
    if (n > ad::kMaxInputs) p_.fail("variable", "variable too large for this cost");
    if (quadratic_) {
      weights_ = perComponent(p_, "weights", n, 1.0);
      *reference_ = perComponent(p_, "reference", n, 0.0);
      auto w = weights_;
      auto r = reference_;  // shared, so that hooks can move it between solves
      function_ = makeAutoDiffFunction("quadratic", {{var, n}}, 1,
                                       [w, r](const auto* z, const KnotContext&, auto* out) {
                                         out[0] = 0.0;
                                         for (size_t i = 0; i < w.size(); ++i)
                                           out[0] += 0.5 * w[i] * ad::square(z[i] - (*r)[i]);
                                       });
    } else {
      auto c = perComponent(p_, "coefficients", n, 1.0);
      function_ = makeAutoDiffFunction("linear", {{var, n}}, 1,
                                       [c](const auto* z, const KnotContext&, auto* out) {
                                         out[0] = 0.0;
                                         for (size_t i = 0; i < c.size(); ++i)
                                           out[0] += c[i] * z[i];
                                       });
    }
  }
  std::vector<CostTerm> costs() const override {
    CostTerm t;
    t.function = function_;
    t.type = p_.getString("type") == "mayer" ? CostTerm::Type::Mayer : CostTerm::Type::Lagrange;
    return {t};
  }
  std::vector<std::string> runtimeParameterNames() const override {
    return quadratic_ ? std::vector<std::string>{"reference"} : std::vector<std::string>{};
  }
  std::vector<double> runtimeParameter(const std::string& name) const override {
    if (!quadratic_ || name != "reference") return ProblemComponent::runtimeParameter(name);
    return *reference_;
  }
  void setRuntimeParameter(const std::string& name, const std::vector<double>& value) override {
    if (!quadratic_ || name != "reference")
      return ProblemComponent::setRuntimeParameter(name, value);
    if (value.size() != reference_->size())
      throw ConfigError("plugin '" + instance_ + "': reference needs " +
                        std::to_string(reference_->size()) + " values, got " +
                        std::to_string(value.size()));
    *reference_ = value;
  }

 private:
  std::string instance_;
  Params p_;
  bool quadratic_;
  std::vector<double> weights_;
  std::shared_ptr<std::vector<double>> reference_ = std::make_shared<std::vector<double>>();
  KnotFunctionPtr function_;
};

const char* kExample = R"(
horizon: {intervals: 4, dt: 0.25}
variables:
  - {name: x, kind: state, size: 2, initial_guess: [0.2, 0.1]}
  - {name: u, kind: control, size: 2, initial_guess: [0.3, -0.2]}
dynamics: [{plugin: single_integrator, state: x, control: u}]
constraints:
  - {plugin: fix_value, variable: x, value: [1, 0]}
  - {plugin: variable_range, variable: u, lower: -2, upper: 2}
costs:
  - {plugin: quadratic, variable: u, weights: [1, 2], reference: [0.5, 0]}
  - {plugin: linear, variable: x, coefficients: [1, -1], type: mayer}
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";

}  // namespace
}  // namespace ocelot

OCELOT_PLUGIN(registrar) {
  using namespace ocelot;
  registrar.addComponent(
      PluginKind::Constraint, "fix_value",
      "Fixes a variable to given values at selected knots (default: the final knot)",
      Schema()
          .required("variable", ParamType::String, "name of the variable")
          .required("value", ParamType::DoubleList,
                    "values, one per component (a single value applies to all)"),
      [](const BuildContext& ctx, const Params& p) {
        KnotSelection k;
        k.which = KnotSelection::Which::Final;
        return std::make_shared<VariableConstraint>(ctx.instance_name, p, true, k);
      },
      kExample);
  registrar.addComponent(
      PluginKind::Constraint, "variable_range",
      "Keeps a variable within [lower, upper] at selected knots (default: all)",
      Schema()
          .required("variable", ParamType::String, "name of the variable")
          .optional("lower", ParamType::DoubleList, "lower bounds (default -inf)")
          .allowInfinite()
          .optional("upper", ParamType::DoubleList, "upper bounds (default +inf)")
          .allowInfinite(),
      [](const BuildContext& ctx, const Params& p) {
        return std::make_shared<VariableConstraint>(ctx.instance_name, p, false, KnotSelection{});
      },
      kExample);
  registrar.addComponent(
      PluginKind::Cost, "quadratic",
      "Weighted squared distance of a variable from a reference: sum w_i (v_i - r_i)^2 / 2",
      Schema()
          .required("variable", ParamType::String, "name of the variable")
          .optional("weights", ParamType::DoubleList, "per-component weights (default 1)")
          .optional("reference", ParamType::DoubleList,
                    "reference values (default 0); runtime parameter 'reference' for hooks")
          .withDefault("type", ParamType::String, "lagrange",
                       "lagrange (integrated over the horizon) or mayer (final knot)")
          .choices({"lagrange", "mayer"}),
      [](const BuildContext& ctx, const Params& p) {
        return std::make_shared<VariableCost>(ctx.instance_name, p, true);
      },
      kExample);
  registrar.addComponent(
      PluginKind::Cost, "linear",
      "Linear cost c . v of a variable; as a mayer term it maximises or minimises a final value",
      Schema()
          .required("variable", ParamType::String, "name of the variable")
          .optional("coefficients", ParamType::DoubleList, "per-component coefficients (default 1)")
          .withDefault("type", ParamType::String, "mayer",
                       "lagrange (integrated over the horizon) or mayer (final knot)")
          .choices({"lagrange", "mayer"}),
      [](const BuildContext& ctx, const Params& p) {
        return std::make_shared<VariableCost>(ctx.instance_name, p, false);
      },
      kExample);
}
