// The theta method, the implicit trapezoidal rule's one-parameter family:
//   d = x1 - x0 - h ((1 - theta) f(x0, u0, p, t0) + theta f(x1, u1, p, t1)).
// theta = 1/2 is the trapezoidal rule (second order); theta = 1 is backward
// Euler (first order). For x' = -k x the step multiplies x by
// (1 - (1 - theta) k h) / (1 + theta k h): a stiff decay alternates in sign while
// (1 - theta) k h > 1, and at theta = 1 it is monotone for every k h (L-stable).
#include <memory>

#include "../common/example_config.hpp"
#include "../common/stage_integrator.hpp"
#include "ocelot/plugin.hpp"

OCELOT_PLUGIN(registrar) {
  registrar.addIntegrator(
      "theta",
      "Theta method: the defect of (1 - theta) f at the first knot plus theta f at the second; "
      "1/2 is the trapezoidal rule, 1 backward Euler (L-stable: stiff decays stay monotone)",
      ocelot::Schema()
          .withDefault("theta", ocelot::ParamType::Double, "0.5",
                       "weight of the second knot's dynamics, 1/2 (trapezoidal, "
                       "second order) to 1 (backward Euler, first order)")
          .range(0.5, 1.0),
      [](const ocelot::BuildContext&, const ocelot::Params& p) {
        return std::make_shared<ocelot::integrators::StageIntegrator>(
            ocelot::integrators::thetaScheme("theta", p.getDouble("theta")));
      },
      ocelot::integrators::exampleConfig("theta", true));
}
