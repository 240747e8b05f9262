// Model loading from URDF (urdfdom) and Model accessors.
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <algorithm>
#include <cctype>
#include <cmath>
#include <limits>
#include <map>
#include <set>
#include <sstream>

#include "impl.hpp"
#include "ocelot/error.hpp"
#include "ocelot/file.hpp"

namespace ocelot::robot {

namespace detail {

namespace {

std::size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<std::size_t> row(b.size() + 1);
  for (std::size_t j = 0; j <= b.size(); ++j) row[j] = j;
  for (std::size_t i = 1; i <= a.size(); ++i) {
    std::size_t diag = row[0];
    row[0] = i;
    for (std::size_t j = 1; j <= b.size(); ++j) {
      const std::size_t up = row[j];
      const bool same = std::tolower(static_cast<unsigned char>(a[i - 1])) ==
                        std::tolower(static_cast<unsigned char>(b[j - 1]));
      row[j] = std::min({row[j] + 1, row[j - 1] + 1, diag + (same ? 0 : 1)});
      diag = up;
    }
  }
  return row[b.size()];
}

}  // namespace

std::string closeMatches(const std::string& name, const std::vector<std::string>& candidates) {
  std::vector<std::pair<std::size_t, std::string>> scored;
  const std::size_t limit = std::max<std::size_t>(3, name.size() / 2);
  for (const auto& c : candidates) {
    const std::size_t d = editDistance(name, c);
    const bool contains =
        !name.empty() && (c.find(name) != std::string::npos || name.find(c) != std::string::npos);
    if (d <= limit || contains) scored.emplace_back(contains ? std::min(d, limit) : d, c);
  }
  std::sort(scored.begin(), scored.end());
  if (scored.empty()) return "; no close match";
  std::ostringstream out;
  out << "; close matches: ";
  for (std::size_t i = 0; i < scored.size() && i < 5; ++i)
    out << (i ? ", '" : "'") << scored[i].second << "'";
  return out.str();
}

namespace {

[[noreturn]] void fail(const std::string& file, const std::string& what) {
  throw ModelError("ocelot::robot: " + what + " (URDF '" + file + "')");
}

/// Deeper kinematic trees are refused: the traversal recurses once per link.
constexpr int kMaxTreeDepth = 1000;
/// Relative slack of the inertia triangle inequality, for rounded URDF values.
constexpr double kInertiaTolerance = 1e-6;

std::string number(double v) {
  std::ostringstream out;
  out.precision(6);
  out << v;
  return out.str();
}

bool finitePose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  for (double v : {p.position.x, p.position.y, p.position.z, x, y, z, w})
    if (!std::isfinite(v)) return false;
  return true;
}

const char* typeName(int type) {
  switch (type) {
    case urdf::Joint::REVOLUTE:
      return "revolute";
    case urdf::Joint::CONTINUOUS:
      return "continuous";
    case urdf::Joint::PRISMATIC:
      return "prismatic";
    case urdf::Joint::FLOATING:
      return "floating";
    case urdf::Joint::PLANAR:
      return "planar";
    case urdf::Joint::FIXED:
      return "fixed";
    default:
      return "unknown";
  }
}

Pose toPose(const urdf::Pose& p) {
  double x, y, z, w;
  p.rotation.getQuaternion(x, y, z, w);
  Pose out;
  out.R = Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
  out.p = Vector3d(p.position.x, p.position.y, p.position.z);
  return out;
}

/// Motion of a revolute/prismatic joint about/along the unit axis.
Pose jointMotion(JointType type, const Vector3d& axis, double value) {
  Pose m;
  if (type == JointType::kRevolute)
    m.R = Eigen::AngleAxisd(value, axis).toRotationMatrix();
  else
    m.p = axis * value;
  return m;
}

struct BodyAccumulator {
  double mass = 0.0;
  Vector3d first_moment = Vector3d::Zero();    // body frame
  Matrix3d inertia_origin = Matrix3d::Zero();  // about the body origin, body axes
};

class Builder {
 public:
  Builder(const ModelOptions& options, urdf::ModelInterfaceSharedPtr urdf)
      : opt_(options), urdf_(std::move(urdf)), file_(options.urdf_path) {}

