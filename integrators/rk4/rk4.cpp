// Classic fourth-order Runge-Kutta with the control linearly interpolated
// between u0 and u1 (the two middle stages see (u0 + u1) / 2):
//   d = x1 - x0 - h/6 (k1 + 2 k2 + 2 k3 + k4).
// Exact sparse Jacobian by the chain rule and exact Hessian by the second-order
// adjoint (see ../common/stage_integrator.hpp).
#include <memory>

#include "../common/example_config.hpp"
#include "../common/stage_integrator.hpp"
#include "ocelot/plugin.hpp"

namespace {
ocelot::integrators::StageScheme rk4Scheme() {
  ocelot::integrators::StageScheme s;
  s.name = "rk4";
  s.c = {0.0, 0.5, 0.5, 1.0};
  s.from_x1 = {false, false, false, false};
  s.a = {{}, {0.5}, {0.0, 0.5}, {0.0, 0.0, 1.0}};
  s.b = {1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0};
  return s;
}
}  // namespace

OCELOT_PLUGIN(registrar) {
  registrar.addIntegrator(
      "rk4",
      "Classic explicit Runge-Kutta, fourth order, control linear between u0 and u1, exact "
      "sparse Hessian",
      ocelot::Schema{},
      [](const ocelot::BuildContext&, const ocelot::Params&) {
        return std::make_shared<ocelot::integrators::StageIntegrator>(rk4Scheme());
      },
      ocelot::integrators::exampleConfig("rk4", true));
}
