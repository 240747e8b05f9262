// Explicit Euler with a zero-order hold on the control:
//   d = x1 - x0 - h f(x0, u0, p, t0).
#include <memory>

#include "../common/example_config.hpp"
#include "../common/stage_integrator.hpp"
#include "ocelot/plugin.hpp"

namespace {
ocelot::integrators::StageScheme eulerScheme() {
  ocelot::integrators::StageScheme s;
  s.name = "euler";
  s.c = {0.0};
  s.from_x1 = {false};
  s.b = {1.0};
  return s;
}
}  // namespace

OCELOT_PLUGIN(registrar) {
  registrar.addIntegrator(
      "euler", "Explicit Euler, first order, control held at u0 over the interval",
      ocelot::Schema{},
      [](const ocelot::BuildContext&, const ocelot::Params&) {
        return std::make_shared<ocelot::integrators::StageIntegrator>(eulerScheme());
      },
      ocelot::integrators::exampleConfig("euler", true));
}