  std::unique_ptr<ModelImpl> build() {
    auto m = std::make_unique<ModelImpl>();
    m_ = m.get();
    m->urdf_path = file_;
    for (const auto& [name, joint] : urdf_->joints_) joint_candidates_.push_back(name);
    for (const auto& [name, link] : urdf_->links_) link_candidates_.push_back(name);
    checkTree();
    checkJoints();
    const std::string base = opt_.base_link.empty() ? urdf_->getRoot()->name : opt_.base_link;
    auto base_link = urdf_->getLink(base);
    if (!base_link)
      fail(file_, "unknown base link '" + base + "'" + closeMatches(base, link_candidates_));
    m->base_link = base;
    m->bodies.emplace_back();
    acc_.emplace_back();
    visit(base_link, nullptr, 0, Pose(), 0);
    m->bodies[0].subtree_end = static_cast<int>(m->bodies.size());
    for (const auto& [name, link] : urdf_->links_)
      if (!m->frame_index.count(name))
        fail(file_, "link '" + name + "' is not connected to the base link '" + base +
                        "' (its joints form a cycle, or it has no parent joint)");
    finish();
    for (const auto& name : opt_.frames)
      if (!m->frame_index.count(name))
        fail(file_, "unknown frame '" + name + "' in ModelOptions::frames" +
                        closeMatches(name, link_candidates_));
    return m;
  }

 private:
  /// A URDF is a tree: every link has at most one parent joint, and no joint connects a link
  /// to itself. (urdfdom keeps the last parent joint of a link it reads twice; the traversal
  /// would then run around the loop without end.)
  void checkTree() {
    std::map<std::string, std::string> parent_joint;  // child link -> joint
    for (const auto& [name, joint] : urdf_->joints_) {
      if (joint->parent_link_name == joint->child_link_name)
        fail(file_,
             "joint '" + name + "' connects link '" + joint->child_link_name + "' to itself");
      const auto [it, fresh] = parent_joint.emplace(joint->child_link_name, name);
      if (!fresh)
        fail(file_, "link '" + joint->child_link_name + "' has two parent joints, '" + it->second +
                        "' and '" + name +
                        "'; a URDF is a tree: every link but the root has one parent joint");
    }
  }

  void checkJoints() {
    const int n = static_cast<int>(opt_.joints.size());
    m_->n = n;
    m_->nq = 7 + n;
    m_->nv = 6 + n;
    m_->joint_names = opt_.joints;
    m_->joint_body.assign(n, -1);
    m_->lower.resize(n);
    m_->upper.resize(n);
    m_->velocity.resize(n);
    const double inf = std::numeric_limits<double>::infinity();
    for (int j = 0; j < n; ++j) {
      const std::string& name = opt_.joints[j];
      auto joint = urdf_->getJoint(name);
      if (!joint)
        fail(file_, "unknown joint '" + name + "' in ModelOptions::joints" +
                        closeMatches(name, joint_candidates_));
      if (!m_->joint_index.emplace(name, j).second)
        fail(file_, "joint '" + name + "' is listed twice in ModelOptions::joints");
      const int t = joint->type;
      if (t == urdf::Joint::FIXED)
        fail(file_, "controlled joint '" + name +
                        "' is fixed in the URDF; only revolute, continuous and prismatic "
                        "joints can be controlled");
      if (t != urdf::Joint::REVOLUTE && t != urdf::Joint::CONTINUOUS && t != urdf::Joint::PRISMATIC)
        fail(file_, "controlled joint '" + name + "' has unsupported type '" + typeName(t) +
                        "'; supported: revolute, continuous (as revolute without limits), "
                        "prismatic");
      const bool limited = t != urdf::Joint::CONTINUOUS && joint->limits;
      m_->lower[j] = limited ? joint->limits->lower : -inf;
      m_->upper[j] = limited ? joint->limits->upper : inf;
      m_->velocity[j] = joint->limits ? joint->limits->velocity : inf;
      if (joint->limits) {
        const urdf::JointLimits& l = *joint->limits;
        for (const auto& [what, value] :
             {std::pair<const char*, double>{"velocity", l.velocity}, {"effort", l.effort}})
          if (!(value > 0) || !std::isfinite(value))
            fail(file_, "controlled joint '" + name + "' has the " + what + " limit " +
                            number(value) + "; it must be positive and finite");
        if (limited && (!std::isfinite(l.lower) || !std::isfinite(l.upper) || l.lower > l.upper))
          fail(file_, "controlled joint '" + name + "' has the position limits [" +
                          number(l.lower) + ", " + number(l.upper) +
                          "]; they must be finite with lower <= upper");
      }
    }
    for (const auto& [name, value] : opt_.locked_joint_positions) {
      auto joint = urdf_->getJoint(name);
      if (!joint)
        fail(file_, "unknown joint '" + name + "' in ModelOptions::locked_joint_positions" +
                        closeMatches(name, joint_candidates_));
      if (m_->joint_index.count(name))
        fail(file_,
             "joint '" + name + "' is both controlled and in locked_joint_positions; remove one");
      if (joint->type == urdf::Joint::FIXED)
        fail(file_, "joint '" + name + "' in locked_joint_positions is fixed in the URDF");
      if (!std::isfinite(value))
        fail(file_, "locked position of joint '" + name + "' is not finite");
    }
  }

