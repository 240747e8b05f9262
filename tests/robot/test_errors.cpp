// Bad inputs: each error is a ModelError whose message names the file and the offending name.
#include <gmock/gmock.h>
#include <unistd.h>

#include <cmath>
#include <fstream>
#include <limits>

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

}  // namespace
}  // namespace ocelot::robot::test

namespace ocelot::robot::test {
namespace {

#ifndef NDEBUG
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
