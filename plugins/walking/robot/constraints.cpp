// The robot-side constraints of the walking problem (paper Sec. II-D..F, IV):
// CoM and angular-momentum consistency, contact-point kinematics, the unit
// quaternion, the feet lateral distance and the CoM height bound. Derivatives
// are exact: chain rule over the robot library's analytic Jacobians and
// weighted Hessians, scattered into patterns declared from its *Dependencies().
#include <cmath>
#include <functional>
#include <memory>
#include <utility>

#include "knot_function.hpp"
#include "ocelot/error.hpp"
#include "ocelot/walking/variables.hpp"
#include "quaternion.hpp"
#include "walking_robot.hpp"

namespace ocelot::walking {
namespace {

using Eigen::Map;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

// ---- com - CoM(p_B, rho, s) = 0 ------------------------------------------------------
// z = [com (3), q = (p_B, rho, s) (nq)].
class ComConsistency final : public BlockFunction {
 public:
  explicit ComConsistency(std::shared_ptr<const robot::Model> model)
      : BlockFunction(
            "com_consistency",
            {{kCom, 3}, {kBasePosition, 3}, {kBaseQuaternion, 4}, {kJoints, model->numJoints()}},
            xyzNames("com ")),
        model_(std::move(model)) {
    const int nq = model_->nq();
    const robot::Dependencies dep = robot::centerOfMassDependencies(*model_);
    for (int r = 0; r < 3; ++r) {
      addJacobian(r, r);
      addJacobian(r, mapColumns(dep.jacobian, 0, nq, 3));
    }
    addHessianLower(mapColumns(dep.hessian, 0, nq, 3));
    finalizePattern();
  }
  struct Data : BlockData {
    explicit Data(const std::shared_ptr<const robot::Model>& m)
        : BlockData(3, 3 + m->nq()),
          robot(m, RobotStages::Centroidal),
          Jc(3, m->nq()),
          Hc(m->nq(), m->nq()) {}
    RobotStages robot;
    MatrixXd Jc, Hc;
  };
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<Data>(model_);
  }
  void evaluate(const double* z, const KnotContext&, FunctionData* data,
                double* out) const override {
    auto& d = prepare(z, data);
    Map<Vector3d>{out} = Map<const Vector3d>(z) - robot::centerOfMass(*model_, d.robot.data());
  }

 protected:
  void fillJacobian(const double* z, const KnotContext&, BlockData& base) const override {
    auto& d = prepare(z, &base);
    robot::centerOfMassJacobian(*model_, d.robot.data(), d.Jc);
    d.J.leftCols<3>().setIdentity();
    d.J.rightCols(model_->nq()) = -d.Jc;
  }
  void fillHessian(const double* z, const KnotContext&, const double* w,
                   BlockData& base) const override {
    auto& d = prepare(z, &base);
    robot::centerOfMassHessian(*model_, d.robot.data(), Map<const Vector3d>(w), d.Hc);
    d.H.bottomRightCorner(model_->nq(), model_->nq()) = -d.Hc;
  }

