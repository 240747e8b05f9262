#include "robot_visual.hpp"

#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <map>

#include "ocelot/error.hpp"
#include "ocelot/robot/model.hpp"
#include "ocelot/walking/variables.hpp"
#include "walking_robot.hpp"

namespace ocelot::walking {
namespace {

using Eigen::Quaterniond;
using Eigen::Vector3d;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMinSegment = 1e-3;                    // [m] shorter capsule segments are left out
const double kMeshColour[4] = {0.62, 0.66, 0.72, 1.0};  // capsules of links without a colour

Vector3d vec(const urdf::Vector3& v) {
  return {v.x, v.y, v.z};
}

Quaterniond quat(const urdf::Rotation& r) {
  double x, y, z, w;
  r.getQuaternion(x, y, z, w);
  return Quaterniond(w, x, y, z).normalized();
}

void setPose(VisualShape& s, const Vector3d& p, const Quaterniond& q) {
  for (int i = 0; i < 3; ++i) s.position[i] = p[i];
  s.quaternion[0] = q.w(), s.quaternion[1] = q.x(), s.quaternion[2] = q.y(),
  s.quaternion[3] = q.z();
}

bool colourOf(const urdf::Visual& v, double* rgba) {
  if (!v.material) return false;
  const urdf::Color& c = v.material->color;
  if (c.r == 0 && c.g == 0 && c.b == 0 && c.a == 0) return false;  // unset
  rgba[0] = c.r, rgba[1] = c.g, rgba[2] = c.b, rgba[3] = c.a > 0 ? c.a : 1.0;
  return true;
}

// A capsule from a to b (link frame).
VisualShape capsule(const Vector3d& a, const Vector3d& b, double radius, const double* rgba) {
  VisualShape s;
  s.type = VisualShape::Type::Capsule;
  s.substitute = true;
  const Vector3d d = b - a;
  s.size[0] = radius;
  s.size[1] = d.norm();
  setPose(s, 0.5 * (a + b), Quaterniond::FromTwoVectors(Vector3d::UnitZ(), d.normalized()));
  std::copy(rgba, rgba + 4, s.rgba);
  return s;
}

std::vector<VisualShape> primitiveShapes(const urdf::Link& link) {
  std::vector<VisualShape> out;
  for (const auto& v : link.visual_array) {
    if (!v || !v->geometry) continue;
    VisualShape s;
    switch (v->geometry->type) {
      case urdf::Geometry::BOX: {
        const auto& b = static_cast<const urdf::Box&>(*v->geometry);
        s.type = VisualShape::Type::Box;
        s.size[0] = b.dim.x, s.size[1] = b.dim.y, s.size[2] = b.dim.z;
        break;
      }
      case urdf::Geometry::CYLINDER: {
        const auto& c = static_cast<const urdf::Cylinder&>(*v->geometry);
        s.type = VisualShape::Type::Cylinder;
        s.size[0] = c.radius, s.size[1] = c.length;
        break;
      }
      case urdf::Geometry::SPHERE:
        s.type = VisualShape::Type::Sphere;
        s.size[0] = static_cast<const urdf::Sphere&>(*v->geometry).radius;
        break;
      default:
        continue;  // meshes
    }
    setPose(s, vec(v->origin.position), quat(v->origin.rotation));
    colourOf(*v, s.rgba);
    out.push_back(s);
  }
  return out;
}

bool hasMesh(const urdf::Link& link) {
  for (const auto& v : link.visual_array)
    if (v && v->geometry && v->geometry->type == urdf::Geometry::MESH) return true;
  return false;
}

}  // namespace

std::vector<VisualLink> urdfVisualLinks(const std::string& urdf_path, const std::string& base_link,
                                        double capsule_radius) {
  const urdf::ModelInterfaceSharedPtr urdf = readUrdf(urdf_path);
  // Whether a link's subtree has any visual geometry.
  std::map<std::string, bool> geometric;
  std::function<bool(const urdf::Link&)> mark = [&](const urdf::Link& l) {
    bool any = !l.visual_array.empty();
    for (const auto& c : l.child_links)
      if (c && mark(*c)) any = true;
    geometric[l.name] = any;
    return any;
  };
  mark(*urdf->getRoot());

  std::vector<VisualLink> links;
  std::function<void(const urdf::Link&)> visit = [&](const urdf::Link& l) {
    VisualLink out;
    out.name = l.name;
    out.shapes = primitiveShapes(l);
    if (out.shapes.empty() && hasMesh(l)) {
      // One colour for every stand-in: overlapping capsules of links with different colours
      // would flicker where their surfaces coincide.
      double rgba[4];
      std::copy(kMeshColour, kMeshColour + 4, rgba);
      // Parent joint origin (this link's origin) to the child joint origins.
      std::vector<Vector3d> ends, all;
      for (const auto& j : l.child_joints) {
        if (!j) continue;
        const Vector3d p = vec(j->parent_to_joint_origin_transform.position);
        if (p.norm() < kMinSegment) continue;
        all.push_back(p);
        if (geometric[j->child_link_name]) ends.push_back(p);
      }
      if (ends.empty()) ends = all;
      if (ends.empty() && l.inertial) {
        const Vector3d c = vec(l.inertial->origin.position);
        if (c.norm() >= kMinSegment) ends.push_back(c);
      }
      for (const auto& e : ends)
        out.shapes.push_back(capsule(Vector3d::Zero(), e, capsule_radius, rgba));
      if (ends.empty()) {
        VisualShape s;
        s.type = VisualShape::Type::Sphere;
        s.substitute = true;
        s.size[0] = capsule_radius;
        std::copy(rgba, rgba + 4, s.rgba);
        out.shapes.push_back(s);
      }
    }
    if (!out.shapes.empty() || l.name == base_link) {
      if (l.name == base_link)
        links.insert(links.begin(), std::move(out));
      else
        links.push_back(std::move(out));
    }
    for (const auto& c : l.child_links)
      if (c) visit(*c);
  };
  visit(*urdf->getRoot());
  return links;
}

namespace {

class RobotTrack final : public VisualTrack {
 public:
  RobotTrack(const RobotResource& robot, const std::vector<std::string>& columns)
      : robot_(robot), model_(*robot.model), data_(model_) {
    auto column = [&](const std::string& name) {
      const auto it = std::find(columns.begin(), columns.end(), name);
      return it == columns.end() ? -1 : static_cast<int>(it - columns.begin());
    };
    // Configuration q = [p_B, rho, s].
    std::vector<std::string> missing;
    const std::vector<std::string> base = {"base_x",  "base_y",  "base_z", "base_qw",
                                           "base_qx", "base_qy", "base_qz"};
    for (const auto& b : base) {
      q_columns_.push_back(column(b));
      if (q_columns_.back() < 0) missing.push_back(b);
    }
    if (!missing.empty()) {
      std::string list;
      for (size_t i = 0; i < missing.size(); ++i) list += (i ? ", " : "") + missing[i];
      throw Error("the trajectory has no floating-base column " + list +
                  " (the robot's pose needs base_{x,y,z} and base_q{w,x,y,z})");
    }
    std::vector<std::string> standing;
    for (int j = 0; j < model_.numJoints(); ++j) {
      const std::string name = "joint." + model_.jointNames()[j];
      q_columns_.push_back(column(name));
      if (q_columns_.back() < 0) standing.push_back(name);
    }
    if (!standing.empty()) {
      std::string list;
      for (size_t i = 0; i < standing.size() && i < 4; ++i) list += (i ? ", " : "") + standing[i];
      if (standing.size() > 4) list += ", ...";
      description_.notes.push_back("the trajectory has no column for " +
                                   std::to_string(standing.size()) + " of the robot's " +
                                   std::to_string(model_.numJoints()) + " joints (" + list +
                                   "): they are drawn at their standing position");
    }

    // Height of the standing robot, for the capsules' radius.
    robot::computeKinematics(model_, data_, robot_.initial_q);
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (int f = 0; f < model_.numFrames(); ++f) {
      const double z = robot::framePosition(model_, data_, f).z();
      lo = std::min(lo, z), hi = std::max(hi, z);
    }
    const double radius = std::clamp(0.035 * (hi - lo), 0.01, 0.06);
    description_.links = urdfVisualLinks(robot_.urdf_path, model_.baseLink(), radius);
    for (const auto& l : description_.links) frames_.push_back(model_.frameIndex(l.name));

    // Contact points: positions from the trajectory (or the feet's kinematics), forces when there.
    bool any_position = false, any_force = false, all_force = true;
    for (const Foot& foot : robot_.feet) {
      for (int i = 0; i < static_cast<int>(foot.points.size()); ++i) {
        Contact c;
        c.frame = foot.frame_index;
        c.point = foot.points[i];
        const auto p = xyzColumns(pointPosition(foot.name, i));
        const auto f = xyzColumns(pointForce(foot.name, i));
        for (int a = 0; a < 3; ++a) c.p[a] = column(p[a]), c.f[a] = column(f[a]);
        const bool has_p = c.p[0] >= 0 && c.p[1] >= 0 && c.p[2] >= 0;
        const bool has_f = c.f[0] >= 0 && c.f[1] >= 0 && c.f[2] >= 0;
        if (!has_p) c.p[0] = -1;
        if (!has_f) c.f[0] = -1;
        any_position |= has_p, any_force |= has_f, all_force &= has_f;
        contacts_.push_back(c);
        description_.contacts.push_back(foot.name + "_" + std::to_string(i));
      }
    }
    if (!any_force)
      description_.notes.push_back(
          "the trajectory has no contact force columns (<foot>_<i>_f{x,y,z}, e.g. " +
          xyzColumns(pointForce(robot_.feet[0].name, 0))[0] +
          "): the robot is shown without forces" +
          (any_position ? "" : "; the contact points are placed by the feet's kinematics"));
    else if (!all_force)
      description_.notes.push_back(
          "some contact points have no force columns: their forces are not shown");

    for (int a = 0; a < 3; ++a) com_[a] = column(std::string("com_") + "xyz"[a]);
    description_.points.push_back({"com", "CoM", {0.85, 0.1, 0.1, 1}});
    description_.points.push_back(
        {"contact_centroid", "contact-points centroid", {0.1, 0.45, 0.9, 1}});
  }

