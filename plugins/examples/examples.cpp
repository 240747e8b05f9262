// Dynamics of the example problems in examples/: chains of integrators and the
// Goddard rocket (COPS benchmark, normalised data).
#include <cmath>
#include <memory>

#include "ocelot/autodiff.hpp"
#include "ocelot/error.hpp"
#include "ocelot/plugin.hpp"

namespace ocelot {
namespace {

// xdot = u for a state and a control declared elsewhere (e.g. in the config).
class SingleIntegrator final : public ProblemComponent {
 public:
  SingleIntegrator(std::string instance, Params p)
      : instance_(std::move(instance)), p_(std::move(p)) {}
  void bind(const VariableLayout& layout) override {
    state_ = p_.getString("state");
    const std::string control = p_.getString("control");
    const int n = layout.get(state_, instance_).spec.size;
    if (layout.get(control, instance_).spec.size != n)
      p_.fail("control", "the control must have the size of the state (" + std::to_string(n) + ")");
    function_ = makeAutoDiffFunction("xdot", {{state_, n}, {control, n}}, n,
                                     [n](const auto* z, const KnotContext&, auto* out) {
                                       for (int i = 0; i < n; ++i) out[i] = z[n + i];
                                     });
  }
  std::vector<DynamicsTerm> dynamics() const override { return {{function_, {state_}}}; }

 private:
  std::string instance_;
  Params p_;
  std::string state_;
  KnotFunctionPtr function_;
};

// position'' = acceleration in `dimension` dimensions; declares its own variables.
class DoubleIntegrator final : public ProblemComponent {
 public:
  explicit DoubleIntegrator(const Params& p) : n_(p.getInt("dimension")) {
    if (p.has("acceleration_bound")) bound_ = p.getDouble("acceleration_bound");
  }
  void declareVariables(VariableLayout& layout) override {
    layout.declare({"position",
                    VariableKind::State,
                    n_,
                    shape(),
                    {},
                    {},
                    {},
                    {},
                    "double_integrator",
                    "position [m]"});
    layout.declare({"velocity",
                    VariableKind::State,
                    n_,
                    shape(),
                    {},
                    {},
                    {},
                    {},
                    "double_integrator",
                    "velocity [m/s]"});
    VariableSpec a{"acceleration",      VariableKind::Control, n_, shape(), {}, {}, {}, {},
                   "double_integrator", "acceleration [m/s^2]"};
    if (bound_ > 0) {
      a.lower.assign(n_, -bound_);
      a.upper.assign(n_, bound_);
    }
    layout.declare(a);
  }
  void bind(const VariableLayout&) override {
    const int n = n_;
    function_ = makeAutoDiffFunction("double_integrator", {{"velocity", n}, {"acceleration", n}},
                                     2 * n, [n](const auto* z, const KnotContext&, auto* out) {
                                       for (int i = 0; i < n; ++i) {
                                         out[i] = z[i];          // position' = velocity
                                         out[n + i] = z[n + i];  // velocity' = acceleration
                                       }
                                     });
  }
  std::vector<DynamicsTerm> dynamics() const override {
    return {{function_, {"position", "velocity"}}};
  }

