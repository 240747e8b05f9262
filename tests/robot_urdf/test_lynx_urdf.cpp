// Independent checks of the bundled lynx humanoid (robots/lynx/model.urdf).
//
// The model is parsed with urdfdom and checked with a tiny forward-kinematics
// helper written here on urdfdom's own Pose/Rotation types, so these checks do
// not depend on ocelot's kinematics library.

#include <gtest/gtest.h>
#include <urdf_parser/urdf_parser.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <map>
#include <set>
#include <string>
#include <vector>

namespace {

const std::vector<std::string> kControlledJoints = {
    "torso_pitch",    "torso_roll",    "torso_yaw",        "l_shoulder_pitch", "l_shoulder_roll",
    "l_shoulder_yaw", "l_elbow",       "r_shoulder_pitch", "r_shoulder_roll",  "r_shoulder_yaw",
    "r_elbow",        "l_hip_pitch",   "l_hip_roll",       "l_hip_yaw",        "l_knee",
    "l_ankle_pitch",  "l_ankle_roll",  "r_hip_pitch",      "r_hip_roll",       "r_hip_yaw",
    "r_knee",         "r_ankle_pitch", "r_ankle_roll"};

// Foot rectangle documented in robots/lynx/README.md, in the sole frame.
constexpr double kFootHalfLength = 0.08;
constexpr double kFootHalfWidth = 0.04;

constexpr double kEps = 1e-9;

using Mat3 = std::array<std::array<double, 3>, 3>;

urdf::Vector3 Add(const urdf::Vector3& a, const urdf::Vector3& b) {
  return urdf::Vector3(a.x + b.x, a.y + b.y, a.z + b.z);
}

Mat3 ToMatrix(const urdf::Rotation& q) {
  Mat3 m{};
  const urdf::Vector3 ex = q * urdf::Vector3(1, 0, 0);
  const urdf::Vector3 ey = q * urdf::Vector3(0, 1, 0);
  const urdf::Vector3 ez = q * urdf::Vector3(0, 0, 1);
  const urdf::Vector3 cols[3] = {ex, ey, ez};
  for (int c = 0; c < 3; ++c) {
    m[0][c] = cols[c].x;
    m[1][c] = cols[c].y;
    m[2][c] = cols[c].z;
  }
  return m;
}

urdf::Pose Compose(const urdf::Pose& a, const urdf::Pose& b) {
  urdf::Pose c;
  c.position = Add(a.position, a.rotation * b.position);
  c.rotation = a.rotation * b.rotation;
  c.rotation.normalize();
  return c;
}

urdf::Rotation AxisAngle(const urdf::Vector3& axis, double angle) {
  const double n = std::sqrt(axis.x * axis.x + axis.y * axis.y + axis.z * axis.z);
  const double s = std::sin(angle / 2.0) / n;
  return urdf::Rotation(axis.x * s, axis.y * s, axis.z * s, std::cos(angle / 2.0));
}

// World poses of all links, with root_link at the identity.
std::map<std::string, urdf::Pose> ForwardKinematics(const urdf::ModelInterface& model,
                                                    const std::map<std::string, double>& q) {
  std::map<std::string, urdf::Pose> poses;
  std::vector<urdf::LinkConstSharedPtr> stack = {model.getRoot()};
  poses[model.getRoot()->name] = urdf::Pose();
  while (!stack.empty()) {
    const urdf::LinkConstSharedPtr link = stack.back();
    stack.pop_back();
    for (const urdf::JointSharedPtr& joint : link->child_joints) {
      urdf::Pose motion;
      const auto it = q.find(joint->name);
      if (it != q.end()) {
        motion.rotation = AxisAngle(joint->axis, it->second);
      }
      poses[joint->child_link_name] =
          Compose(Compose(poses.at(link->name), joint->parent_to_joint_origin_transform), motion);
      stack.push_back(model.getLink(joint->child_link_name));
    }
  }
  return poses;
}

// Lowest and highest world z of a geometry placed at the world pose `pose`.
std::pair<double, double> ZRange(const urdf::Geometry& g, const urdf::Pose& pose) {
  const Mat3 r = ToMatrix(pose.rotation);
  double half = 0.0;
  switch (g.type) {
    case urdf::Geometry::SPHERE:
      half = static_cast<const urdf::Sphere&>(g).radius;
      break;
    case urdf::Geometry::BOX: {
      const urdf::Vector3& d = static_cast<const urdf::Box&>(g).dim;
      half = 0.5 * (std::abs(r[2][0]) * d.x + std::abs(r[2][1]) * d.y + std::abs(r[2][2]) * d.z);
      break;
    }
    case urdf::Geometry::CYLINDER: {
      const auto& c = static_cast<const urdf::Cylinder&>(g);
      const double az = std::min(1.0, std::abs(r[2][2]));  // world z of the cylinder axis
      half = 0.5 * c.length * az + c.radius * std::sqrt(1.0 - az * az);
      break;
    }
    default:
      ADD_FAILURE() << "lynx must use only boxes, cylinders and spheres";
  }
  return {pose.position.z - half, pose.position.z + half};
}

// Eigenvalues of a symmetric 3x3 matrix (cyclic Jacobi), ascending.
std::array<double, 3> SymmetricEigenvalues(Mat3 a) {
  for (int sweep = 0; sweep < 50; ++sweep) {
    const double off = a[0][1] * a[0][1] + a[0][2] * a[0][2] + a[1][2] * a[1][2];
    if (off < 1e-30) break;
    for (int p = 0; p < 2; ++p) {
      for (int r = p + 1; r < 3; ++r) {
        if (a[p][r] == 0.0) continue;
        const double theta = (a[r][r] - a[p][p]) / (2.0 * a[p][r]);
        const double t =
            (theta >= 0 ? 1.0 : -1.0) / (std::abs(theta) + std::sqrt(theta * theta + 1.0));
        const double c = 1.0 / std::sqrt(t * t + 1.0);
        const double s = t * c;
        for (int k = 0; k < 3; ++k) {  // A <- A J
          const double akp = a[k][p], akr = a[k][r];
          a[k][p] = c * akp - s * akr;
          a[k][r] = s * akp + c * akr;
        }
        for (int k = 0; k < 3; ++k) {  // A <- J^T A
          const double apk = a[p][k], ark = a[r][k];
          a[p][k] = c * apk - s * ark;
          a[r][k] = s * apk + c * ark;
        }
      }
    }
  }
  std::array<double, 3> ev = {a[0][0], a[1][1], a[2][2]};
  std::sort(ev.begin(), ev.end());
  return ev;
}

// Joint values: all zero except `nonzero`, which uses names without the l_/r_
// prefix and applies to both sides.
std::map<std::string, double> Posture(const std::map<std::string, double>& nonzero) {
  std::map<std::string, double> q;
  for (const std::string& name : kControlledJoints) {
    const std::string base =
        (name.rfind("l_", 0) == 0 || name.rfind("r_", 0) == 0) ? name.substr(2) : name;
    const auto it = nonzero.find(base);
    q[name] = it == nonzero.end() ? 0.0 : it->second;
  }
  return q;
}

void ExpectIdentity(const urdf::Rotation& r, const std::string& what) {
  const Mat3 m = ToMatrix(r);
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) {
      EXPECT_NEAR(m[i][j], i == j ? 1.0 : 0.0, 1e-9) << what << " rotation entry " << i << j;
    }
  }
}