 private:
  Data& prepare(const double* z, FunctionData* data) const {
    auto& d = static_cast<Data&>(*data);
    d.robot.q = Map<const VectorXd>(z + 3, model_->nq());
    d.robot.update();
    return d;
  }
  std::shared_ptr<const robot::Model> model_;
};

// ---- h_angular - [0 I] CMM(q) [v_B; 2 G(rho) u_rho; u_s] = 0 -------------------------
// z = [momentum (6), rho (4), s (n), u_rho (4), u_s (n)]. The angular momentum about
// the CoM does not depend on p_B nor on the base linear velocity v_B (the CMM columns
// of v_B are [m I; 0]), so neither is an input; the robot library is evaluated with
// p_B = 0 and v_B = 0, which gives the same value and derivatives exactly.
class MomentumConsistency final : public BlockFunction {
 public:
  explicit MomentumConsistency(std::shared_ptr<const robot::Model> model)
      : BlockFunction("momentum_consistency",
                      {{kMomentum, 6},
                       {kBaseQuaternion, 4},
                       {kJoints, model->numJoints()},
                       {kBaseQuaternionRate, 4},
                       {kJointVelocities, model->numJoints()}},
                      xyzNames("angular momentum ")),
        model_(std::move(model)),
        n_(model_->numJoints()) {
    const int nq = model_->nq(), nv = model_->nv();
    const robot::Dependencies dep = robot::centroidalMomentumDependencies(*model_);
    // Local columns of rho, s, u_rho, u_s reached through the robot inputs [q, nu].
    auto local = [&](const std::vector<int>& cols) {
      std::vector<int> out = mapColumns(cols, 3, 7, kRho);
      for (int c : mapColumns(cols, 7, nq, kS)) out.push_back(c);
      if (!mapColumns(cols, nq + 3, nq + 6, 0).empty())  // omega = 2 G(rho) u_rho
        for (int c : range(kRho, 4)) out.push_back(c);
      return out;
    };
    auto localRates = [&](const std::vector<int>& cols) {
      std::vector<int> out;
      if (!mapColumns(cols, nq + 3, nq + 6, 0).empty())
        for (int c : range(uRho(), 4)) out.push_back(c);
      for (int c : mapColumns(cols, nq + 6, nq + nv, uS())) out.push_back(c);
      return out;
    };
    const std::vector<int> jq = local(dep.jacobian), ju = localRates(dep.jacobian);
    const std::vector<int> hq = local(dep.hessian), hu = localRates(dep.hessian);
    for (int r = 0; r < 3; ++r) {
      addJacobian(r, 3 + r);
      addJacobian(r, jq);
      addJacobian(r, ju);
    }
    // h is linear in nu: no (u, u) block.
    addHessianLower(hq);
    addHessianCross(hu, hq);
    finalizePattern();
  }
  struct Data : BlockData {
    explicit Data(const std::shared_ptr<const robot::Model>& m)
        : BlockData(3, 14 + 2 * m->numJoints()),
          robot(m, RobotStages::Momentum),
          h(6),
          Jh(6, m->nq() + m->nv()),
          Hh(m->nq() + m->nv(), m->nq() + m->nv()),
          cmm(6, m->nv()),
          lambda(VectorXd::Zero(6)) {}
    RobotStages robot;
    VectorXd h;
    MatrixXd Jh, Hh, cmm;
    VectorXd lambda;
  };
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<Data>(model_);
  }
  void evaluate(const double* z, const KnotContext&, FunctionData* data,
                double* out) const override {
    auto& d = prepare(z, data);
    robot::centroidalMomentum(*model_, d.robot.data(), d.h);
    Map<Vector3d>{out} = Map<const Vector3d>(z + 3) - d.h.tail<3>();
  }

