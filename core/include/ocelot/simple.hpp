#pragma once
// Shortcuts for plugins whose mathematics is one templated function of some
// named variables: derivatives and sparsity come from automatic differentiation.
//
//   registrar.addComponent(PluginKind::Cost, "com_height", "Keeps the CoM at a height",
//       Schema().withDefault("height", ParamType::Double, "0.5", "target height [m]"),
//       [](const BuildContext& ctx, const Params& p) {
//         const double target = p.getDouble("height");
//         return makeCost(ctx, {"com"}, [target](const auto* z, const KnotContext&, auto* out) {
//           out[0] = ad::square(z[2] - target);
//         });
//       });
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "ocelot/autodiff.hpp"
#include "ocelot/component.hpp"

namespace ocelot {

template <class F>
class FunctionComponent final : public ProblemComponent {
 public:
  enum class Role { Cost, Constraint };
  FunctionComponent(Role role, std::string name, std::vector<std::string> variables, int outputs,
                    F f)
      : role_(role),
        name_(std::move(name)),
        variables_(std::move(variables)),
        outputs_(outputs),
        f_(std::move(f)) {}

  void bind(const VariableLayout& layout) override {
    std::vector<FunctionInput> inputs;
    for (const auto& v : variables_) inputs.push_back({v, layout.get(v, name_).spec.size});
    function_ = makeAutoDiffFunction(name_, inputs, outputs_, f_, output_names_);
  }
  std::vector<CostTerm> costs() const override {
    if (role_ != Role::Cost) return {};
    CostTerm t;
    t.function = function_;
    t.type = cost_type_;
    return {t};
  }
  std::vector<ConstraintTerm> constraints() const override {
    if (role_ != Role::Constraint) return {};
    ConstraintTerm t;
    t.function = function_;
    t.lower = lower_;
    t.upper = upper_;
    t.knots = knots_;
    return {t};
  }

  FunctionComponent& mayer() {
    cost_type_ = CostTerm::Type::Mayer;
    return *this;
  }
  FunctionComponent& bounds(std::vector<double> lower, std::vector<double> upper) {
    lower_ = std::move(lower);
    upper_ = std::move(upper);
    return *this;
  }
  FunctionComponent& knots(KnotSelection k) {
    knots_ = k;
    return *this;
  }
  FunctionComponent& outputNames(std::vector<std::string> names) {
    output_names_ = std::move(names);
    return *this;
  }

 private:
  Role role_;
  std::string name_;
  std::vector<std::string> variables_;
  int outputs_;
  F f_;
  KnotFunctionPtr function_;
  CostTerm::Type cost_type_ = CostTerm::Type::Lagrange;
  std::vector<double> lower_, upper_;
  KnotSelection knots_;
  std::vector<std::string> output_names_;
};

// A Lagrange cost (integrated over the horizon) from `f(z, ctx, out)` with out[0] the
// integrand; call .mayer() on the result for a terminal cost.
template <class F>
std::shared_ptr<FunctionComponent<F>> makeCost(const BuildContext& ctx,
                                               std::vector<std::string> variables, F f) {
  return std::make_shared<FunctionComponent<F>>(FunctionComponent<F>::Role::Cost, ctx.instance_name,
                                                std::move(variables), 1, std::move(f));
}

// A path constraint lower <= f(z) <= upper with `outputs` rows.
template <class F>
std::shared_ptr<FunctionComponent<F>> makeConstraint(const BuildContext& ctx,
                                                     std::vector<std::string> variables,
                                                     std::vector<double> lower,
                                                     std::vector<double> upper, F f) {
  const int m = static_cast<int>(lower.size());
  auto c = std::make_shared<FunctionComponent<F>>(FunctionComponent<F>::Role::Constraint,
                                                  ctx.instance_name, std::move(variables), m,
                                                  std::move(f));
  c->bounds(std::move(lower), std::move(upper));
  return c;
}

}  // namespace ocelot