class LynxUrdf : public ::testing::Test {
 protected:
  static void SetUpTestSuite() { model_ = urdf::parseURDFFile(LYNX_URDF_PATH); }
  static void TearDownTestSuite() { model_.reset(); }
  void SetUp() override { ASSERT_TRUE(model_) << "cannot parse " << LYNX_URDF_PATH; }

  // Links of the subtree starting at `link` (inclusive).
  static std::set<std::string> Subtree(const std::string& link) {
    std::set<std::string> out;
    std::vector<std::string> stack = {link};
    while (!stack.empty()) {
      const std::string name = stack.back();
      stack.pop_back();
      out.insert(name);
      for (const auto& child : model_->getLink(name)->child_links) stack.push_back(child->name);
    }
    return out;
  }

  static double Mass(const std::set<std::string>& links) {
    double m = 0.0;
    for (const std::string& name : links) {
      const auto& inertial = model_->getLink(name)->inertial;
      if (inertial) m += inertial->mass;
    }
    return m;
  }

  static urdf::ModelInterfaceSharedPtr model_;
};

urdf::ModelInterfaceSharedPtr LynxUrdf::model_;

TEST_F(LynxUrdf, ParsesWithRootLinkAsFloatingBase) {
  EXPECT_EQ(model_->getName(), "lynx");
  ASSERT_TRUE(model_->getRoot());
  EXPECT_EQ(model_->getRoot()->name, "root_link");
}

