// Helpers shared by the contact_points and centroidal_momentum plugins.
#include <utility>

#include "contacts.hpp"
#include "ocelot/error.hpp"
#include "ocelot/robot/model.hpp"
#include "ocelot/walking/variables.hpp"

namespace ocelot::walking::contacts {

std::vector<PointRef> contactPoints(const RobotResource& robot) {
  std::vector<PointRef> out;
  for (const Foot& foot : robot.feet)
    for (int i = 0; i < static_cast<int>(foot.points.size()); ++i) {
      PointRef r;
      r.foot = foot.name;
      r.index = i;
      r.label = foot.name + "_" + std::to_string(i);
      r.force = pointForce(foot.name, i);
      r.position = pointPosition(foot.name, i);
      r.force_control = pointForceControl(foot.name, i);
      r.velocity_control = pointVelocityControl(foot.name, i);
      out.push_back(std::move(r));
    }
  return out;
}

std::shared_ptr<const RobotResource> robotOf(const BuildContext& ctx) {
  if (!ctx.resources)
    throw ConfigError("plugin '" + ctx.instance_name + "': no resources (a robot is needed)");
  auto robot = ctx.resources->get<RobotResource>("robot", ctx.instance_name);
  if (!robot->model)
    throw ConfigError("plugin '" + ctx.instance_name + "': the robot resource has no model");
  if (robot->numPoints() == 0)
    throw ConfigError("plugin '" + ctx.instance_name +
                      "': the robot resource has no contact points (no feet, or feet without "
                      "points)");
  return robot;
}

InitialKinematics initialKinematics(const RobotResource& robot, const std::string& requester) {
  const robot::Model& model = *robot.model;
  InitialKinematics out;
  try {
    robot::Data data(model);
    robot::computeKinematics(model, data, robot.initial_q);
    for (const Foot& foot : robot.feet) {
      const robot::FrameIndex frame =
          foot.frame_index >= 0 ? foot.frame_index : model.frameIndex(foot.frame);
      for (const Eigen::Vector3d& point : foot.points)
        out.points.push_back(robot::framePosition(model, data, frame, point));
    }
    robot::computeCentroidal(model, data);
    out.com = robot::centerOfMass(model, data);
  } catch (const robot::ModelError& e) {
    throw ConfigError("plugin '" + requester +
                      "': cannot evaluate the robot's initial configuration: " + e.what());
  }
  return out;
}

namespace {

class Prewarmed final : public KnotFunction {
 public:
  Prewarmed(KnotFunctionPtr f, std::vector<double> z0) : f_(std::move(f)), z0_(std::move(z0)) {}
  std::string name() const override { return f_->name(); }
  std::vector<FunctionInput> inputs() const override { return f_->inputs(); }
  int outputSize() const override { return f_->outputSize(); }
  std::string outputName(int row) const override { return f_->outputName(row); }
  const Sparsity& jacobianSparsity() const override { return f_->jacobianSparsity(); }
  const Sparsity& hessianSparsity() const override { return f_->hessianSparsity(); }
  std::unique_ptr<FunctionData> createData() const override {
    auto data = f_->createData();
    const int m = f_->outputSize();
    std::vector<double> out(m), w(m, 1.0), jac(f_->jacobianSparsity().nnz()),
        hes(f_->hessianSparsity().nnz());
    KnotContext ctx;
    f_->evaluate(z0_.data(), ctx, data.get(), out.data());
    f_->jacobian(z0_.data(), ctx, data.get(), jac.data());
    f_->hessian(z0_.data(), ctx, data.get(), w.data(), hes.data());
    return data;
  }
  void evaluate(const double* z, const KnotContext& ctx, FunctionData* data,
                double* out) const override {
    f_->evaluate(z, ctx, data, out);
  }
  void jacobian(const double* z, const KnotContext& ctx, FunctionData* data,
                double* values) const override {
    f_->jacobian(z, ctx, data, values);
  }
  void hessian(const double* z, const KnotContext& ctx, FunctionData* data, const double* weights,
               double* values) const override {
    f_->hessian(z, ctx, data, weights, values);
  }

 private:
  KnotFunctionPtr f_;
  std::vector<double> z0_;
};

}  // namespace

KnotFunctionPtr prewarmed(KnotFunctionPtr f, std::vector<double> z0) {
  return std::make_shared<Prewarmed>(std::move(f), std::move(z0));
}

}  // namespace ocelot::walking::contacts
