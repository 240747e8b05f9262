// Bad inputs: each error is a ModelError whose message names the file and the offending name.
#include <gmock/gmock.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <utility>
#include <vector>

#include "test_support.hpp"

namespace ocelot::robot::test {
namespace {

using ::testing::AllOf;
using ::testing::HasSubstr;

/// Expects `body` to throw ModelError and returns its message.
template <class F>
std::string errorOf(F&& body) {
  try {
    body();
  } catch (const ModelError& e) {
    return e.what();
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw a non-ModelError: " << e.what();
    return {};
  }
  ADD_FAILURE() << "did not throw";
  return {};
}

std::string writeTemp(const std::string& name, const std::string& text) {
  const std::string path =
      ::testing::TempDir() + "/ocelot_robot_" + std::to_string(getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

const char* kInertial =
    R"(<inertial><mass value="1"/><inertia ixx="1" ixy="0" ixz="0" iyy="1" iyz="0" izz="1"/></inertial>)";

std::string twoLinkUrdf(const std::string& joint_type, bool with_mass = true) {
  const std::string inertial = with_mass ? kInertial : "";
  return "<robot name=\"t\"><link name=\"a\">" + inertial + "</link><link name=\"b\">" + inertial +
         "</link><joint name=\"j\" type=\"" + joint_type +
         "\"><parent link=\"a\"/><child link=\"b\"/><axis xyz=\"0 0 1\"/>"
         "<limit lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"1\"/></joint></robot>";
}

TEST(Errors, MissingFile) {
  ModelOptions o;
  o.urdf_path = "/nonexistent/dir/robot.urdf";
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr("/nonexistent/dir/robot.urdf"), HasSubstr("cannot open")));
}

TEST(Errors, MalformedUrdf) {
  ModelOptions o;
  o.urdf_path = writeTemp("malformed.urdf", "<robot name=\"x\"><link name=\"a\">");
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr(o.urdf_path), HasSubstr("malformed")));
  o.urdf_path = writeTemp("not_urdf.urdf", "this is not xml at all");
  EXPECT_THAT(errorOf([&] { loadModel(o); }), HasSubstr("malformed"));
}

TEST(Errors, UnknownNamesListCloseMatches) {
  ModelOptions o = branchyOptions();
  o.joints.push_back("arm_sllide");
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr("unknown joint 'arm_sllide'"), HasSubstr("close matches"),
                    HasSubstr("'arm_slide'"), HasSubstr(branchyPath())));

  o = branchyOptions("trunkk");
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr("unknown base link 'trunkk'"), HasSubstr("'trunk'")));

  o = branchyOptions();
  o.frames = {"sole", "soel"};
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr("unknown frame 'soel'"), HasSubstr("'sole'")));

  const auto model = loadModel(branchyOptions());
  EXPECT_THAT(errorOf([&] { model->frameIndex("arm_tpi"); }),
              AllOf(HasSubstr("unknown frame 'arm_tpi'"), HasSubstr("'arm_tip'"),
                    HasSubstr(branchyPath())));
  EXPECT_THAT(errorOf([&] { model->jointIndex("leg_lock"); }),
              AllOf(HasSubstr("'leg_lock' is not a controlled joint"), HasSubstr("'leg_1'")));
  EXPECT_THAT(errorOf([&] { model->frameIndex("zzzzzzzzzzzzzzzzz"); }),
              HasSubstr("no close match"));
}

TEST(Errors, FixedOrUnsupportedControlledJoint) {
  ModelOptions o = branchyOptions();
  o.joints.push_back("sole_fixed");
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr("'sole_fixed'"), HasSubstr("is fixed"), HasSubstr(branchyPath())));

  for (const std::string type : {"floating", "planar"}) {
    o = ModelOptions();
    o.urdf_path = writeTemp(type + ".urdf", twoLinkUrdf(type));
    o.joints = {"j"};
    EXPECT_THAT(errorOf([&] { loadModel(o); }),
                AllOf(HasSubstr("'j'"), HasSubstr("unsupported type '" + type + "'"),
                      HasSubstr("supported: revolute, continuous"), HasSubstr(o.urdf_path)));
    o.joints.clear();  // not controlled: still unsupported inside the tree
    EXPECT_THAT(errorOf([&] { loadModel(o); }), HasSubstr("unsupported type '" + type + "'"));
  }
}