TEST_F(LynxUrdf, ExactlyTheControlledJointsAreRevoluteWithLimits) {
  std::set<std::string> expected(kControlledJoints.begin(), kControlledJoints.end());
  ASSERT_EQ(expected.size(), 23u);
  std::set<std::string> movable;
  for (const auto& [name, joint] : model_->joints_) {
    if (joint->type != urdf::Joint::FIXED) movable.insert(name);
  }
  EXPECT_EQ(movable, expected);
  for (const std::string& name : kControlledJoints) {
    const urdf::JointConstSharedPtr joint = model_->getJoint(name);
    ASSERT_TRUE(joint) << name;
    EXPECT_EQ(joint->type, urdf::Joint::REVOLUTE) << name;
    ASSERT_TRUE(joint->limits) << name;
    EXPECT_LT(joint->limits->lower, joint->limits->upper) << name;
    EXPECT_GT(joint->limits->velocity, 0.0) << name;
    EXPECT_GT(joint->limits->effort, 0.0) << name;
    // The zero pose is the documented nominal pose, so it must be admissible.
    EXPECT_LE(joint->limits->lower, 0.0) << name;
    EXPECT_GE(joint->limits->upper, 0.0) << name;
    const urdf::Vector3& a = joint->axis;
    EXPECT_NEAR(a.x * a.x + a.y * a.y + a.z * a.z, 1.0, kEps) << name;
  }
}

TEST_F(LynxUrdf, KneesBendOneWayAndArmsStayOutOfTheTorso) {
  for (const char* side : {"l_", "r_"}) {
    const auto knee = model_->getJoint(std::string(side) + "knee");
    EXPECT_EQ(knee->limits->upper, 0.0) << "knees bend only to negative angles";
    EXPECT_LT(knee->limits->lower, -1.5);
    EXPECT_GE(model_->getJoint(std::string(side) + "shoulder_roll")->limits->lower, 0.0);
    EXPECT_GE(model_->getJoint(std::string(side) + "elbow")->limits->lower, 0.0);
  }
}

TEST_F(LynxUrdf, RequiredFramesExist) {
  for (const char* name : {"root_link", "l_sole", "r_sole", "neck_2", "head"}) {
    EXPECT_TRUE(model_->getLink(name)) << name;
  }
  for (const char* name : {"l_sole", "r_sole", "neck_2"}) {
    const auto link = model_->getLink(name);
    ASSERT_TRUE(link && link->parent_joint) << name;
    EXPECT_EQ(link->parent_joint->type, urdf::Joint::FIXED) << name;
  }
  EXPECT_EQ(model_->getLink("l_sole")->getParent()->name, "l_foot");
  EXPECT_EQ(model_->getLink("r_sole")->getParent()->name, "r_foot");
  // neck_2 is on the upper body: downstream of the torso joints.
  EXPECT_EQ(Subtree("chest").count("neck_2"), 1u);
  EXPECT_EQ(Subtree("chest").count("head"), 1u);
}

TEST_F(LynxUrdf, TotalMassAndHumanLikeDistribution) {
  std::set<std::string> all;
  for (const auto& [name, link] : model_->links_) all.insert(name);
  const double total = Mass(all);
  EXPECT_GE(total, 25.0);
  EXPECT_LE(total, 35.0);
  double legs = 0.0, arms = 0.0;
  for (const char* side : {"l_", "r_"}) {
    legs += Mass(Subtree(model_->getJoint(std::string(side) + "hip_pitch")->child_link_name));
    arms += Mass(Subtree(model_->getJoint(std::string(side) + "shoulder_pitch")->child_link_name));
  }
  const double torso_head = total - legs - arms;
  EXPECT_NEAR(legs / total, 1.0 / 3.0, 0.08);
  EXPECT_NEAR(torso_head / total, 0.5, 0.08);
}

TEST_F(LynxUrdf, InertiasArePhysicallyConsistent) {
  int bodies = 0;
  for (const auto& [name, link] : model_->links_) {
    if (!link->inertial) continue;  // pure frames (soles, neck_2)
    ++bodies;
    const urdf::Inertial& in = *link->inertial;
    EXPECT_GT(in.mass, 0.0) << name;
    const Mat3 inertia = {
        {{in.ixx, in.ixy, in.ixz}, {in.ixy, in.iyy, in.iyz}, {in.ixz, in.iyz, in.izz}}};
    const std::array<double, 3> ev = SymmetricEigenvalues(inertia);
    const double scale = ev[2];
    EXPECT_GT(ev[0], 0.0) << name << ": inertia not positive definite";
    EXPECT_GE(ev[0] + ev[1], ev[2] - 1e-12 * scale) << name << ": triangle inequality";
    // Diagonal form of the same conditions, in the link's own axes.
    EXPECT_GE(in.ixx + in.iyy, in.izz - 1e-12 * scale) << name;
    EXPECT_GE(in.iyy + in.izz, in.ixx - 1e-12 * scale) << name;
    EXPECT_GE(in.izz + in.ixx, in.iyy - 1e-12 * scale) << name;
    // Every body with mass has geometry to collide with.
    EXPECT_FALSE(link->collision_array.empty()) << name;
    EXPECT_FALSE(link->visual_array.empty()) << name;
  }
  EXPECT_GT(bodies, 20);
}