  /// A link without <inertial> is massless (legal URDF); one with it needs a positive finite
  /// mass and an inertia that a rigid body can have: finite, positive definite, and principal
  /// moments satisfying the triangle inequality (I1 + I2 >= I3). urdfdom leaves mass and
  /// inertia at 0 when it cannot read them (it prints why), so such links fail here.
  void checkInertial(const urdf::Link& link, const Matrix3d& I) {
    const urdf::Inertial& in = *link.inertial;
    const std::string where = "link '" + link.name + "'";
    if (!(in.mass > 0.0) || !std::isfinite(in.mass))
      fail(file_, where + " has the mass " + number(in.mass) +
                      "; an <inertial> needs a positive, finite mass (urdfdom reads a value it "
                      "cannot parse as 0 and prints a message)");
    if (!I.allFinite()) fail(file_, where + " has a non-finite inertia");
    if (!finitePose(in.origin)) fail(file_, where + " has a non-finite <inertial> origin");
    const Eigen::Vector3d moments = Eigen::SelfAdjointEigenSolver<Matrix3d>(I).eigenvalues();
    const std::string shown = "principal moments " + number(moments[0]) + ", " +
                              number(moments[1]) + ", " + number(moments[2]);
    if (!(moments[0] > 0.0))
      fail(file_, where + " has an inertia that is not positive definite (" + shown + ")");
    if (moments[0] + moments[1] < moments[2] - kInertiaTolerance * moments.sum())
      fail(file_, where + " has an inertia that no rigid body has (" + shown +
                      "; the two smaller must add up to at least the largest)");
  }

  void addInertial(int body, const urdf::Link& link, const Pose& body_link) {
    if (!link.inertial) return;
    const urdf::Inertial& in = *link.inertial;
    Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    checkInertial(link, I);
    const Pose p = body_link * toPose(in.origin);
    const Vector3d& c = p.p;
    BodyAccumulator& a = acc_[body];
    a.mass += in.mass;
    a.first_moment += in.mass * c;
    a.inertia_origin += p.R * I * p.R.transpose() +
                        in.mass * (c.squaredNorm() * Matrix3d::Identity() - c * c.transpose());
  }

