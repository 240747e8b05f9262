// Registration of the walking_hooks plugins: the walking_steps receding-horizon
// hook. See docs/walking.md.
#include "ocelot/plugin.hpp"

#include "walking_steps.hpp"

namespace ocelot::walking::hooks {

Schema walkingStepsSchema() {
  return Schema()
      .withDefault("advance", ParamType::Double, "0.1",
                   "distance the centroid task's 'reference' moves along `direction` each time "
                   "a step is completed (see advance_on) [m]")
      .nonNegative()
      .withDefault("advance_on", ParamType::String, "touchdown",
                   "when a step counts as completed for moving the reference: touchdown (an "
                   "executed touch-down, as detected for `steps`) or planned_centroid (the "
                   "plan's contact-point centroid, planned_centroid_fraction of the horizon "
                   "ahead, is within planned_centroid_tolerance of the reference; the rule of "
                   "the paper's implementation, which plans the next step while the current "
                   "one is in the air)")
      .choices({"touchdown", "planned_centroid"})
      .withDefault("planned_centroid_tolerance", ParamType::Double, "0.005",
                   "advance_on: planned_centroid: the planar distance of the planned centroid "
                   "from the reference below which the reference moves [m]")
      .positive()
      .withDefault("advance_time", ParamType::Double, "0",
                   "time over which the reference makes each move, at a constant rate per "
                   "MPC iteration [s]; 0 moves it at once. A new move is only considered "
                   "once the previous one is complete")
      .nonNegative()
      .withDefault("planned_centroid_fraction", ParamType::Double, "0.3",
                   "advance_on: planned_centroid: the knot checked, as a fraction of the "
                   "horizon (0: its first knot, 1: its last)")
      .range(0, 1)
      .withDefault("direction", ParamType::DoubleList, "[1, 0, 0]",
                   "forward direction (world; normalised): the reference moves along it and "
                   "each step's advance_m is measured along it")
      .size(3)
      .withDefault("centroid_task", ParamType::String, "centroid",
                   "instance name of the contact_centroid cost whose runtime parameter "
                   "'reference' is moved (an error at the start of the run when there is no "
                   "such instance or it has no 'reference')")
      .withDefault("contact_height", ParamType::Double, "0.001",
                   "a foot is down (on the surface) when all its points are lower than this "
                   "above the surface [m]")
      .positive()
      .withDefault("lift_height", ParamType::Double, "0.01",
                   "a foot is lifted when all its points are at least this high above the "
                   "surface [m] (and carry little force, see force_fraction); must be >= "
                   "contact_height")
      .positive()
      .withDefault("force_fraction", ParamType::Double, "0.01",
                   "a lifted foot's points each carry a normal force below this fraction of "
                   "the robot's weight m g")
      .positive()
      .range(0, 1)
      .withDefault("surface", ParamType::String, "surface",
                   "name of the walking-surface resource heights and normals are measured "
                   "from; the same rule as contact_points: flat ground at z = 0 when the "
                   "default name is not a resource and no walking surface is configured");
}

std::string walkingStepsExample() {
  // The bundled lynx humanoid with bent legs, its contact points and the centroid
  // task the hook moves.
  return R"(horizon: {intervals: 2, dt: 0.1}
robot:
  plugin: urdf_robot
  urdf: $DATA/robots/lynx/model.urdf
  joints: [l_hip_pitch, l_knee, l_ankle_pitch, r_hip_pitch, r_knee, r_ankle_pitch]
  angle_unit: rad
  initial_posture: {l_hip_pitch: 0.3, l_knee: -0.6, l_ankle_pitch: 0.3,
                    r_hip_pitch: 0.3, r_knee: -0.6, r_ankle_pitch: 0.3}
  feet:
    left: {frame: l_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}
    right: {frame: r_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}
dynamics: [{plugin: contact_points}]
costs: [{plugin: contact_centroid, name: centroid}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
mpc: {duration: 0.2}
hooks: [{plugin: walking_steps, advance: 0.1}]
)";
}

}  // namespace ocelot::walking::hooks

OCELOT_PLUGIN(registrar) {
  using namespace ocelot::walking::hooks;
  registrar.addHook("walking_steps",
                    "Step state machine for the receding-horizon walk: detects steps in the "
                    "executed knots, moves the centroid reference forward each time a step is "
                    "completed (executed touch-down or planned centroid reached), publishes "
                    "'steps' into summary.json",
                    walkingStepsSchema(), makeWalkingSteps, walkingStepsExample());
}