 protected:
  void fillJacobian(const double* z, const KnotContext&, BlockData& base) const override {
    auto& d = prepare(z, &base);
    const int nq = model_->nq();
    robot::centroidalMomentumJacobian(*model_, d.robot.data(), d.Jh);
    const auto Ja = d.Jh.bottomRows<3>();
    const Eigen::Matrix3d Jw = Ja.middleCols<3>(nq + 3);  // d h_ang / d omega
    const quat::Vec4 rho = Map<const quat::Vec4>(z + kRho), u = Map<const quat::Vec4>(z + uRho());
    d.J.middleCols<3>(3).setIdentity();
    d.J.middleCols<4>(kRho) = -(Ja.middleCols<4>(3) + Jw * (2.0 * quat::rateMapJacobian(u)));
    d.J.middleCols(kS, n_) = -Ja.middleCols(7, n_);
    d.J.middleCols<4>(uRho()) = -Jw * (2.0 * quat::rateMap(rho));
    d.J.middleCols(uS(), n_) = -Ja.middleCols(nq + 6, n_);
  }
  void fillHessian(const double* z, const KnotContext&, const double* w,
                   BlockData& base) const override {
    auto& d = prepare(z, &base);
    const int nq = model_->nq(), n = n_;
    d.lambda.tail<3>() = Map<const Vector3d>(w);
    robot::centroidalMomentumMatrix(*model_, d.robot.data(), d.cmm);
    robot::centroidalMomentumHessian(*model_, d.robot.data(), d.lambda, d.Hh);
    const quat::Vec4 rho = Map<const quat::Vec4>(z + kRho), u = Map<const quat::Vec4>(z + uRho());
    const quat::Mat34 Twr = 2.0 * quat::rateMapJacobian(u);  // d omega / d rho
    const quat::Mat34 Twu = 2.0 * quat::rateMap(rho);        // d omega / d u_rho
    // d h_ang / d omega = the angular rows of the CMM's omega columns.
    const Vector3d g = d.cmm.bottomRows<3>().middleCols<3>(3).transpose() * d.lambda.tail<3>();
    // Robot blocks: rho (q 3..6), s (q 7..), omega (nu 3..5), sdot (nu 6..). Fixed-size
    // blocks and noalias() products into the destination: no temporaries on the heap.
    const int qr = 3, qs = 7, nr = nq + 3, ns = nq + 6;
    const auto& Hh = d.Hh;
    // Local Hessian of w^T h_ang(q(z), nu(z)), then negated: T^T Hh T + sum g d2 omega.
    d.H.block<4, 4>(kRho, kRho) =
        -(Hh.block<4, 4>(qr, qr) + Twr.transpose() * Hh.block<3, 4>(nr, qr) +
          Hh.block<4, 3>(qr, nr) * Twr);
    auto Hsr = d.H.block(kS, kRho, n, 4);
    Hsr = -Hh.block(qs, qr, n, 4);
    Hsr.noalias() -= Hh.block(qs, nr, n, 3) * Twr;
    d.H.block(kS, kS, n, n) = -Hh.block(qs, qs, n, n);
    d.H.block<4, 4>(uRho(), kRho) =
        -(Twu.transpose() * Hh.block<3, 4>(nr, qr) + 2.0 * quat::rateMapCross(g));
    const Eigen::Matrix<double, 4, 3> minusTwuT = -Twu.transpose();
    d.H.block(uRho(), kS, 4, n).noalias() = minusTwuT * Hh.block(nr, qs, 3, n);
    d.H.block(uS(), kRho, n, 4) = -Hh.block(ns, qr, n, 4);
    d.H.block(uS(), kS, n, n) = -Hh.block(ns, qs, n, n);
  }

 private:
  static constexpr int kRho = 6, kS = 10;
  int uRho() const { return kS + n_; }
  int uS() const { return kS + n_ + 4; }
  Data& prepare(const double* z, FunctionData* data) const {
    auto& d = static_cast<Data&>(*data);
    const quat::Vec4 rho = Map<const quat::Vec4>(z + kRho), u = Map<const quat::Vec4>(z + uRho());
    d.robot.q.segment<4>(3) = rho;
    d.robot.q.tail(n_) = Map<const VectorXd>(z + kS, n_);
    d.robot.nu.segment<3>(3) = 2.0 * quat::rateMap(rho) * u;
    d.robot.nu.tail(n_) = Map<const VectorXd>(z + uS(), n_);
    d.robot.update();
    return d;
  }
  std::shared_ptr<const robot::Model> model_;
  int n_;
};