  /// Depth-first visit: `link` belongs to `body` with placement `body_link`; `from` is the joint
  /// we arrived through (nullptr for the base).
  void visit(const urdf::LinkConstSharedPtr& link, const urdf::Joint* from, int body,
             const Pose& body_link, int depth) {
    if (depth > kMaxTreeDepth)
      fail(file_, "the kinematic tree is more than " + std::to_string(kMaxTreeDepth) +
                      " links deep at link '" + link->name + "'");
    if (!m_->frame_index.emplace(link->name, static_cast<int>(m_->frames.size())).second)
      fail(file_,
           "link '" + link->name + "' is reached twice from the base: the joints form a cycle");
    m_->frames.push_back({link->name, body, body_link});
    addInertial(body, *link, body_link);

    std::vector<std::pair<urdf::JointConstSharedPtr, bool>> edges;  // (joint, forward)
    for (const auto& j : link->child_joints) edges.emplace_back(j, true);
    if (link->parent_joint) edges.emplace_back(link->parent_joint, false);
    for (const auto& [joint, forward] : edges) {
      if (joint.get() == from) continue;
      const std::string& other_name = forward ? joint->child_link_name : joint->parent_link_name;
      auto other = urdf_->getLink(other_name);
      if (!other)
        fail(file_, "joint '" + joint->name + "' refers to missing link '" + other_name + "'");
      traverse(*joint, forward, other, body, body_link, depth + 1);
    }
  }

  void traverse(const urdf::Joint& joint, bool forward, const urdf::LinkConstSharedPtr& other,
                int body, const Pose& body_link, int depth) {
    const int t = joint.type;
    if (t != urdf::Joint::FIXED && t != urdf::Joint::REVOLUTE && t != urdf::Joint::CONTINUOUS &&
        t != urdf::Joint::PRISMATIC)
      fail(file_, "joint '" + joint.name + "' has unsupported type '" + typeName(t) +
                      "' (floating and planar joints are not supported anywhere in the tree)");
    if (!finitePose(joint.parent_to_joint_origin_transform))
      fail(file_, "joint '" + joint.name + "' has a non-finite origin");
    const Pose origin = toPose(joint.parent_to_joint_origin_transform);
    if (t == urdf::Joint::FIXED) {
      visit(other, &joint, body, body_link * (forward ? origin : origin.inverse()), depth);
      return;
    }
    const JointType type =
        t == urdf::Joint::PRISMATIC ? JointType::kPrismatic : JointType::kRevolute;
    Vector3d axis(joint.axis.x, joint.axis.y, joint.axis.z);
    if (!axis.allFinite()) fail(file_, "joint '" + joint.name + "' has a non-finite axis");
    if (!(axis.norm() > 1e-12)) fail(file_, "joint '" + joint.name + "' has a zero axis");
    axis.normalize();
    // Reversed traversal: T_child_parent = (origin * M(a, s))^-1 = M(-a, s) * origin^-1, with
    // the joint frame at the child's link frame.
    if (!forward) axis = -axis;
    auto controlled = m_->joint_index.find(joint.name);
    if (controlled == m_->joint_index.end()) {
      auto it = opt_.locked_joint_positions.find(joint.name);
      const double value = it == opt_.locked_joint_positions.end() ? 0.0 : it->second;
      const Pose motion = jointMotion(type, axis, value);
      visit(other, &joint, body,
            forward ? body_link * origin * motion : body_link * motion * origin.inverse(), depth);
      return;
    }
    const int k = static_cast<int>(m_->bodies.size());
    Body b;
    b.parent = body;
    b.joint = controlled->second;
    b.type = type;
    b.axis = axis;
    b.placement = forward ? body_link * origin : body_link;
    b.depth = m_->bodies[body].depth + 1;
    m_->bodies.push_back(b);
    acc_.emplace_back();
    m_->joint_body[b.joint] = k;
    visit(other, &joint, k, forward ? Pose() : origin.inverse(), depth);
    m_->bodies[k].subtree_end = static_cast<int>(m_->bodies.size());
  }

  void finish() {
    double total = 0.0;
    for (std::size_t k = 0; k < m_->bodies.size(); ++k) {
      Body& b = m_->bodies[k];
      const BodyAccumulator& a = acc_[k];
      b.mass = a.mass;
      total += a.mass;
      if (a.mass > 0.0) {
        b.com = a.first_moment / a.mass;
        b.inertia = a.inertia_origin - a.mass * (b.com.squaredNorm() * Matrix3d::Identity() -
                                                 b.com * b.com.transpose());
      }
    }
    m_->mass = total;
    if (!(total > 0.0)) fail(file_, "total mass is zero (no link has an <inertial> with mass > 0)");
  }

