// Registration of the walking_contacts plugins: walking surfaces, the contact
// parametrization and the centroidal dynamics. See README.md.
#include "ocelot/plugin.hpp"

#include <memory>
#include <string>

#include "contacts.hpp"
#include "surfaces.hpp"

namespace {

using namespace ocelot;
using namespace ocelot::walking::contacts;

// The bundled lynx humanoid with bent legs (robots/lynx/README.md); only the leg
// pitch joints are controlled, which is all the contact plugins need.
const char* kLynx = R"(robot:
  plugin: urdf_robot
  urdf: $DATA/robots/lynx/model.urdf
  joints: [l_hip_pitch, l_knee, l_ankle_pitch, r_hip_pitch, r_knee, r_ankle_pitch]
  angle_unit: rad
  initial_posture: {l_hip_pitch: 0.3, l_knee: -0.6, l_ankle_pitch: 0.3,
                    r_hip_pitch: 0.3, r_knee: -0.6, r_ankle_pitch: 0.3}
  feet:
    left: {frame: l_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}
    right: {frame: r_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}
  guess_translation: [0.02, 0, 0]
)";

// A complete example problem: horizon and robot, the given sections, then
// integrator, transcription and solver.
std::string example(const std::string& sections) {
  return std::string("horizon: {intervals: 2, dt: 0.1}\n") + kLynx + sections +
         "integrator: {plugin: trapezoidal}\n"
         "transcription: {plugin: multiple_shooting}\n"
         "solver: {plugin: ipopt}\n";
}

const char* kContactPointsExample =
    "dynamics: [{plugin: contact_points}]\n"
    "costs: [{plugin: quadratic, variable: left_0_up}]\n";

const char* kCentroidalExample =
    "dynamics: [{plugin: contact_points}, {plugin: centroidal_momentum}]\n"
    "costs: [{plugin: quadratic, variable: momentum}]\n";

const char* kFlatGroundExample =
    "resources: [{plugin: flat_ground, name: surface, height: -0.01}]\n"
    "dynamics: [{plugin: contact_points}]\n";

// The slope rises along +x through z = -0.005 at the origin, so that the rear
// corners of the feet (x = -0.08) are above it.
const char* kSlopeExample =
    "resources: [{plugin: slope, name: ramp, angle: 0.05, direction: 0.0, height: -0.005}]\n"
    "dynamics: [{plugin: contact_points, surface: ramp}]\n";

// A 3 cm step 20 cm ahead of the feet.
const char* kSmoothStepExample =
    "resources: [{plugin: smooth_step, name: surface, height: 0.03, position: 0.2, width: 0.02}]\n"
    "dynamics: [{plugin: contact_points}]\n";

constexpr double kPi = 3.141592653589793;

Schema contactPointsSchema() {
  return Schema()
      .withDefault("surface", ParamType::String, "surface",
                   "name of the walking-surface resource (a `resources:` entry) the points walk "
                   "on. If no resource has this name and it is the default 'surface', flat "
                   "ground at z = 0 is used, unless the config defines other walking surfaces "
                   "(then it is an error naming them); any other name must exist")
      .withDefault("friction", ParamType::Double, "0.3",
                   "static friction coefficient mu of the cone |t^T f| <= mu n^T f")
      .positive()
      .withDefault("k_h", ParamType::Double, "300",
                   "scaling of the contact activation delta = sech(k_h h(p)) [1/m]")
      .positive()
      .withDefault("k_t", ParamType::Double, "10",
                   "scaling of the planar velocity gate tanh(k_t h(p)) of p' = tau(p) u_p [1/m]")
      .positive()
      .withDefault("planar_gate_floor", ParamType::Double, "0",
                   "eps added to the planar velocity gate, tanh(k_t h(p)) + eps: a point in "
                   "contact may slide at up to eps M_V. 0 is the paper's model; a small eps "
                   "(1e-3) keeps the planar rows of a flat foot's points linearly independent "
                   "in stance, which bounds their multipliers in warm-started solves")
      .range(0.0, 1.0)
      .withDefault("planar_velocity", ParamType::String, "gated_control",
                   "how the gate g = tanh(k_t h) + eps acts on a point's planar velocity. "
                   "gated_control (the paper): p' = R diag(g, g, 1) u_p with u_p bounded by M_V. "
                   "bounded_velocity: p' = R u_p (u_p is the velocity in plane coordinates) and "
                   "the rows -g M_V <= u_p,t <= g M_V per tangent t. Both allow the same "
                   "velocities; bounded_velocity's defects stay linearly independent for a flat "
                   "foot in stance, where its bound rows are inactive (needs eps > 0). Tasks on "
                   "u_p then act on the velocity itself")
      .choices({"gated_control", "bounded_velocity"})
      .withDefault("initial_forces", ParamType::String, "equal_share",
                   "the contact forces of the initial state: equal_share (the weight shared "
                   "equally, along each point's normal; the robot is at rest only if its CoM is "
                   "above the points' centroid on level ground) or at_rest (the least change from "
                   "an equal vertical share that carries the weight with no moment about the CoM, "
                   "inside the friction cones; an error names the point when the robot cannot "
                   "stand). at_rest makes the initial guess a feasible standing plan, as "
                   "mpc: first_plan_fallback: rest needs")
      .choices({"equal_share", "at_rest"})
      .withDefault("K_f", ParamType::Double, "200",
                   "dissipation rate of the normal force away from the surface, u_n = -K_f f_n "
                   "[1/s]")
      .positive()
      .withDefault("M_f", ParamType::DoubleList, "[100, 100, 100]",
                   "bounds -M_f <= u_f <= M_f of the force rate, world x, y, z [N/s]; the z "
                   "entry is also the bound delta M_f,z of the normal rate u_n in contact (eq. 7)")
      .positive()
      .size(3)
      .withDefault("M_V", ParamType::DoubleList, "[2, 2, 5]",
                   "bounds -M_V <= u_p <= M_V of the velocity control in plane coordinates "
                   "(t1, t2, n) [m/s]")
      .positive()
      .size(3);
}

}  // namespace