// ---- p_i - (p_F + R_F point_i) = 0 for every contact point of one foot -----------------
// z = [p_0 .. p_{K-1} (3 each), q (nq)]. Since the point position is affine in the
// point, all K rows come from the frame origin's and the frame rotation's derivatives:
//   J_i = J_origin + sum_b point_ib J_R[column b],
//   sum_i w_i . H_i = H_origin(sum_i w_i) + H_R(mu),  mu[a + 3b] = sum_i w_ia point_ib.
class ContactKinematics final : public BlockFunction {
 public:
  ContactKinematics(std::shared_ptr<const robot::Model> model, const Foot& foot)
      : BlockFunction(foot.name + "_contact_kinematics", pointInputs(foot, model->numJoints()),
                      rowNames(foot)),
        model_(std::move(model)),
        foot_(foot),
        k_(static_cast<int>(foot.points.size())) {
    const int nq = model_->nq();
    const robot::Dependencies dep = robot::framePositionDependencies(*model_, foot_.frame_index);
    for (int r = 0; r < 3 * k_; ++r) {
      addJacobian(r, r);
      addJacobian(r, mapColumns(dep.jacobian, 0, nq, 3 * k_));
    }
    addHessianLower(mapColumns(dep.hessian, 0, nq, 3 * k_));
    finalizePattern();
  }
  struct Data : BlockData {
    Data(const std::shared_ptr<const robot::Model>& m, int k)
        : BlockData(3 * k, 3 * k + m->nq()),
          robot(m, RobotStages::Kinematics),
          Jo(3, m->nq()),
          JR(9, m->nq()),
          Ho(m->nq(), m->nq()),
          HR(m->nq(), m->nq()),
          lo(3),
          lR(9) {}
    RobotStages robot;
    MatrixXd Jo, JR, Ho, HR;
    VectorXd lo, lR;
  };
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<Data>(model_, k_);
  }
  void evaluate(const double* z, const KnotContext&, FunctionData* data,
                double* out) const override {
    auto& d = prepare(z, data);
    for (int i = 0; i < k_; ++i)
      Map<Vector3d>(out + 3 * i) =
          Map<const Vector3d>(z + 3 * i) -
          robot::framePosition(*model_, d.robot.data(), foot_.frame_index, foot_.points[i]);
  }

 protected:
  void fillJacobian(const double* z, const KnotContext&, BlockData& base) const override {
    auto& d = prepare(z, &base);
    const int nq = model_->nq();
    robot::framePositionJacobian(*model_, d.robot.data(), foot_.frame_index, Vector3d::Zero(),
                                 d.Jo);
    robot::frameRotationJacobian(*model_, d.robot.data(), foot_.frame_index, d.JR);
    d.J.leftCols(3 * k_).setIdentity();
    for (int i = 0; i < k_; ++i) {
      const Vector3d& pt = foot_.points[i];
      d.J.block(3 * i, 3 * k_, 3, nq) =
          -(d.Jo + pt.x() * d.JR.topRows<3>() + pt.y() * d.JR.middleRows<3>(3) +
            pt.z() * d.JR.bottomRows<3>());
    }
  }
  void fillHessian(const double* z, const KnotContext&, const double* w,
                   BlockData& base) const override {
    auto& d = prepare(z, &base);
    const int nq = model_->nq();
    d.lo.setZero();
    d.lR.setZero();
    for (int i = 0; i < k_; ++i) {
      const Vector3d wi = Map<const Vector3d>(w + 3 * i);
      d.lo += wi;
      for (int b = 0; b < 3; ++b) d.lR.segment<3>(3 * b) += foot_.points[i][b] * wi;
    }
    robot::framePositionHessian(*model_, d.robot.data(), foot_.frame_index, Vector3d::Zero(), d.lo,
                                d.Ho);
    robot::frameRotationHessian(*model_, d.robot.data(), foot_.frame_index, d.lR, d.HR);
    d.H.bottomRightCorner(nq, nq) = -(d.Ho + d.HR);
  }

 private:
  static std::vector<FunctionInput> pointInputs(const Foot& foot, int num_joints) {
    std::vector<FunctionInput> in;
    for (size_t i = 0; i < foot.points.size(); ++i)
      in.push_back({pointPosition(foot.name, static_cast<int>(i)), 3});
    in.push_back({kBasePosition, 3});
    in.push_back({kBaseQuaternion, 4});
    in.push_back({kJoints, num_joints});
    return in;
  }
  static std::vector<std::string> rowNames(const Foot& foot) {
    std::vector<std::string> names;
    for (size_t i = 0; i < foot.points.size(); ++i)
      for (const auto& s : xyzNames(pointPosition(foot.name, static_cast<int>(i)) + " "))
        names.push_back(s);
    return names;
  }
  Data& prepare(const double* z, FunctionData* data) const {
    auto& d = static_cast<Data&>(*data);
    d.robot.q = Map<const VectorXd>(z + 3 * k_, model_->nq());
    d.robot.update();
    return d;
  }
  std::shared_ptr<const robot::Model> model_;
  Foot foot_;
  int k_;
};

