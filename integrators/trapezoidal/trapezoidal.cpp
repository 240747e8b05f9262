// Implicit trapezoidal rule, the paper's discretisation:
//   d = x1 - x0 - h/2 (f(x0, u0, p, t0) + f(x1, u1, p, t1)).
#include <memory>

#include "../common/example_config.hpp"
#include "../common/stage_integrator.hpp"
#include "ocelot/plugin.hpp"

namespace {
ocelot::integrators::StageScheme trapezoidalScheme() {
  ocelot::integrators::StageScheme s;
  s.name = "trapezoidal";
  s.c = {0.0, 1.0};
  s.from_x1 = {false, true};
  s.b = {0.5, 0.5};
  return s;
}
}  // namespace

OCELOT_PLUGIN(registrar) {
  registrar.addIntegrator(
      "trapezoidal",
      "Implicit trapezoidal rule, second order, the defect of both knots' dynamics (the paper's)",
      ocelot::Schema{},
      [](const ocelot::BuildContext&, const ocelot::Params&) {
        return std::make_shared<ocelot::integrators::StageIntegrator>(trapezoidalScheme());
      },
      ocelot::integrators::exampleConfig("trapezoidal", true));
}
