// A task plugin in a few lines: a smooth L1 effort, sum_i sqrt(u_i^2 + eps^2) - eps,
// on any control variable. Derivatives and sparsity come from automatic
// differentiation of the templated lambda.
#include <ocelot/plugin.hpp>
#include <ocelot/simple.hpp>

OCELOT_PLUGIN(registrar) {
  using namespace ocelot;
  registrar.addComponent(
      PluginKind::Cost, "smooth_effort",
      "Smooth L1 effort sum sqrt(u^2 + eps^2) - eps of one variable",
      Schema()
          .required("variable", ParamType::String, "the variable to penalise")
          .withDefault("size", ParamType::Int, "1", "its number of components")
          .positive()
          .withDefault("epsilon", ParamType::Double, "0.01", "smoothing near zero")
          .positive(),
      [](const BuildContext& ctx, const Params& p) {
        const int n = p.getInt("size");
        const double eps = p.getDouble("epsilon");
        return makeCost(ctx, {p.getString("variable")},
                        [n, eps](const auto* u, const KnotContext&, auto* out) {
                          out[0] = 0.0;
                          for (int i = 0; i < n; ++i)
                            out[0] += ad::sqrt(u[i] * u[i] + eps * eps) - eps;
                        });
      },
      R"(
horizon: {intervals: 4, final_time: 1.0}
dynamics: [{plugin: double_integrator}]
initial_state: {position: [0], velocity: [0]}
constraints: [{plugin: fix_value, variable: position, value: [1]}]
costs: [{plugin: smooth_effort, variable: acceleration}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)");
}