  const ModelOptions& opt_;
  urdf::ModelInterfaceSharedPtr urdf_;
  std::string file_;
  ModelImpl* m_ = nullptr;
  std::vector<BodyAccumulator> acc_;
  std::vector<std::string> joint_candidates_, link_candidates_;
};

}  // namespace

void checkShape(const char* what, Eigen::Index rows, Eigen::Index cols, Eigen::Index want_rows,
                Eigen::Index want_cols) {
  if (rows == want_rows && cols == want_cols) return;
  std::ostringstream out;
  out << "ocelot::robot: " << what << ": expected " << want_rows << " x " << want_cols << ", got "
      << rows << " x " << cols << " (hint: sizes follow nq = 7 + n, nv = 6 + n of the Model)";
  throw ModelError(out.str());
}

void checkFrame(const ModelImpl& model, FrameIndex frame) {
  if (frame < 0 || frame >= static_cast<int>(model.frames.size()))
    throw ModelError("ocelot::robot: frame index " + std::to_string(frame) +
                     " out of range (model has " + std::to_string(model.frames.size()) +
                     " frames; use Model::frameIndex)");
}

}  // namespace detail

// ------------------------------------------------------------------------ loadModel / Model
std::shared_ptr<const Model> loadModel(const ModelOptions& options) {
  const std::string& file = options.urdf_path;
  std::string text;
  try {
    text = readInputFile(file, "URDF file");  // regular files only, up to a size limit
  } catch (const Error& e) {
    throw ModelError(std::string("ocelot::robot: cannot open ") + e.what());
  }
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text);
  if (!urdf || !urdf->getRoot())
    throw ModelError("ocelot::robot: malformed URDF file '" + file +
                     "' (urdfdom could not parse it; its messages are printed above)");
  detail::Builder builder(options, urdf);
  return std::shared_ptr<const Model>(new Model(builder.build()));
}

Model::Model(std::unique_ptr<detail::ModelImpl> impl) : impl_(std::move(impl)) {}
Model::~Model() = default;

int Model::nq() const {
  return impl_->nq;
}
int Model::nv() const {
  return impl_->nv;
}
int Model::numJoints() const {
  return impl_->n;
}
double Model::mass() const {
  return impl_->mass;
}
const std::string& Model::urdfPath() const {
  return impl_->urdf_path;
}
const std::string& Model::baseLink() const {
  return impl_->base_link;
}
const std::vector<std::string>& Model::jointNames() const {
  return impl_->joint_names;
}
const std::vector<double>& Model::jointLowerLimits() const {
  return impl_->lower;
}
const std::vector<double>& Model::jointUpperLimits() const {
  return impl_->upper;
}
const std::vector<double>& Model::jointVelocityLimits() const {
  return impl_->velocity;
}
int Model::numFrames() const {
  return static_cast<int>(impl_->frames.size());
}

int Model::jointIndex(const std::string& name) const {
  auto it = impl_->joint_index.find(name);
  if (it == impl_->joint_index.end())
    throw ModelError("ocelot::robot: '" + name + "' is not a controlled joint of the model of '" +
                     impl_->urdf_path + "'" + detail::closeMatches(name, impl_->joint_names));
  return it->second;
}

FrameIndex Model::frameIndex(const std::string& name) const {
  auto it = impl_->frame_index.find(name);
  if (it == impl_->frame_index.end()) {
    std::vector<std::string> names;
    names.reserve(impl_->frames.size());
    for (const auto& f : impl_->frames) names.push_back(f.name);
    throw ModelError("ocelot::robot: unknown frame '" + name + "' (URDF '" + impl_->urdf_path +
                     "')" + detail::closeMatches(name, names));
  }
  return it->second;
}

bool Model::hasFrame(const std::string& name) const {
  return impl_->frame_index.count(name) > 0;
}

const std::string& Model::frameName(FrameIndex frame) const {
  detail::checkFrame(*impl_, frame);
  return impl_->frames[frame].name;
}

std::vector<double> Model::neutralConfiguration() const {
  std::vector<double> q(impl_->nq, 0.0);
  q[3] = 1.0;
  return q;
}

}  // namespace ocelot::robot