TEST(Errors, ContinuousJointIsRevoluteWithoutLimits) {
  ModelOptions o;
  o.urdf_path = writeTemp("continuous.urdf", twoLinkUrdf("continuous"));
  o.joints = {"j"};
  const auto model = loadModel(o);
  EXPECT_EQ(model->jointLowerLimits()[0], -std::numeric_limits<double>::infinity());
  EXPECT_EQ(model->jointUpperLimits()[0], std::numeric_limits<double>::infinity());
}

TEST(Errors, BadLockedJointAndDuplicates) {
  ModelOptions o = branchyOptions();
  o.locked_joint_positions["leg_1"] = 0.1;
  EXPECT_THAT(
      errorOf([&] { loadModel(o); }),
      AllOf(HasSubstr("'leg_1'"), HasSubstr("both controlled and in locked_joint_positions")));
  o = branchyOptions();
  o.locked_joint_positions["leg_lok"] = 0.1;
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr("unknown joint 'leg_lok'"), HasSubstr("'leg_lock'")));
  o = branchyOptions();
  o.locked_joint_positions["sole_fixed"] = 0.1;
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              HasSubstr("'sole_fixed' in locked_joint_positions is fixed"));
  o = branchyOptions();
  o.joints.push_back("arm_1");
  EXPECT_THAT(errorOf([&] { loadModel(o); }), HasSubstr("'arm_1' is listed twice"));
}

TEST(Errors, ZeroTotalMass) {
  ModelOptions o;
  o.urdf_path = writeTemp("massless.urdf", twoLinkUrdf("revolute", false));
  o.joints = {"j"};
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr("total mass is zero"), HasSubstr(o.urdf_path)));
}

TEST(Errors, NonFiniteInputsAreNamed) {
  const auto model = loadModel(branchyOptions());
  Data data(*model);
  Eigen::VectorXd q =
      Eigen::Map<const Eigen::VectorXd>(model->neutralConfiguration().data(), model->nq());
  q[7 + model->jointIndex("arm_2")] = std::nan("");
  EXPECT_THAT(errorOf([&] { computeKinematics(*model, data, q); }),
              AllOf(HasSubstr("q[" + std::to_string(7 + model->jointIndex("arm_2")) + "]"),
                    HasSubstr("joint 'arm_2'"), HasSubstr("NaN")));
  q[7 + model->jointIndex("arm_2")] = 0.0;
  q[4] = std::numeric_limits<double>::infinity();
  EXPECT_THAT(errorOf([&] { computeKinematics(*model, data, q); }),
              AllOf(HasSubstr("q[4] (base quaternion) is infinite")));
  q[4] = 0.0;
  computeKinematics(*model, data, q);
  computeCentroidal(*model, data);
  Eigen::VectorXd nu = Eigen::VectorXd::Zero(model->nv());
  nu[1] = std::nan("");
  EXPECT_THAT(errorOf([&] { computeMomentum(*model, data, nu); }),
              HasSubstr("nu[1] (base linear velocity) is NaN"));
}

TEST(Errors, SizeMismatchSaysExpectedAndGot) {
  const auto model = loadModel(branchyOptions());
  Data data(*model);
  EXPECT_THAT(errorOf([&] { computeKinematics(*model, data, Eigen::VectorXd::Zero(5)); }),
              AllOf(HasSubstr("expected 15 x 1"), HasSubstr("got 5 x 1"), HasSubstr("hint")));
  computeKinematics(
      *model, data,
      Eigen::Map<const Eigen::VectorXd>(model->neutralConfiguration().data(), model->nq()));
  Eigen::MatrixXd J(3, 14);
  EXPECT_THAT(errorOf([&] { framePositionJacobian(*model, data, 0, Eigen::Vector3d::Zero(), J); }),
              AllOf(HasSubstr("framePositionJacobian"), HasSubstr("expected 3 x 15"),
                    HasSubstr("got 3 x 14")));
  EXPECT_THAT(errorOf([&] { framePosition(*model, data, 999); }),
              HasSubstr("frame index 999 out of range"));
}

// ---------------------------------------------------------------- malformed robot models