OCELOT_PLUGIN(registrar) {
  registrar.addComponent(
      PluginKind::Dynamics, "contact_points",
      "Contact parametrization: per contact point force/position states, force-rate and "
      "velocity controls, the sech/tanh contact constraints, friction cone and h(p) >= 0",
      contactPointsSchema(), makeContactPoints, example(kContactPointsExample));
  registrar.addComponent(
      PluginKind::Dynamics, "centroidal_momentum",
      "Centroidal dynamics h' = m g + sum [f; (p - com) x f], com' = h_lin / m; states "
      "momentum and com",
      Schema(), makeCentroidalMomentum, example(kCentroidalExample));

  registrar.addResource(
      PluginKind::Resource, "flat_ground", "Horizontal walking surface z = height",
      Schema()
          .withDefault("height", ParamType::Double, "0", "height of the ground [m]")
          .range(-100, 100),
      [](const BuildContext&, const Params& p) -> std::shared_ptr<Resource> {
        return std::make_shared<PlaneSurface>(p.getDouble("height"), 0.0, 0.0);
      },
      example(kFlatGroundExample));
  registrar.addResource(
      PluginKind::Resource, "slope",
      "Inclined plane; h(p) is the perpendicular distance, R_plane constant",
      Schema()
          .withDefault("angle", ParamType::Double, "0.1",
                       "inclination of the plane from the horizontal [rad] (negative: descends "
                       "along `direction`)")
          .range(-1.2, 1.2)
          .withDefault("direction", ParamType::Double, "0",
                       "horizontal heading along which the plane rises, measured from world x "
                       "about z [rad]")
          .range(-kPi, kPi)
          .withDefault("height", ParamType::Double, "0",
                       "height of the plane above the world origin (its z at x = y = 0) [m]")
          .range(-100, 100),
      [](const BuildContext&, const Params& p) -> std::shared_ptr<Resource> {
        return std::make_shared<PlaneSurface>(p.getDouble("height"), p.getDouble("angle"),
                                              p.getDouble("direction"));
      },
      example(kSlopeExample));
  registrar.addResource(
      PluginKind::Resource, "smooth_step",
      "Smooth step z = base + H/2 (1 + tanh((x - x0)/w)); h(p) measured along world z",
      Schema()
          .withDefault("height", ParamType::Double, "0.05",
                       "step height H (negative: a step down) [m]")
          .range(-1, 1)
          .withDefault("position", ParamType::Double, "0.3",
                       "x0, world x of the middle of the riser [m]")
          .range(-100, 100)
          .withDefault("width", ParamType::Double, "0.02",
                       "w, length scale of the riser: it rises over about x0 +- 2 w [m]")
          .positive()
          .withDefault("base_height", ParamType::Double, "0",
                       "height of the ground before the step (x << x0) [m]")
          .range(-100, 100),
      [](const BuildContext&, const Params& p) -> std::shared_ptr<Resource> {
        return std::make_shared<SmoothStepSurface>(p.getDouble("base_height"),
                                                   p.getDouble("height"), p.getDouble("position"),
                                                   p.getDouble("width"));
      },
      example(kSmoothStepExample));
}