 private:
  VariableShape shape() const { return n_ == 3 ? VariableShape::Vector3 : VariableShape::Generic; }
  int n_;
  double bound_ = 0;
  KnotFunctionPtr function_;
};

// Goddard rocket, COPS 3.0 normalised data: h0 = v0 = ... see docs/examples.md.
struct GoddardData {
  double h0 = 1.0, v0 = 0.0, m0 = 1.0, g0 = 1.0;
  double Tc = 3.5, hc = 500.0, vc = 620.0, mc = 0.6;
  double Tmax() const { return Tc * g0 * m0; }
  double Dc() const { return 0.5 * vc * m0 / g0; }
  double c() const { return 0.5 * std::sqrt(g0 * h0); }
  double mf() const { return mc * m0; }
};

class GoddardRocket final : public ProblemComponent {
 public:
  void declareVariables(VariableLayout& layout) override {
    const GoddardData d;
    layout.declare({"altitude",
                    VariableKind::State,
                    1,
                    VariableShape::Generic,
                    {},
                    {d.h0},
                    {},
                    {},
                    "goddard_rocket",
                    "altitude h (normalised)"});
    layout.declare({"speed",
                    VariableKind::State,
                    1,
                    VariableShape::Generic,
                    {},
                    {0.0},
                    {},
                    {},
                    "goddard_rocket",
                    "vertical speed v (normalised)"});
    layout.declare({"mass",
                    VariableKind::State,
                    1,
                    VariableShape::Generic,
                    {},
                    {d.mf()},
                    {d.m0},
                    {},
                    "goddard_rocket",
                    "mass m (normalised)"});
    layout.declare({"thrust",
                    VariableKind::Control,
                    1,
                    VariableShape::Generic,
                    {},
                    {0.0},
                    {d.Tmax()},
                    {},
                    "goddard_rocket",
                    "thrust T in [0, Tmax]"});
  }
  void bind(const VariableLayout&) override {
    const GoddardData d;
    function_ = makeAutoDiffFunction(
        "goddard", {{"altitude", 1}, {"speed", 1}, {"mass", 1}, {"thrust", 1}}, 3,
        [d](const auto* z, const KnotContext&, auto* out) {
          using std::exp;
          const auto& h = z[0];
          const auto& v = z[1];
          const auto& m = z[2];
          const auto& T = z[3];
          const auto drag = d.Dc() * v * v * ad::exp(-d.hc * (h - d.h0) / d.h0);
          const auto g = d.g0 * (d.h0 / h) * (d.h0 / h);
          out[0] = v;
          out[1] = (T - drag) / m - g;
          out[2] = -T / d.c();
        },
        {"altitude'", "speed'", "mass'"});
  }
  std::vector<DynamicsTerm> dynamics() const override {
    return {{function_, {"altitude", "speed", "mass"}}};
  }
  // COPS initial guess: h = 1, v = s (1 - s), m = m0 + (mf - m0) s, T = Tmax / 2.
  void initialGuess(const VariableLayout& L, const KnotContext& ctx, double* z) const override {
    const GoddardData d;
    const double s = ctx.num_knots > 1 ? static_cast<double>(ctx.knot) / (ctx.num_knots - 1) : 0.0;
    z[L.get("altitude").offset] = d.h0;
    z[L.get("speed").offset] = s * (1 - s);
    z[L.get("mass").offset] = d.m0 + (d.mf() - d.m0) * s;
    z[L.get("thrust").offset] = d.Tmax() / 2;
  }
  void initialState(const VariableLayout& L, double* x0, std::vector<bool>& fixed) const override {
    const GoddardData d;
    for (auto [name, value] :
         {std::pair<const char*, double>{"altitude", d.h0}, {"speed", d.v0}, {"mass", d.m0}}) {
      const int i = L.get(name).offset;
      x0[i] = value;
      fixed[i] = true;
    }
  }

 private:
  KnotFunctionPtr function_;
};

// A synthetic system of walking size for benchmarks: states in chunks of 8,
// each chunk coupled to the previous one (a banded Jacobian), one control
// chunk per state chunk, and a nonlinear path constraint per chunk.
class SyntheticBanded final : public ProblemComponent {
 public:
  explicit SyntheticBanded(const Params& p)
      : chunks_(p.getInt("chunks")), rows_(p.getInt("constraint_rows")) {}
  static std::string x(int c) { return "x" + std::to_string(c); }
  static std::string u(int c) { return "u" + std::to_string(c); }
  void declareVariables(VariableLayout& layout) override {
    for (int c = 0; c < chunks_; ++c) {
      VariableSpec xs{x(c),
                      VariableKind::State,
                      8,
                      VariableShape::Generic,
                      {},
                      {},
                      {},
                      {},
                      "synthetic_banded",
                      "state chunk"};
      xs.initial_guess.assign(8, 0.1 * (c + 1));
      layout.declare(xs);
      VariableSpec us{u(c),
                      VariableKind::Control,
                      8,
                      VariableShape::Generic,
                      {},
                      std::vector<double>(8, -10),
                      std::vector<double>(8, 10),
                      {},
                      "synthetic_banded",
                      "control chunk"};
      layout.declare(us);
    }
  }
  void bind(const VariableLayout&) override {
    dyn_.clear();
    cons_.clear();
    cost_.clear();
    for (int c = 0; c < chunks_; ++c) {
      const int prev = (c + chunks_ - 1) % chunks_;
      dyn_.push_back({makeAutoDiffFunction(
                          "chunk" + std::to_string(c), {{x(c), 8}, {x(prev), 8}, {u(c), 8}}, 8,
                          [](const auto* z, const KnotContext&, auto* out) {
                            for (int i = 0; i < 8; ++i)
                              out[i] = -z[i] + 0.1 * ad::sin(z[(i + 1) % 8]) * z[8 + i] + z[16 + i];
                          }),
                      {x(c)}});
      const int m = rows_;
      ConstraintTerm t;
      t.function = makeAutoDiffFunction("ball" + std::to_string(c), {{x(c), 8}, {u(c), 8}}, m,
                                        [m](const auto* z, const KnotContext&, auto* out) {
                                          for (int r = 0; r < m; ++r)
                                            out[r] = ad::square(z[r]) +
                                                     ad::square(z[8 + r]) * z[(r + 1) % 8];
                                        });
      t.lower.assign(m, -kInf);
      t.upper.assign(m, 25.0);
      cons_.push_back(t);
      CostTerm k;
      k.function = makeAutoDiffFunction("effort" + std::to_string(c), {{x(c), 8}, {u(c), 8}}, 1,
                                        [](const auto* z, const KnotContext&, auto* out) {
                                          out[0] = 0.0;
                                          for (int i = 0; i < 8; ++i)
                                            out[0] +=
                                                ad::square(z[i] - 0.5) + 0.1 * ad::square(z[8 + i]);
                                        });
      cost_.push_back(k);
    }
  }
  std::vector<DynamicsTerm> dynamics() const override { return dyn_; }
  std::vector<ConstraintTerm> constraints() const override { return cons_; }
  std::vector<CostTerm> costs() const override { return cost_; }