/// A URDF of links a, b, c, ... with the given <inertial> (or none) and joints as XML.
std::string urdfOf(const std::vector<std::string>& links, const std::string& joints,
                   const std::string& inertial = kInertial) {
  std::string text = "<robot name=\"t\">";
  for (const auto& l : links) text += "<link name=\"" + l + "\">" + inertial + "</link>";
  return text + joints + "</robot>";
}

std::string joint(const std::string& name, const std::string& type, const std::string& parent,
                  const std::string& child, const std::string& limit = "") {
  return "<joint name=\"" + name + "\" type=\"" + type + "\"><parent link=\"" + parent +
         "\"/><child link=\"" + child + "\"/><axis xyz=\"0 0 1\"/>" + limit + "</joint>";
}

std::string loadError(const std::string& file, const std::string& urdf,
                      std::vector<std::string> joints = {}) {
  ModelOptions o;
  o.urdf_path = writeTemp(file, urdf);
  o.joints = std::move(joints);
  return errorOf([&] { loadModel(o); });
}

// A link with two parent joints made the traversal recurse without end (SIGSEGV).
TEST(BadModels, LinkWithTwoParentsIsRefusedNamingBothJoints) {
  const std::string urdf =
      urdfOf({"a", "b", "c"}, joint("j_ac", "fixed", "a", "c") + joint("j_bc", "fixed", "b", "c") +
                                  joint("j_ab", "fixed", "a", "b"));
  EXPECT_THAT(loadError("two_parents.urdf", urdf),
              AllOf(HasSubstr("link 'c' has two parent joints"), HasSubstr("'j_ac'"),
                    HasSubstr("'j_bc'"), HasSubstr("two_parents.urdf")));
}

TEST(BadModels, CyclesAndSelfLoopsAreRefused) {
  // a <-> b form a loop that urdfdom accepts beside the root r.
  EXPECT_THAT(loadError("cycle.urdf", urdfOf({"r", "a", "b"}, joint("j1", "fixed", "a", "b") +
                                                                  joint("j2", "fixed", "b", "a"))),
              AllOf(HasSubstr("is not connected to the base link 'r'"), HasSubstr("cycle")));
  EXPECT_THAT(loadError("self.urdf", urdfOf({"a", "b"}, joint("j1", "fixed", "a", "b") +
                                                            joint("j2", "fixed", "b", "b"))),
              HasSubstr("joint 'j2' connects link 'b' to itself"));
}

TEST(BadModels, TooDeepATreeIsRefusedNotOverflowingTheStack) {
  std::vector<std::string> links;
  std::string joints;
  for (int i = 0; i <= 5000; ++i) {
    links.push_back("l" + std::to_string(i));
    if (i > 0) joints += joint("j" + std::to_string(i), "fixed", links[i - 1], links[i]);
  }
  EXPECT_THAT(loadError("deep.urdf", urdfOf(links, joints)),
              HasSubstr("more than 1000 links deep"));
}

// urdfdom prints an error for a mass it cannot read and keeps the link with mass 0; the link
// lost its inertia silently.
TEST(BadModels, InertialNeedsAPositiveFiniteMass) {
  for (const std::string mass : {"heavy", "nan", "inf", "1e400", "0", "-1"}) {
    const std::string inertial = "<inertial><mass value=\"" + mass +
                                 "\"/><inertia ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" "
                                 "iyz=\"0\" izz=\"1\"/></inertial>";
    const std::string urdf = "<robot name=\"t\"><link name=\"a\">" + std::string(kInertial) +
                             "</link><link name=\"b\">" + inertial + "</link>" +
                             joint("j", "fixed", "a", "b") + "</robot>";
    EXPECT_THAT(loadError("mass.urdf", urdf),
                AllOf(HasSubstr("link 'b' has the mass"), HasSubstr("positive, finite mass"),
                      HasSubstr("mass.urdf")))
        << "mass " << mass;
  }
}

