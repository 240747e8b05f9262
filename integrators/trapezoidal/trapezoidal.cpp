// Implicit trapezoidal rule, the paper's discretisation:
//   d = x1 - x0 - h/2 (f(x0, u0, p, t0) + f(x1, u1, p, t1)).
#include <memory>

#include "../common/example_config.hpp"
#include "../common/stage_integrator.hpp"
#include "ocelot/plugin.hpp"

OCELOT_PLUGIN(registrar) {
  registrar.addIntegrator(
      "trapezoidal",
      "Implicit trapezoidal rule, second order, the defect of both knots' dynamics (the paper's)",
      ocelot::Schema{},
      [](const ocelot::BuildContext&, const ocelot::Params&) {
        return std::make_shared<ocelot::integrators::StageIntegrator>(
            ocelot::integrators::thetaScheme("trapezoidal", 0.5));
      },
      ocelot::integrators::exampleConfig("trapezoidal", true));
}
