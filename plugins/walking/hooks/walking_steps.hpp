#pragma once
// The walking_steps hook: a step state machine for the receding-horizon walk.
// After each MPC iteration it feeds the executed knots to a StepDetector
// (ocelot/walking/metrics.hpp) and publishes the steps so far as `steps` in
// summary.json. It moves the contact_centroid task's runtime parameter
// `reference` forward when a step is completed: at every executed touch-down
// (advance_on: touchdown), or when the plan's centroid has reached the
// reference a fraction of the horizon ahead (advance_on: planned_centroid, the
// rule of the authors' implementation: the next step is planned while the
// current one is still in the air).
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/mpc.hpp"
#include "ocelot/params.hpp"
#include "ocelot/plugin.hpp"
#include "ocelot/walking/metrics.hpp"
#include "ocelot/walking/resources.hpp"

namespace ocelot::walking::hooks {

class WalkingStepsHook final : public MpcHook {
 public:
  WalkingStepsHook(const BuildContext& ctx, const Params& params);

  // Checks the centroid task and the contact-point variables (ConfigError naming
  // the parameter) and publishes an empty `steps`.
  void onStart(MpcContext& ctx) override;
  void onIteration(MpcContext& ctx, const MpcIterationRecord& record) override;
  std::string progress() const override;

  const std::vector<Step>& steps() const { return detector_->steps(); }

 private:
  void resolve(MpcContext& ctx);
  // Starts a move of the reference by `advance`; rampReference carries it out.
  void moveReference();
  // Moves the reference by its share of the pending move for the time since the last
  // call (all of it without advance_time).
  void rampReference(MpcContext& ctx);
  // Planar distance of the plan's contact-point centroid at the checked knot
  // from the reference (checked only when no move is pending).
  double plannedCentroidError(MpcContext& ctx);

  std::string instance_;
  Params params_;
  std::shared_ptr<const RobotResource> robot_;
  std::shared_ptr<const WalkingSurface> surface_;  // null: flat ground z = 0
  std::string centroid_task_;
  double advance_ = 0.1;
  bool advance_on_plan_ = false;
  double plan_tolerance_ = 0.005;
  double plan_fraction_ = 0.3;
  int reference_moves_ = 0;
  double advance_time_ = 0.0;
  double pending_ = 0.0;  // of the current move, still to go along direction_ [m]
  double ramp_time_ = 0.0;
  Eigen::Vector3d direction_ = Eigen::Vector3d::UnitX();  // unit
  std::unique_ptr<StepDetector> detector_;

  bool resolved_ = false;
  // Per foot, per point: knot-vector offsets of the position and force (3 each).
  std::vector<std::vector<std::pair<int, int>>> offsets_;
  std::vector<double> z_;
  std::vector<FootSample> samples_;
  bool fed_any_ = false;
  double last_time_ = 0.0;
};

// Factory, schema and example config of the plugin.
std::shared_ptr<MpcHook> makeWalkingSteps(const BuildContext& ctx, const Params& params);
Schema walkingStepsSchema();
std::string walkingStepsExample();

}  // namespace ocelot::walking::hooks