 private:
  int chunks_, rows_;
  std::vector<DynamicsTerm> dyn_;
  std::vector<ConstraintTerm> cons_;
  std::vector<CostTerm> cost_;
};

const char* kSyntheticExample = R"(
horizon: {intervals: 3, dt: 0.1}
dynamics: [{plugin: synthetic_banded, chunks: 2, constraint_rows: 2}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";

const char* kDoubleIntegratorExample = R"(
horizon: {intervals: 5, final_time: 1.0}
dynamics: [{plugin: double_integrator}]
initial_state: {position: [0], velocity: [0]}
constraints:
  - {plugin: fix_value, variable: position, value: [1]}
costs: [{plugin: quadratic, variable: acceleration, weights: [2]}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";

const char* kGoddardExample = R"(
horizon: {intervals: 5, final_time_variable: final_time}
variables:
  - {name: final_time, kind: parameter, lower: [0.05], upper: [1.0], initial_guess: [0.2]}
dynamics: [{plugin: goddard_rocket}]
constraints: [{plugin: fix_value, variable: mass, value: [0.6]}]
costs: [{plugin: linear, variable: altitude, coefficients: [-1], type: mayer}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";

const char* kSingleIntegratorExample = R"(
horizon: {intervals: 4, dt: 0.25}
variables:
  - {name: x, kind: state, size: 2, initial_guess: [0.2, 0.1]}
  - {name: u, kind: control, size: 2, initial_guess: [0.3, -0.2]}
dynamics: [{plugin: single_integrator, state: x, control: u}]
costs: [{plugin: quadratic, variable: u}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";

}  // namespace
}  // namespace ocelot

OCELOT_PLUGIN(registrar) {
  using namespace ocelot;
  registrar.addComponent(
      PluginKind::Dynamics, "single_integrator",
      "xdot = u for a state and a control of the same size declared elsewhere",
      Schema()
          .required("state", ParamType::String, "name of the state variable")
          .required("control", ParamType::String, "name of the control variable"),
      [](const BuildContext& ctx, const Params& p) {
        return std::make_shared<SingleIntegrator>(ctx.instance_name, p);
      },
      kSingleIntegratorExample);
  registrar.addComponent(
      PluginKind::Dynamics, "double_integrator",
      "position'' = acceleration; declares states position, velocity and control acceleration",
      Schema()
          .withDefault("dimension", ParamType::Int, "1", "number of dimensions")
          .range(1, 16)
          .optional("acceleration_bound", ParamType::Double, "symmetric bound on the acceleration")
          .positive(),
      [](const BuildContext&, const Params& p) { return std::make_shared<DoubleIntegrator>(p); },
      kDoubleIntegratorExample);
  registrar.addComponent(
      PluginKind::Dynamics, "synthetic_banded",
      "Synthetic banded system of walking size for benchmarks (8-state chunks coupled in a ring)",
      Schema()
          .withDefault("chunks", ParamType::Int, "11",
                       "number of 8-state chunks (11 gives 88 states)")
          .range(1, 64)
          .withDefault("constraint_rows", ParamType::Int, "4", "path-constraint rows per chunk")
          .range(1, 8),
      [](const BuildContext&, const Params& p) { return std::make_shared<SyntheticBanded>(p); },
      kSyntheticExample);
  registrar.addComponent(
      PluginKind::Dynamics, "goddard_rocket",
      "Goddard rocket (COPS normalised data): states altitude, speed, mass; control thrust",
      Schema(),
      [](const BuildContext&, const Params&) { return std::make_shared<GoddardRocket>(); },
      kGoddardExample);
}