// ---- e_2^T (position of the left sole in the right sole frame) >= d_min ----------------
// z = s: the relative position depends on the joints only.
// One coordinate (axis 0: x, 1: y) of the left sole origin in the right sole frame.
class FeetRelativePosition final : public BlockFunction {
 public:
  FeetRelativePosition(std::shared_ptr<const robot::Model> model, const Foot& left,
                       const Foot& right, int axis, const std::string& name)
      : BlockFunction(
            name, {{kJoints, model->numJoints()}},
            {std::string(axis == 0 ? "x" : "y") + " of " + left.frame + " in " + right.frame}),
        model_(std::move(model)),
        left_(left.frame_index),
        right_(right.frame_index),
        axis_(axis) {
    const robot::Dependencies dep = robot::relativePositionDependencies(*model_, left_, right_);
    addJacobian(0, mapColumns(dep.jacobian, 7, model_->nq(), 0));
    addHessianLower(mapColumns(dep.hessian, 7, model_->nq(), 0));
    finalizePattern();
  }
  struct Data : BlockData {
    explicit Data(const std::shared_ptr<const robot::Model>& m)
        : BlockData(1, m->numJoints()),
          robot(m, RobotStages::Kinematics),
          Jr(3, m->nq()),
          Hr(m->nq(), m->nq()),
          lambda(VectorXd::Zero(3)) {}
    RobotStages robot;
    MatrixXd Jr, Hr;
    VectorXd lambda;
  };
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<Data>(model_);
  }
  void evaluate(const double* z, const KnotContext&, FunctionData* data,
                double* out) const override {
    auto& d = prepare(z, data);
    out[0] =
        robot::relativePosition(*model_, d.robot.data(), left_, Vector3d::Zero(), right_)[axis_];
  }

 protected:
  void fillJacobian(const double* z, const KnotContext&, BlockData& base) const override {
    auto& d = prepare(z, &base);
    robot::relativePositionJacobian(*model_, d.robot.data(), left_, Vector3d::Zero(), right_, d.Jr);
    d.J.row(0) = d.Jr.row(axis_).tail(model_->numJoints());
  }
  void fillHessian(const double* z, const KnotContext&, const double* w,
                   BlockData& base) const override {
    auto& d = prepare(z, &base);
    const int n = model_->numJoints();
    d.lambda.setZero();
    d.lambda[axis_] = w[0];
    robot::relativePositionHessian(*model_, d.robot.data(), left_, Vector3d::Zero(), right_,
                                   d.lambda, d.Hr);
    d.H = d.Hr.bottomRightCorner(n, n);
  }

 private:
  Data& prepare(const double* z, FunctionData* data) const {
    auto& d = static_cast<Data&>(*data);
    d.robot.q.tail(model_->numJoints()) = Map<const VectorXd>(z, model_->numJoints());
    d.robot.update();
    return d;
  }
  std::shared_ptr<const robot::Model> model_;
  robot::FrameIndex left_, right_;
  int axis_;
};