TEST(BadModels, InertiaMustBeARigidBodys) {
  auto inertia = [](const std::string& values) {
    return "<inertial><mass value=\"1\"/><inertia " + values + "/></inertial>";
  };
  const std::string fixed = joint("j", "fixed", "a", "b");
  // Not positive definite (a zero and a negative moment, an unreadable entry read as 0).
  for (const std::string values :
       {"ixx=\"0\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"",
        "ixx=\"1\" ixy=\"2\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\"",
        "ixx=\"heavy\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"1\""})
    EXPECT_THAT(loadError("inertia.urdf", urdfOf({"a", "b"}, fixed, inertia(values))),
                AllOf(HasSubstr("link 'a'"), HasSubstr("not positive definite")))
        << values;
  // Positive definite, but 1 + 1 < 3.
  EXPECT_THAT(
      loadError("triangle.urdf",
                urdfOf({"a", "b"}, fixed,
                       inertia("ixx=\"1\" ixy=\"0\" ixz=\"0\" iyy=\"1\" iyz=\"0\" izz=\"3\""))),
      AllOf(HasSubstr("link 'a'"), HasSubstr("no rigid body has"), HasSubstr("1, 1, 3")));
  // A link without <inertial> is massless, and legal.
  ModelOptions o;
  o.urdf_path = writeTemp("massless_link.urdf",
                          "<robot name=\"t\"><link name=\"a\">" + std::string(kInertial) +
                              "</link><link name=\"b\"/>" + fixed + "</robot>");
  EXPECT_DOUBLE_EQ(loadModel(o)->mass(), 1.0);
}

TEST(BadModels, ControlledJointsNeedPositiveVelocityAndEffortLimits) {
  for (const auto& [limit, what] : std::vector<std::pair<std::string, std::string>>{
           {"lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"0\"", "velocity limit 0"},
           {"lower=\"-1\" upper=\"1\" effort=\"1\" velocity=\"-2\"", "velocity limit -2"},
           {"lower=\"-1\" upper=\"1\" effort=\"0\" velocity=\"1\"", "effort limit 0"},
           {"lower=\"1\" upper=\"-1\" effort=\"1\" velocity=\"1\"", "position limits [1, -1]"}}) {
    const std::string urdf =
        urdfOf({"a", "b"}, joint("j", "revolute", "a", "b", "<limit " + limit + "/>"));
    EXPECT_THAT(loadError("limits.urdf", urdf, {"j"}),
                AllOf(HasSubstr("controlled joint 'j'"), HasSubstr(what)))
        << limit;
  }
  // A continuous joint may have no <limit>: unbounded.
  ModelOptions o;
  o.urdf_path =
      writeTemp("continuous_free.urdf", urdfOf({"a", "b"}, joint("j", "continuous", "a", "b")));
  o.joints = {"j"};
  EXPECT_EQ(loadModel(o)->jointVelocityLimits()[0], std::numeric_limits<double>::infinity());
}

TEST(BadModels, DevicesAreRefusedNotReadForever) {
  ModelOptions o;
  o.urdf_path = "/dev/zero";
  EXPECT_THAT(errorOf([&] { loadModel(o); }),
              AllOf(HasSubstr("/dev/zero"), HasSubstr("character device")));
}

}  // namespace
}  // namespace ocelot::robot::test

namespace ocelot::robot::test {
namespace {

#if !defined(NDEBUG) || defined(OCELOT_ROBOT_ASSERTIONS)
TEST(CallOrderDeathTest, QueriesBeforeTheirStageAssertInDebugBuilds) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const auto model = loadModel(branchyOptions());
  const Eigen::VectorXd q =
      Eigen::Map<const Eigen::VectorXd>(model->neutralConfiguration().data(), model->nq());
  EXPECT_DEATH(
      {
        Data data(*model);
        framePosition(*model, data, 0);
      },
      "computeKinematics");
  EXPECT_DEATH(
      {
        Data data(*model);
        computeKinematics(*model, data, q);
        centerOfMass(*model, data);
      },
      "computeCentroidal");
  EXPECT_DEATH(
      {
        Data data(*model);
        computeKinematics(*model, data, q);
        computeCentroidal(*model, data);
        computeMomentum(*model, data, Eigen::VectorXd::Zero(model->nv()));
        computeKinematics(*model, data, q);  // new q: momentum is stale
        Eigen::VectorXd h(6);
        centroidalMomentum(*model, data, h);
      },
      "computeMomentum");
  const auto other = loadModel(branchyOptions("sole"));
  EXPECT_DEATH(
      {
        Data data(*other);
        computeKinematics(*model, data, q);
      },
      "another Model");
}
#endif

}  // namespace
}  // namespace ocelot::robot::test