  const VisualDescription& description() const override { return description_; }

  void frame(const double* row, VisualFrame& out) const override {
    Eigen::VectorXd q = robot_.initial_q;
    for (int i = 0; i < static_cast<int>(q_columns_.size()); ++i)
      if (q_columns_[i] >= 0) q[i] = row[q_columns_[i]];
    const double norm = q.segment<4>(3).norm();
    if (norm > 0 && std::isfinite(norm)) q.segment<4>(3) /= norm;
    robot::computeKinematics(model_, data_, q);
    out.link_poses.resize(7 * frames_.size());
    for (size_t l = 0; l < frames_.size(); ++l) {
      const Vector3d p = robot::framePosition(model_, data_, frames_[l]);
      Quaterniond r(robot::frameRotation(model_, data_, frames_[l]));
      r.normalize();
      double* o = &out.link_poses[7 * l];
      o[0] = p.x(), o[1] = p.y(), o[2] = p.z();
      o[3] = r.w(), o[4] = r.x(), o[5] = r.y(), o[6] = r.z();
    }
    out.contacts.resize(6 * contacts_.size());
    Vector3d centroid = Vector3d::Zero();
    for (size_t k = 0; k < contacts_.size(); ++k) {
      const Contact& c = contacts_[k];
      double* o = &out.contacts[6 * k];
      const Vector3d p = c.p[0] >= 0 ? Vector3d(row[c.p[0]], row[c.p[1]], row[c.p[2]])
                                     : robot::framePosition(model_, data_, c.frame, c.point);
      for (int a = 0; a < 3; ++a) o[a] = p[a], o[3 + a] = c.f[0] >= 0 ? row[c.f[a]] : kNaN;
      centroid += p;
    }
    if (!contacts_.empty()) centroid /= static_cast<double>(contacts_.size());
    Vector3d com;
    if (com_[0] >= 0 && com_[1] >= 0 && com_[2] >= 0) {
      com = Vector3d(row[com_[0]], row[com_[1]], row[com_[2]]);
    } else {
      robot::computeCentroidal(model_, data_);
      com = robot::centerOfMass(model_, data_);
    }
    out.points.assign({com.x(), com.y(), com.z(), centroid.x(), centroid.y(), centroid.z()});
  }

 private:
  struct Contact {
    int frame = -1;
    Vector3d point = Vector3d::Zero();
    int p[3] = {-1, -1, -1}, f[3] = {-1, -1, -1};  // columns; p[0] / f[0] < 0: not there
  };
  const RobotResource& robot_;
  const robot::Model& model_;
  mutable robot::Data data_;
  std::vector<int> q_columns_;  // column of each entry of q, -1: the standing value
  std::vector<robot::FrameIndex> frames_;
  std::vector<Contact> contacts_;
  int com_[3] = {-1, -1, -1};
  VisualDescription description_;
};

}  // namespace

std::unique_ptr<VisualTrack> VisualRobotResource::visualTrack(
    const std::vector<std::string>& columns) const {
  return std::make_unique<RobotTrack>(*this, columns);
}

}  // namespace ocelot::walking