// ---- |rho|^2 - 1 = 0 ---------------------------------------------------------------------
class UnitQuaternion final : public BlockFunction {
 public:
  UnitQuaternion() : BlockFunction("unit_quaternion", {{kBaseQuaternion, 4}}, {"|base_q|^2 - 1"}) {
    addJacobian(0, range(0, 4));
    for (int i = 0; i < 4; ++i) addHessianCross({i}, {i});
    finalizePattern();
  }
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<BlockData>(1, 4);
  }
  void evaluate(const double* z, const KnotContext&, FunctionData*, double* out) const override {
    out[0] = Map<const quat::Vec4>(z).squaredNorm() - 1.0;
  }

 protected:
  void fillJacobian(const double* z, const KnotContext&, BlockData& d) const override {
    d.J.row(0) = 2.0 * Map<const quat::Vec4>(z).transpose();
  }
  void fillHessian(const double*, const KnotContext&, const double* w,
                   BlockData& d) const override {
    d.H.diagonal().setConstant(2.0 * w[0]);
  }
};

// ---- com_z >= lower -------------------------------------------------------------------------
class ComHeight final : public BlockFunction {
 public:
  ComHeight() : BlockFunction("com_height", {{kCom, 3}}, {"com z"}) {
    addJacobian(0, 2);
    finalizePattern();
  }
  std::unique_ptr<FunctionData> createData() const override {
    return std::make_unique<BlockData>(1, 3);
  }
  void evaluate(const double* z, const KnotContext&, FunctionData*, double* out) const override {
    out[0] = z[2];
  }

 protected:
  void fillJacobian(const double*, const KnotContext&, BlockData& d) const override {
    d.J(0, 2) = 1.0;
  }
  void fillHessian(const double*, const KnotContext&, const double*, BlockData&) const override {}
};

// A component whose constraint terms are fixed when it is built. Binding checks
// that every variable the terms read exists with the right size, so that a missing
// variable of another plugin is reported when the problem is built.
class ConstraintComponent final : public ProblemComponent {
 public:
  ConstraintComponent(std::string instance, std::vector<ConstraintTerm> terms)
      : instance_(std::move(instance)), terms_(std::move(terms)) {}
  void bind(const VariableLayout& layout) override {
    for (const ConstraintTerm& t : terms_)
      for (const FunctionInput& in : t.function->inputs()) {
        const VariableInfo& v = layout.get(in.variable, instance_);
        if (v.spec.size != in.size)
          throw ConfigError("plugin '" + instance_ + "': variable '" + in.variable + "' has size " +
                            std::to_string(v.spec.size) + ", expected " + std::to_string(in.size));
      }
  }
  std::vector<ConstraintTerm> constraints() const override { return terms_; }

 private:
  std::string instance_;
  std::vector<ConstraintTerm> terms_;
};

ConstraintTerm term(KnotFunctionPtr f, double lower, double upper) {
  ConstraintTerm t;
  t.lower.assign(f->outputSize(), lower);
  t.upper.assign(f->outputSize(), upper);
  t.function = std::move(f);
  return t;
}

std::shared_ptr<ProblemComponent> single(const BuildContext& ctx, KnotFunctionPtr f, double lower,
                                         double upper) {
  return std::make_shared<ConstraintComponent>(
      ctx.instance_name, std::vector<ConstraintTerm>{term(std::move(f), lower, upper)});
}

}  // namespace

