// Values against references: the real iCub model (read by path, never copied), the bundled
// lynx humanoid, and an independent direct-sum computation of CoM and momentum over the URDF
// links with its own forward kinematics written on urdfdom.
#include <urdf_parser/urdf_parser.h>

#include <map>

#include "test_support.hpp"

namespace ocelot::robot::test {
namespace {

using Eigen::Matrix3d;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

VectorXd neutral(const Model& m) {
  const auto q = m.neutralConfiguration();
  return Eigen::Map<const VectorXd>(q.data(), static_cast<Eigen::Index>(q.size()));
}

// ------------------------------------------------------------------------------ iCub
TEST(ICub, MassSolesAndCenterOfMassInZeroConfiguration) {
  const ModelOptions o = icubOptions();
  if (!fileExists(o.urdf_path))
    GTEST_SKIP() << "iCub model not found at " << o.urdf_path << " (set OCELOT_ICUB_URDF)";
  const auto model = loadModel(o);
  EXPECT_EQ(model->numJoints(), 23);
  EXPECT_EQ(model->nq(), 30);
  EXPECT_EQ(model->nv(), 29);
  EXPECT_NEAR(model->mass(), 33.06, 0.01);

  Data data(*model);
  computeKinematics(*model, data, neutral(*model));
  computeCentroidal(*model, data);
  const Vector3d root = framePosition(*model, data, model->frameIndex("root_link"));
  const Vector3d l = framePosition(*model, data, model->frameIndex("l_sole"));
  const Vector3d r = framePosition(*model, data, model->frameIndex("r_sole"));
  EXPECT_NEAR(l.z() - root.z(), -0.6194, 1e-4);
  EXPECT_NEAR(r.z() - root.z(), -0.6194, 1e-4);
  EXPECT_NEAR(centerOfMass(*model, data).z() - l.z(), 0.5427, 1e-4);
  EXPECT_NEAR(centerOfMass(*model, data).z() - r.z(), 0.5427, 1e-4);
  // root_link x points backward: the soles have yaw pi relative to it.
  const Matrix3d Rl = frameRotation(*model, data, model->frameIndex("l_sole"));
  EXPECT_NEAR(Rl(0, 0), -1.0, 1e-6);
}

// ------------------------------------------------------------------------------ lynx
TEST(Lynx, SolesFlatAndLevelInNominalPose) {
  ModelOptions o;
  o.urdf_path = lynxPath();
  if (!fileExists(o.urdf_path)) GTEST_SKIP() << "lynx model not found at " << o.urdf_path;
  o.base_link = "root_link";
  o.joints = icubJoints();  // lynx uses iCub's joint names
  o.frames = {"l_sole", "r_sole", "neck_2"};
  const auto model = loadModel(o);
  Data data(*model);
  // Nominal pose per robots/lynx/README.md: all joints 0 (standing upright, soles flat).
  computeKinematics(*model, data, neutral(*model));
  computeCentroidal(*model, data);
  const FrameIndex ls = model->frameIndex("l_sole"), rs = model->frameIndex("r_sole");
  for (FrameIndex f : {ls, rs}) {
    const Vector3d z = frameRotation(*model, data, f).col(2);
    EXPECT_LT((z - Vector3d::UnitZ()).norm(), 1e-6) << model->frameName(f) << " not flat";
  }
  const Vector3d l = framePosition(*model, data, ls), r = framePosition(*model, data, rs);
  EXPECT_NEAR(l.z(), r.z(), 1e-6);
  // README figures (given to the millimetre): root 0.530 above the soles, CoM 0.541.
  const Vector3d root = framePosition(*model, data, model->frameIndex("root_link"));
  EXPECT_NEAR(root.z() - l.z(), 0.530, 1e-3);
  EXPECT_NEAR(centerOfMass(*model, data).z() - l.z(), 0.541, 1e-3);
}

// ------------------------------------------------------------- independent computation
/// Link poses by a direct recursion over the URDF from its root (which must be the base),
/// with unit quaternion; written independently of the library.
struct LinkPose {
  Matrix3d R;
  Vector3d p;
};

Matrix3d toMatrix(const urdf::Rotation& r) {
  double x, y, z, w;
  r.getQuaternion(x, y, z, w);
  return Eigen::Quaterniond(w, x, y, z).normalized().toRotationMatrix();
}

void recurse(const urdf::ModelInterface& u, const urdf::Link& link, const LinkPose& pose,
             const std::map<std::string, double>& values, std::map<std::string, LinkPose>& out) {
  out[link.name] = pose;
  for (const auto& joint : link.child_joints) {
    const auto& o = joint->parent_to_joint_origin_transform;
    LinkPose child{pose.R * toMatrix(o.rotation),
                   pose.p + pose.R * Vector3d(o.position.x, o.position.y, o.position.z)};
    const Vector3d axis = Vector3d(joint->axis.x, joint->axis.y, joint->axis.z).normalized();
    auto it = values.find(joint->name);
    const double value = it == values.end() ? 0.0 : it->second;
    if (joint->type == urdf::Joint::PRISMATIC)
      child.p += child.R * axis * value;
    else if (joint->type != urdf::Joint::FIXED)
      child.R = child.R * Eigen::AngleAxisd(value, axis).toRotationMatrix();
    recurse(u, *u.getLink(joint->child_link_name), child, values, out);
  }
}

std::map<std::string, LinkPose> directKinematics(const urdf::ModelInterface& u,
                                                 const ModelOptions& o, const VectorXd& q) {
  std::map<std::string, double> values = o.locked_joint_positions;
  for (std::size_t j = 0; j < o.joints.size(); ++j) values[o.joints[j]] = q[7 + j];
  const Eigen::Quaterniond rho(q[3], q[4], q[5], q[6]);
  std::map<std::string, LinkPose> out;
  recurse(u, *u.getRoot(), {rho.normalized().toRotationMatrix(), q.head<3>()}, values, out);
  return out;
}

struct LinkMass {
  std::string link;
  double m;
  Vector3d c;  // CoM in the link frame
  Matrix3d R;  // inertial frame in the link frame
  Matrix3d I;  // inertia about the CoM, inertial frame
};

std::vector<LinkMass> linkMasses(const urdf::ModelInterface& u) {
  std::vector<LinkMass> out;
  for (const auto& [name, link] : u.links_) {
    if (!link->inertial) continue;
    const auto& in = *link->inertial;
    Matrix3d I;
    I << in.ixx, in.ixy, in.ixz, in.ixy, in.iyy, in.iyz, in.ixz, in.iyz, in.izz;
    out.push_back({name, in.mass,
                   Vector3d(in.origin.position.x, in.origin.position.y, in.origin.position.z),
                   toMatrix(in.origin.rotation), I});
  }
  return out;
}

void checkAgainstDirectSum(const ModelOptions& o) {
  if (!fileExists(o.urdf_path)) GTEST_SKIP() << "model file not found: " << o.urdf_path;
  const auto model = loadModel(o);
  const auto urdf = urdf::parseURDFFile(o.urdf_path);
  ASSERT_TRUE(urdf);
  ASSERT_EQ(urdf->getRoot()->name, model->baseLink()) << "direct recursion starts at the base";
  const auto masses = linkMasses(*urdf);
  Data data(*model);
  SeededRng rng;
  for (int trial = 0; trial < 4; ++trial) {
    const VectorXd q = rng.configuration(*model);
    const VectorXd nu = rng.uniformVector(model->nv(), -1.0, 1.0);
    computeKinematics(*model, data, q);
    computeCentroidal(*model, data);
    computeMomentum(*model, data, nu);

    // CoM: sum m_k c_k / m.
    const auto poses = directKinematics(*urdf, o, q);
    double mass = 0.0;
    Vector3d mc = Vector3d::Zero();
    for (const auto& l : masses) {
      const LinkPose& p = poses.at(l.link);
      mass += l.m;
      mc += l.m * (p.p + p.R * l.c);
    }
    const Vector3d c = mc / mass;
    EXPECT_NEAR(mass, model->mass(), 1e-12);
    EXPECT_LT((centerOfMass(*model, data) - c).norm(), 1e-12) << "seed " << rng.seed();

    // Momentum: sum I_k omega_k + m_k (c_k - c) x cdot_k with cdot_k, omega_k by central
    // differences along q(t) = q0 + t qdot(nu).
    const double h = 1e-6;
    const VectorXd qd = configurationRate(q, nu);
    const auto plus = directKinematics(*urdf, o, q + h * qd);
    const auto minus = directKinematics(*urdf, o, q - h * qd);
    Vector3d lin = Vector3d::Zero(), ang = Vector3d::Zero();
    for (const auto& l : masses) {
      const LinkPose &p = poses.at(l.link), &pp = plus.at(l.link), &pm = minus.at(l.link);
      const Vector3d ck = p.p + p.R * l.c;
      const Vector3d cdot = ((pp.p + pp.R * l.c) - (pm.p + pm.R * l.c)) / (2 * h);
      const Matrix3d W = (pp.R - pm.R) / (2 * h) * p.R.transpose();
      const Vector3d omega(0.5 * (W(2, 1) - W(1, 2)), 0.5 * (W(0, 2) - W(2, 0)),
                           0.5 * (W(1, 0) - W(0, 1)));
      const Matrix3d Rw = p.R * l.R;
      lin += l.m * cdot;
      ang += Rw * l.I * Rw.transpose() * omega + l.m * (ck - c).cross(cdot);
    }
    VectorXd hm(6);
    centroidalMomentum(*model, data, hm);
    const double tol = 1e-6 * std::max(1.0, hm.cwiseAbs().maxCoeff());
    EXPECT_LT((hm.head<3>() - lin).cwiseAbs().maxCoeff(), tol) << "seed " << rng.seed();
    EXPECT_LT((hm.tail<3>() - ang).cwiseAbs().maxCoeff(), tol) << "seed " << rng.seed();

    MatrixXd cmm(6, model->nv());
    centroidalMomentumMatrix(*model, data, cmm);
    EXPECT_LT((cmm * nu - hm).cwiseAbs().maxCoeff(), 1e-12);
    // Linear momentum is m times the CoM velocity.
    MatrixXd Jc(3, model->nq());
    centerOfMassJacobian(*model, data, Jc);
    EXPECT_LT((mass * Jc * qd - hm.head<3>()).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(DirectSum, BranchyCenterOfMassAndMomentum) {
  checkAgainstDirectSum(branchyOptions("trunk"));
}

TEST(DirectSum, ICubCenterOfMassAndMomentum) {
  checkAgainstDirectSum(icubOptions());
}

TEST(Rerooting, ValuesDoNotDependOnTheChoiceOfBase) {
  // The same physical configuration described with base trunk and with base sole gives the
  // same frame poses relative to each other and the same CoM relative to the sole.
  const auto a = loadModel(branchyOptions("trunk"));
  const auto b = loadModel(branchyOptions("sole"));
  ASSERT_EQ(a->jointNames(), b->jointNames());
  SeededRng rng;
  const VectorXd qa = rng.configuration(*a);
  Data da(*a), db(*b);
  computeKinematics(*a, da, qa);
  VectorXd qb = neutral(*b);
  qb.tail(b->numJoints()) = qa.tail(a->numJoints());
  computeKinematics(*b, db, qb);
  computeCentroidal(*a, da);
  computeCentroidal(*b, db);
  const FrameIndex sa = a->frameIndex("sole"), sb = b->frameIndex("sole");
  for (const std::string name : {"arm_tip", "trunk", "slider", "arm_wheel"}) {
    const Vector3d pa = relativePosition(*a, da, a->frameIndex(name), Vector3d(0.1, 0.2, 0.3), sa);
    const Vector3d pb = relativePosition(*b, db, b->frameIndex(name), Vector3d(0.1, 0.2, 0.3), sb);
    EXPECT_LT((pa - pb).norm(), 1e-12) << name;
    // With base = sole at the origin, the world is the sole frame.
    EXPECT_LT((framePosition(*b, db, b->frameIndex(name), Vector3d(0.1, 0.2, 0.3)) - pb).norm(),
              1e-12);
    const Matrix3d Ra = relativeRotation(*a, da, a->frameIndex(name), sa);
    EXPECT_LT((Ra - frameRotation(*b, db, b->frameIndex(name))).norm(), 1e-12) << name;
  }
  const Matrix3d Rs = frameRotation(*a, da, sa);
  const Vector3d com_in_sole = Rs.transpose() * (centerOfMass(*a, da) - framePosition(*a, da, sa));
  EXPECT_LT((com_in_sole - centerOfMass(*b, db)).norm(), 1e-12);
  EXPECT_DOUBLE_EQ(a->mass(), b->mass());
}

TEST(LockedJoints, LockedValueIsFoldedIn) {
  // Locking leg_lock at 0.4 equals controlling it and setting 0.4.
  ModelOptions locked = branchyOptions();
  ModelOptions free = branchyOptions();
  free.locked_joint_positions.clear();
  free.joints.push_back("leg_lock");
  const auto a = loadModel(locked), b = loadModel(free);
  SeededRng rng;
  const VectorXd qa = rng.configuration(*a);
  VectorXd qb(b->nq());
  qb << qa, 0.4;
  Data da(*a), db(*b);
  computeKinematics(*a, da, qa);
  computeKinematics(*b, db, qb);
  computeCentroidal(*a, da);
  computeCentroidal(*b, db);
  EXPECT_LT(
      (framePosition(*a, da, a->frameIndex("sole")) - framePosition(*b, db, b->frameIndex("sole")))
          .norm(),
      1e-12);
  EXPECT_LT((centerOfMass(*a, da) - centerOfMass(*b, db)).norm(), 1e-12);
}

}  // namespace
}  // namespace ocelot::robot::test
