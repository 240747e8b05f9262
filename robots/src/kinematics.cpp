// Data, stage 1 (computeKinematics) and the kinematics values.
#include "ocelot/robot/kinematics.hpp"

#include <Eigen/Geometry>
#include <cmath>

#include "impl.hpp"

namespace ocelot::robot {

using detail::BodyKinematics;
using detail::DataImpl;
using detail::JointType;
using detail::ModelImpl;
using detail::Pose;
using Eigen::Matrix3d;
using Eigen::Vector3d;

// ------------------------------------------------------------------------------------ Data
Data::Data(const Model& model) : impl_(std::make_unique<DataImpl>()) {
  const ModelImpl& m = model.impl();
  DataImpl& d = *impl_;
  const std::size_t nb = m.bodies.size();
  d.model = &m;
  d.kin.resize(nb);
  d.s = Eigen::VectorXd::Zero(m.n);
  d.inertia.resize(nb);
  d.composite.resize(nb);
  d.com_jacobian = Eigen::MatrixXd::Zero(3, m.n);
  d.cmm_joint.resize(nb);
  d.cmm = Eigen::MatrixXd::Zero(6, m.nv);
  d.velocity.resize(nb);
  d.subtree_momentum.resize(nb);
  d.dmomentum.resize(nb);
  d.momentum_ds = Eigen::MatrixXd::Zero(6, m.n);
}
Data::~Data() = default;
Data::Data(Data&&) noexcept = default;
Data& Data::operator=(Data&&) noexcept = default;
Data::Data(const Data& other) : impl_(std::make_unique<DataImpl>(*other.impl_)) {}
Data& Data::operator=(const Data& other) {
  if (this != &other) *impl_ = *other.impl_;
  return *this;
}

namespace detail {

/// Throws ModelError naming the first non-finite entry of x, if any.
void checkFinite(const char* vector_name, const Eigen::Ref<const Eigen::VectorXd>& x,
                 const ModelImpl& m, int joint_offset) {
  if (x.allFinite()) return;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (std::isfinite(x[i])) continue;
    std::string what = std::string(vector_name) + "[" + std::to_string(i) + "]";
    if (i >= joint_offset)
      what += " (joint '" + m.joint_names[i - joint_offset] + "')";
    else if (joint_offset == 7)
      what += i < 3 ? " (base position)" : " (base quaternion)";
    else
      what += i < 3 ? " (base linear velocity)" : " (base angular velocity)";
    throw ModelError("ocelot::robot: " + what + " is " + (std::isnan(x[i]) ? "NaN" : "infinite") +
                     " (model of '" + m.urdf_path + "')");
  }
}

}  // namespace detail

// ------------------------------------------------------------------------------ stage 1
void computeKinematics(const Model& model, Data& data, const Eigen::Ref<const Eigen::VectorXd>& q) {
  detail::assertData(model, data);
  const ModelImpl& m = model.impl();
  DataImpl& d = data.impl();
  detail::checkShape("computeKinematics: q", q.size(), 1, m.nq, 1);
  detail::checkFinite("q", q, m, 7);
  d.p_base = q.head<3>();
  d.rho.w = q[3];
  d.rho.u = q.segment<3>(4);
  d.R = detail::quatToMatrix(d.rho);
  d.s = q.tail(m.n);
  d.kin[0] = BodyKinematics();
  for (std::size_t k = 1; k < m.bodies.size(); ++k) {
    const detail::Body& b = m.bodies[k];
    const BodyKinematics& parent = d.kin[b.parent];
    BodyKinematics& out = d.kin[k];
    const Matrix3d Rj = parent.R * b.placement.R;
    const Vector3d tj = parent.R * b.placement.p + parent.t;
    const Vector3d a = Rj * b.axis;
    const double s = d.s[b.joint];
    if (b.type == JointType::kRevolute) {
      out.R = Rj * Eigen::AngleAxisd(s, b.axis).toRotationMatrix();
      out.t = tj;
      out.S.w = a;
      out.S.v = tj.cross(a);
    } else {
      out.R = Rj;
      out.t = tj + a * s;
      out.S.w.setZero();
      out.S.v = a;
    }
  }
  ++d.kinematics_id;
}

// ------------------------------------------------------------------------------- values
Vector3d framePosition(const Model& model, const Data& data, FrameIndex frame,
                       const Vector3d& point) {
  detail::assertData(model, data);
  const DataImpl& d = data.impl();
  assert(d.hasKinematics() && "call computeKinematics first");
  detail::checkFrame(model.impl(), frame);
  const Pose f = detail::framePoseInBase(model.impl(), d, frame);
  return d.p_base + d.R * (f.R * point + f.p);
}

Matrix3d frameRotation(const Model& model, const Data& data, FrameIndex frame) {
  detail::assertData(model, data);
  const DataImpl& d = data.impl();
  assert(d.hasKinematics() && "call computeKinematics first");
  detail::checkFrame(model.impl(), frame);
  return d.R * detail::framePoseInBase(model.impl(), d, frame).R;
}

Vector3d relativePosition(const Model& model, const Data& data, FrameIndex a,
                          const Vector3d& point_in_a, FrameIndex b) {
  detail::assertData(model, data);
  const DataImpl& d = data.impl();
  assert(d.hasKinematics() && "call computeKinematics first");
  detail::checkFrame(model.impl(), a);
  detail::checkFrame(model.impl(), b);
  const Pose fa = detail::framePoseInBase(model.impl(), d, a);
  const Pose fb = detail::framePoseInBase(model.impl(), d, b);
  return fb.R.transpose() * (fa.R * point_in_a + fa.p - fb.p);
}

Matrix3d relativeRotation(const Model& model, const Data& data, FrameIndex a, FrameIndex b) {
  detail::assertData(model, data);
  const DataImpl& d = data.impl();
  assert(d.hasKinematics() && "call computeKinematics first");
  detail::checkFrame(model.impl(), a);
  detail::checkFrame(model.impl(), b);
  return detail::framePoseInBase(model.impl(), d, b).R.transpose() *
         detail::framePoseInBase(model.impl(), d, a).R;
}

}  // namespace ocelot::robot
