// Tasks on frame rotations of the robot model (kinematics derivatives from the
// robot library, the small rotation algebra by AD): frame_orientation (paper
// Sec. III-C) and foot_yaw (reference settings).
#include <array>
#include <cmath>
#include <memory>

#include "ocelot/error.hpp"
#include "ocelot/walking/variables.hpp"
#include "rotation_math.hpp"
#include "task_component.hpp"
#include "task_functions.hpp"
#include "tasks.hpp"

namespace ocelot::walking::tasks {
namespace {

// ---- frame_orientation --------------------------------------------------------------

class FrameOrientation final : public TaskComponent {
 public:
  FrameOrientation(const BuildContext& ctx, const Params& p)
      : TaskComponent(ctx, p, 90.0 * kReferenceToOurWeight) {
    frame_ = frameIndex(p, "frame", model(), p.getString("frame"));
    requireStandingConfiguration();
    const std::vector<double> standing = standingRotations(*robot_, {frame_});
    if (p.has("rpy")) {
      const Eigen::Vector3d rpy = vector3(p, "rpy");
      const Eigen::Matrix3d R = rotationFromRpy(rpy[0], rpy[1], rpy[2]);
      std::copy(R.data(), R.data() + 9, desired_.begin());
    } else {
      std::copy(standing.begin(), standing.end(), desired_.begin());
    }
    sample_ = standing;
  }

  void bind(const VariableLayout& layout) override {
    for (const FunctionInput& in : configurationInputs(model()))
      input(layout, in.variable, in.size);
    const std::array<double, 9> Rs = desired_;
    function_ = makeFrameRotationCost<1>(
        "frame_orientation", robot_->model, {frame_},
        [Rs](const auto* R) { return quaternionError(R, Rs.data()); }, sample_);
  }

  const std::array<double, 9>& desired() const { return desired_; }

 private:
  robot::FrameIndex frame_ = -1;
  std::array<double, 9> desired_{};
  std::vector<double> sample_;
};

// ---- foot_yaw -----------------------------------------------------------------------

// 1/2 sum_feet (d_perp . x_sole)^2, d_perp = (-sin yaw, cos yaw, 0): the component of
// each sole's x axis across the desired heading. Zero when every sole points along
// the heading (or exactly against it: a stationary point a warm-started plan does not
// reach, since it lies behind the maximum at 90 degrees).
class FootYaw final : public TaskComponent {
 public:
  FootYaw(const BuildContext& ctx, const Params& p)
      : TaskComponent(ctx, p, 1000.0 * kReferenceToOurWeight) {
    if (robot_->feet.empty() || robot_->feet.size() > 2)
      throw ConfigError("plugin '" + instance_ +
                        "' supports robots with 1 or 2 feet, this one has " +
                        std::to_string(robot_->feet.size()));
    for (const Foot& f : robot_->feet) frames_.push_back(f.frame_index);
    requireStandingConfiguration();
    yaw_ = std::make_shared<double>(p.getDouble("yaw"));
    if (!std::isfinite(*yaw_)) p.fail("yaw", "expected a finite angle");
  }

  void bind(const VariableLayout& layout) override {
    for (const FunctionInput& in : configurationInputs(model()))
      input(layout, in.variable, in.size);
    const std::vector<double> sample = standingRotations(*robot_, frames_);
    std::shared_ptr<const double> yaw = yaw_;
    auto c = [yaw](const auto* R, int feet) {
      const double s = std::sin(*yaw), co = std::cos(*yaw);
      auto e = -s * R[0] + co * R[1];
      auto out = 0.5 * e * e;
      for (int f = 1; f < feet; ++f) {
        auto ef = -s * R[9 * f] + co * R[9 * f + 1];
        out = out + 0.5 * ef * ef;
      }
      return out;
    };
    if (frames_.size() == 1)
      function_ = makeFrameRotationCost<1>(
          "foot_yaw", robot_->model, frames_, [c](const auto* R) { return c(R, 1); }, sample);
    else
      function_ = makeFrameRotationCost<2>(
          "foot_yaw", robot_->model, frames_, [c](const auto* R) { return c(R, 2); }, sample);
  }

  std::vector<std::string> runtimeParameterNames() const override { return {"yaw"}; }
  std::vector<double> runtimeParameter(const std::string& name) const override {
    if (name != "yaw") return ProblemComponent::runtimeParameter(name);
    return {*yaw_};
  }
  void setRuntimeParameter(const std::string& name, const std::vector<double>& value) override {
    if (name != "yaw") return ProblemComponent::setRuntimeParameter(name, value);
    checkRuntimeValue(instance_, name, value, 1);
    *yaw_ = value[0];
  }

 private:
  std::vector<robot::FrameIndex> frames_;
  std::shared_ptr<double> yaw_;
};

}  // namespace

void registerRotationTasks(PluginRegistrar& r) {
  const ExampleVariables config = exampleConfigurationVariables();
  const std::string body = "variables:\n" + config.variables + "dynamics:\n" + config.dynamics;
  r.addComponent(
      PluginKind::Cost, "frame_orientation",
      "Orientation of a frame at a reference, 1/2 |quat(R*^T R) - 1|^2 (paper III-C); default "
      "weight 900 (reference 90 x 10, our quadrature weights knots by dt)",
      Schema()
          .withDefault("frame", ParamType::String, "neck_2",
                       "the robot frame (URDF link) to orient")
          .optional("rpy", ParamType::DoubleList,
                    "desired orientation R* as roll, pitch, yaw [rad] in the world, R* = Rz(yaw) "
                    "Ry(pitch) Rx(roll) (URDF convention); default: the frame's orientation in "
                    "the robot's standing configuration")
          .size(3),
      factory<FrameOrientation>(),
      exampleConfig(body +
                    "costs:\n  - {plugin: frame_orientation}\n"
                    "  - {plugin: frame_orientation, name: head_level, frame: head, rpy: [0.0, "
                    "0.1, 0.05]}\n"));
  r.addComponent(
      PluginKind::Cost, "foot_yaw",
      "Keeps every sole's x axis along a heading, 1/2 sum (d_perp . x_sole)^2 (reference "
      "settings, not in the paper); default weight 10000 (reference 1000 x 10, our quadrature "
      "weights knots by dt)",
      Schema().withDefault("yaw", ParamType::Double, "0",
                           "desired heading of the feet [rad] about world z (0: world x). "
                           "Runtime parameter 'yaw' (1 value)"),
      factory<FootYaw>(),
      exampleConfig(body + "costs:\n  - {plugin: foot_yaw}\n"
                           "  - {plugin: foot_yaw, name: turned, yaw: 0.3}\n"));
}

}  // namespace ocelot::walking::tasks