void registerConstraints(PluginRegistrar& registrar) {
  registrar.addComponent(
      PluginKind::Constraint, "com_consistency",
      "com = CoM(base, base_q, joints): the CoM state equals the robot's kinematic CoM", Schema(),
      [](const BuildContext& ctx, const Params&) {
        return single(ctx, std::make_shared<ComConsistency>(robotResource(ctx)->model), 0.0, 0.0);
      },
      exampleConfig("constraints: [{plugin: com_consistency}]", {kCom}));
  registrar.addComponent(
      PluginKind::Constraint, "momentum_consistency",
      "Angular part of momentum = [0 I] CMM(q) [base_v; 2 G(base_q) base_qdot; joints_velocity]",
      Schema(),
      [](const BuildContext& ctx, const Params&) {
        return single(ctx, std::make_shared<MomentumConsistency>(robotResource(ctx)->model), 0.0,
                      0.0);
      },
      exampleConfig("constraints: [{plugin: momentum_consistency}]", {kMomentum}));
  registrar.addComponent(
      PluginKind::Constraint, "contact_kinematics",
      "Each contact point position equals its sole-frame point moved by the robot kinematics",
      Schema(),
      [](const BuildContext& ctx, const Params&) {
        auto robot = robotResource(ctx);
        std::vector<ConstraintTerm> terms;
        for (const Foot& foot : robot->feet)
          terms.push_back(term(std::make_shared<ContactKinematics>(robot->model, foot), 0.0, 0.0));
        return std::make_shared<ConstraintComponent>(ctx.instance_name, std::move(terms));
      },
      exampleConfig("constraints: [{plugin: contact_kinematics}]", pointPositionNames(4)));
  registrar.addComponent(
      PluginKind::Constraint, "unit_quaternion", "|base_q|^2 = 1", Schema(),
      [](const BuildContext& ctx, const Params&) {
        return single(ctx, std::make_shared<UnitQuaternion>(), 0.0, 0.0);
      },
      exampleConfig("constraints: [{plugin: unit_quaternion}]", {}));
  registrar.addComponent(
      PluginKind::Constraint, "feet_lateral_distance",
      "y of the left sole in the right sole frame >= min_distance (no crossed steps)",
      Schema()
          .withDefault("min_distance", ParamType::Double, "0.10",
                       "smallest lateral distance d_min of the left sole origin from the right "
                       "sole's x-z plane [m] (paper Sec. II-F)")
          .range(-10.0, 10.0),
      [](const BuildContext& ctx, const Params& p) {
        auto robot = robotResource(ctx);
        const Foot& left = robot->foot("left", ctx.instance_name);
        const Foot& right = robot->foot("right", ctx.instance_name);
        return single(ctx,
                      std::make_shared<FeetRelativePosition>(robot->model, left, right, 1,
                                                             "feet_lateral_distance"),
                      p.getDouble("min_distance"), kInf);
      },
      exampleConfig("constraints: [{plugin: feet_lateral_distance, min_distance: 0.12}]", {}));
  registrar.addComponent(
      PluginKind::Constraint, "feet_sagittal_distance",
      "|x of the left sole in the right sole frame| <= max_distance (a step length the legs "
      "reach)",
      Schema()
          .withDefault("max_distance", ParamType::Double, "0.25",
                       "largest distance of the left sole origin from the right sole's y-z "
                       "plane, forward or backward [m]; bounds the stance length, not which "
                       "foot steps or when")
          .positive(),
      [](const BuildContext& ctx, const Params& p) {
        auto robot = robotResource(ctx);
        const Foot& left = robot->foot("left", ctx.instance_name);
        const Foot& right = robot->foot("right", ctx.instance_name);
        const double d = p.getDouble("max_distance");
        return single(ctx,
                      std::make_shared<FeetRelativePosition>(robot->model, left, right, 0,
                                                             "feet_sagittal_distance"),
                      -d, d);
      },
      exampleConfig("constraints: [{plugin: feet_sagittal_distance, max_distance: 0.2}]", {}));
  registrar.addComponent(
      PluginKind::Constraint, "com_height_bound",
      "com_z >= fraction x the CoM height above the ground in the standing configuration",
      Schema()
          .withDefault("fraction", ParamType::Double, "0.5",
                       "lower bound on com_z as a fraction of the standing CoM height (the "
                       "lowest contact point is at z = 0 there)")
          .range(0.0, 1.0),
      [](const BuildContext& ctx, const Params& p) {
        auto robot = robotResource(ctx);
        const double height = standingComHeight(*robot);
        return single(ctx, std::make_shared<ComHeight>(), p.getDouble("fraction") * height, kInf);
      },
      exampleConfig("constraints: [{plugin: com_height_bound, fraction: 0.6}]", {kCom}));
}

}  // namespace ocelot::walking