TEST_F(LynxUrdf, StandingHeightFromSoleToTopOfHead) {
  const auto poses = ForwardKinematics(*model_, Posture({}));
  const double sole_z = poses.at("l_sole").position.z;
  double head_top = -1e9, overall_top = -1e9, overall_bottom = 1e9;
  for (const auto& [name, link] : model_->links_) {
    for (const auto& visual : link->visual_array) {
      const auto [lo, hi] = ZRange(*visual->geometry, Compose(poses.at(name), visual->origin));
      overall_top = std::max(overall_top, hi);
      overall_bottom = std::min(overall_bottom, lo);
      if (name == "head") head_top = std::max(head_top, hi);
    }
  }
  const double height = head_top - sole_z;
  EXPECT_GE(height, 0.9);
  EXPECT_LE(height, 1.1);
  EXPECT_NEAR(head_top, overall_top, kEps) << "the head is the highest point";
  EXPECT_NEAR(overall_bottom, sole_z, kEps) << "nothing reaches below the soles";
  // The head is above the root link, i.e. the robot stands upright.
  EXPECT_GT(poses.at("head").position.z, poses.at("root_link").position.z + 0.3);
}

TEST_F(LynxUrdf, SolesFlatAndLevelInZeroPose) {
  const auto poses = ForwardKinematics(*model_, Posture({}));
  const urdf::Pose& l = poses.at("l_sole");
  const urdf::Pose& r = poses.at("r_sole");
  ExpectIdentity(l.rotation, "l_sole");
  ExpectIdentity(r.rotation, "r_sole");
  EXPECT_NEAR(l.position.z, r.position.z, kEps);
  EXPECT_LT(l.position.z, -0.4) << "soles are well below the pelvis";
  // Mirror images, left foot on the +y side of the root.
  EXPECT_NEAR(l.position.x, r.position.x, kEps);
  EXPECT_NEAR(l.position.y, -r.position.y, kEps);
  EXPECT_GT(l.position.y, 0.05);
}

TEST_F(LynxUrdf, FootBoxCornersInSoleFrame) {
  for (const char* side : {"l_", "r_"}) {
    const std::string foot = std::string(side) + "foot";
    const auto link = model_->getLink(foot);
    ASSERT_EQ(link->collision_array.size(), 1u) << foot;
    const auto& collision = *link->collision_array.front();
    ASSERT_EQ(collision.geometry->type, urdf::Geometry::BOX) << foot;
    const urdf::Vector3& dim = static_cast<const urdf::Box&>(*collision.geometry).dim;
    ExpectIdentity(collision.origin.rotation, foot + " box");
    EXPECT_NEAR(dim.x / 2.0, kFootHalfLength, kEps);
    EXPECT_NEAR(dim.y / 2.0, kFootHalfWidth, kEps);
    // The sole frame is at the centre of the bottom face of the foot box.
    const auto sole_joint = model_->getLink(std::string(side) + "sole")->parent_joint;
    const urdf::Pose& sole = sole_joint->parent_to_joint_origin_transform;
    ExpectIdentity(sole.rotation, std::string(side) + "sole in foot");
    EXPECT_NEAR(collision.origin.position.x, sole.position.x, kEps);
    EXPECT_NEAR(collision.origin.position.y, sole.position.y, kEps);
    EXPECT_NEAR(collision.origin.position.z - dim.z / 2.0, sole.position.z, kEps);
  }
}

TEST_F(LynxUrdf, SuggestedWalkingPostureKeepsSolesFlatAndLevel) {
  // Posture documented in robots/lynx/README.md (flat-foot rule:
  // hip_pitch + knee + ankle_pitch = 0).
  const std::map<std::string, double> walking = {{"torso_pitch", 0.1}, {"shoulder_roll", 0.2},
                                                 {"elbow", 0.5},       {"hip_pitch", 0.3},
                                                 {"knee", -0.6},       {"ankle_pitch", 0.3}};
  const auto q = Posture(walking);
  for (const auto& [name, value] : q) {
    const auto joint = model_->getJoint(name);
    EXPECT_GE(value, joint->limits->lower) << name;
    EXPECT_LE(value, joint->limits->upper) << name;
  }
  const auto poses = ForwardKinematics(*model_, q);
  ExpectIdentity(poses.at("l_sole").rotation, "l_sole");
  ExpectIdentity(poses.at("r_sole").rotation, "r_sole");
  EXPECT_NEAR(poses.at("l_sole").position.z, poses.at("r_sole").position.z, kEps);
  // Positive hip pitch swings the thigh forward: the knee is ahead of the hip.
  EXPECT_GT(poses.at("l_shank").position.x, poses.at("l_thigh").position.x + 0.01);
  EXPECT_GT(poses.at("r_shank").position.x, poses.at("r_thigh").position.x + 0.01);
  // Positive torso pitch leans the chest forward.
  EXPECT_GT(poses.at("head").position.x, 0.01);
}

}  // namespace
