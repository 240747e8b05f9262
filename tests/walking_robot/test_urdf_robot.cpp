// urdf_robot: the standing configuration of lynx and iCub, and every bad input.
#include <unistd.h>

#include <Eigen/Geometry>
#include <cmath>
#include <filesystem>

#include "support.hpp"

namespace walking_test {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;
using Eigen::VectorXd;

constexpr double kDeg = M_PI / 180.0;

std::string lynx() {
  return lynxRobotConfig();
}
// A minimal problem around a robot section.
Problem buildRobot(const std::string& robot, const std::string& dir = "") {
  return build(problemConfig(robot, "", {}), dir);
}
// lynx with one line of its config replaced.
std::string lynxWith(const std::string& from, const std::string& to) {
  std::string r = lynx();
  const size_t at = r.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  if (at != std::string::npos) r.replace(at, from.size(), to);
  return r;
}

struct Standing {
  std::shared_ptr<RobotResource> robot;
  std::unique_ptr<robot::Data> data;
  explicit Standing(const Problem& s) : robot(robotOf(s)), data(new robot::Data(*robot->model)) {
    robot::computeKinematics(*robot->model, *data, robot->initial_q);
    robot::computeCentroidal(*robot->model, *data);
  }
  Matrix3d sole(const Foot& f) const {
    return robot::frameRotation(*robot->model, *data, f.frame_index);
  }
  Vector3d point(const Foot& f, int i) const {
    return robot::framePosition(*robot->model, *data, f.frame_index, f.points[i]);
  }
  Matrix3d base() const {
    const VectorXd& q = robot->initial_q;
    return Eigen::Quaterniond(q[3], q[4], q[5], q[6]).toRotationMatrix();
  }
  double tiltDeg(const Foot& f) const { return std::acos(std::min(1.0, sole(f)(2, 2))) / kDeg; }
  // Contact centroid and lowest contact point.
  Vector3d centroid() const {
    Vector3d c = Vector3d::Zero();
    for (const Foot& f : robot->feet)
      for (size_t i = 0; i < f.points.size(); ++i) c += point(f, static_cast<int>(i));
    return c / robot->numPoints();
  }
  double lowest() const {
    double z = 1e9;
    for (const Foot& f : robot->feet)
      for (size_t i = 0; i < f.points.size(); ++i)
        z = std::min(z, point(f, static_cast<int>(i)).z());
    return z;
  }
};

// ---- standing configurations ----------------------------------------------------------------

TEST(UrdfRobot, LynxStandsOnFlatSolesCentredAtTheOrigin) {
  Problem s = buildRobot(lynx());
  Standing st(s);
  const auto& r = *st.robot;
  ASSERT_EQ(r.feet.size(), 2u);
  EXPECT_EQ(r.feet[0].name, "left");
  EXPECT_EQ(r.feet[1].name, "right");
  EXPECT_EQ(r.model->numJoints(), 23);
  EXPECT_NEAR(r.mass(), 30.0, 1e-9);  // robots/lynx/README.md
  // lynx's root x points forward: no yaw.
  EXPECT_LT((st.base() - Matrix3d::Identity()).norm(), 1e-12);
  for (const Foot& f : r.feet) {
    EXPECT_LT((st.sole(f) - Matrix3d::Identity()).norm(), 1e-9) << f.name;
    ASSERT_EQ(f.points.size(), 4u);
  }
  EXPECT_NEAR(st.lowest(), 0.0, 1e-12);
  EXPECT_NEAR(st.centroid().x(), 0.0, 1e-12);
  EXPECT_NEAR(st.centroid().y(), 0.0, 1e-12);
  // README: root 0.5117 m above the soles in the walking posture; sole centres 0.14 apart.
  EXPECT_NEAR(r.initial_q[2], 0.5117, 1e-4);
  for (int i = 0; i < 4; ++i) {
    const double x = i < 2 ? 0.08 : -0.08, dy = i % 2 == 0 ? 0.04 : -0.04;
    EXPECT_LT((st.point(r.feet[0], i) - Vector3d(x, 0.07 + dy, 0)).norm(), 1e-9) << i;
    EXPECT_LT((st.point(r.feet[1], i) - Vector3d(x, -0.07 + dy, 0)).norm(), 1e-9) << i;
  }
  // README: CoM 0.5265 m above the soles, 5.7 mm ahead of the sole centres' midpoint.
  const Vector3d com = robot::centerOfMass(*r.model, *st.data);
  EXPECT_NEAR(com.z(), 0.5265, 1e-4);
  EXPECT_NEAR(com.x(), 0.0057, 1e-4);
  EXPECT_NEAR(com.y(), 0.0, 1e-9);
  EXPECT_EQ(r.guess_translation, Vector3d(0.05, 0, 0));
}

TEST(UrdfRobot, IcubStandsWithYawPiSinceItsRootXPointsBackward) {
  SKIP_WITHOUT_ICUB();
  Problem s = buildRobot(icubRobot(kIcubFlatPosture));
  Standing st(s);
  const auto& r = *st.robot;
  EXPECT_NEAR(r.mass(), 33.06, 0.01);  // robots/README.md
  // Base yaw pi: R = Rz(pi).
  const Matrix3d Rz = Eigen::AngleAxisd(M_PI, Vector3d::UnitZ()).toRotationMatrix();
  EXPECT_LT((st.base() - Rz).norm(), 1e-3) << st.base();
  const double yaw = std::atan2(st.base()(1, 0), st.base()(0, 0));
  EXPECT_NEAR(std::abs(yaw), M_PI, 1e-3);
  for (const Foot& f : r.feet) {
    EXPECT_LT(st.tiltDeg(f), 1.0) << f.name;
    // Soles' x along world x (within a degree).
    EXPECT_GT(st.sole(f).col(0).dot(Vector3d::UnitX()), std::cos(kDeg)) << f.name;
  }
  EXPECT_NEAR(st.lowest(), 0.0, 1e-12);
  EXPECT_NEAR(st.centroid().x(), 0.0, 1e-12);
  EXPECT_NEAR(st.centroid().y(), 0.0, 1e-12);
  // The left foot is on the left (+y) in the world.
  EXPECT_GT(st.point(r.feet[0], 0).y(), st.point(r.feet[1], 0).y());
  // The foot box is 10 mm below the sole frame: the sole frames are 1 cm up.
  EXPECT_NEAR(robot::framePosition(*r.model, *st.data, r.feet[0].frame_index).z(), 0.01, 1e-3);
}

TEST(UrdfRobot, IcubReferencePostureNeedsALevelledBase) {
  SKIP_WITHOUT_ICUB();
  // With a level base, the reference posture's soles are pitched by 13.7 degrees.
  expectErrorContaining<ConfigError>(
      [] { buildRobot(icubRobot(kIcubReferencePosture)); },
      {"key 'initial_posture'", "foot 'left' (l_sole) is tilted by 13.7",
       "foot 'right' (r_sole) is tilted by 13.7", "level_soles"});
  Problem s = buildRobot(icubRobot(kIcubReferencePosture, "  base_orientation: level_soles\n"));
  Standing st(s);
  for (const Foot& f : st.robot->feet) {
    EXPECT_LT(st.tiltDeg(f), 0.1) << f.name;
    EXPECT_GT(st.sole(f).col(0).x(), std::cos(kDeg)) << f.name;
  }
  EXPECT_NEAR(st.lowest(), 0.0, 1e-12);
  EXPECT_NEAR(st.centroid().head<2>().norm(), 0.0, 1e-12);
  // The base is pitched back by about the soles' tilt, about the (yawed) y axis.
  EXPECT_NEAR(std::acos(st.base()(2, 2)) / kDeg, 13.7, 0.1);
}

TEST(UrdfRobot, RelativeUrdfPathResolvesAgainstTheConfigDirectory) {
  Problem s = buildRobot(lynxWith("urdf: $DATA/robots/lynx/model.urdf", "urdf: lynx/model.urdf"),
                         sourceDir() + "/robots");
  EXPECT_EQ(robotOf(s)->urdf_path, sourceDir() + "/robots/lynx/model.urdf");
}

TEST(UrdfRobot, DegreesAreTheDefaultUnitAndLockedJointsMoveTheModel) {
  // The walking posture in degrees, elbows locked at 30 deg.
  const std::string r =
      "robot:\n  plugin: urdf_robot\n  urdf: $DATA/robots/lynx/model.urdf\n"
      "  joints: [l_hip_pitch, l_knee, l_ankle_pitch, r_hip_pitch, r_knee, r_ankle_pitch]\n"
      "  locked_joints: {l_elbow: 30, r_elbow: 30}\n"
      "  initial_posture: {l_hip_pitch: 17.1887, l_knee: -34.3775, l_ankle_pitch: 17.1887,\n"
      "                    r_hip_pitch: 17.1887, r_knee: -34.3775, r_ankle_pitch: 17.1887}\n"
      "  feet:\n    left: {frame: l_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04]}}\n"
      "    right: {frame: r_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04]}}\n";
  Problem s = buildRobot(r);
  auto robot = robotOf(s);
  EXPECT_NEAR(robot->initial_q[7 + robot->model->jointIndex("l_knee")], -0.6, 1e-5);
  EXPECT_NEAR(robot->initial_q[2], 0.5117, 1e-4);  // same height as the walking posture
  EXPECT_EQ(robot->guess_translation, Vector3d::Zero());
  // The elbows locked at 30 deg: the hand (forearm 0.15 m) swings forward by 0.15 sin 30.
  robot::Data d(*robot->model);
  robot::computeKinematics(*robot->model, d, robot->initial_q);
  const Vector3d forearm =
      robot::framePosition(*robot->model, d, robot->model->frameIndex("l_hand")) -
      robot::framePosition(*robot->model, d, robot->model->frameIndex("l_forearm"));
  EXPECT_LT((forearm - 0.15 * Vector3d(std::sin(M_PI / 6), 0, -std::cos(M_PI / 6))).norm(), 1e-9)
      << forearm.transpose();
}

TEST(UrdfRobot, PrismaticJointValuesAreMetresWhateverTheAngleUnit) {
  // branchy.urdf (tests/robot/data) has a prismatic joint `slider` and a sole frame; its
  // sole is not level with a level trunk, so the base levels it.
  auto branchy = [](const std::string& posture) {
    return "robot:\n  plugin: urdf_robot\n  urdf: $DATA/tests/robot/data/branchy.urdf\n"
           "  base_link: trunk\n  joints: [slider, leg_1]\n  base_orientation: level_soles\n"
           "  initial_posture: " +
           posture + "\n  feet: {left: {frame: sole, points: [[0, 0, 0]]}}\n";
  };
  Problem s = buildRobot(branchy("{slider: 0.05, leg_1: 20}"));
  auto robot = robotOf(s);
  EXPECT_DOUBLE_EQ(robot->initial_q[7 + robot->model->jointIndex("slider")], 0.05);
  EXPECT_NEAR(robot->initial_q[7 + robot->model->jointIndex("leg_1")], 20 * kDeg, 1e-15);
  expectErrorContaining<ConfigError>(
      [&] { buildRobot(branchy("{slider: 0.2}")); },
      {"joint 'slider' = 0.2 m", "outside its URDF limits [-0.1, 0.1] m"});
}

// ---- bad input, by message ----------------------------------------------------------------------

TEST(UrdfRobotErrors, MissingFileNamesKeyAndFile) {
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("$DATA/robots/lynx/model.urdf", "/nonexistent/robot.urdf")); },
      {"key 'urdf'", "urdf_robot", "'/nonexistent/robot.urdf' does not exist"});
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("$DATA/robots/lynx/model.urdf", "missing.urdf")); },
      {"key 'urdf'", "/missing.urdf' does not exist", "resolved against the config directory"});
}

TEST(UrdfRobotErrors, MalformedFileNamesKeyAndFile) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ocelot_w1_bad_" + std::to_string(getpid()) + ".urdf"))
                               .string();
  std::ofstream(path) << "<robot name='x'><link name='a'></robot";
  expectErrorContaining<ConfigError>(
      [&] { buildRobot(lynxWith("$DATA/robots/lynx/model.urdf", path)); },
      {"key 'urdf'", "malformed URDF file '" + path + "'"});
}

// /dev/zero was read forever.
TEST(UrdfRobotErrors, DeviceIsRefusedNotRead) {
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("$DATA/robots/lynx/model.urdf", "/dev/zero")); },
      {"key 'urdf'", "'/dev/zero'", "character device"});
}

TEST(UrdfRobotErrors, BothFeetOnOneFrame) {
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("frame: r_sole", "frame: l_sole")); },
      {"key 'feet'", "feet 'left' and 'right' are both on frame 'l_sole'"});
}

// A URDF joint name becomes a trajectory.csv column (joint.<name>): one with a comma would
// break the header.
TEST(UrdfRobotErrors, JointNamesThatCannotBeColumnsAreRefused) {
  std::ifstream in(lynxPath());
  std::string urdf((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  for (size_t at = urdf.find("\"l_knee\""); at != std::string::npos;
       at = urdf.find("\"l_knee\"", at))
    urdf.replace(at, 8, "\"l,knee\"");
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("ocelot_w1_comma_" + std::to_string(getpid()) + ".urdf"))
                               .string();
  std::ofstream(path) << urdf;
  std::string robot = lynxWith("$DATA/robots/lynx/model.urdf", path);
  for (size_t at = robot.find("l_knee"); at != std::string::npos; at = robot.find("l_knee", at))
    robot.replace(at, 6, "\"l,knee\"");
  expectErrorContaining<ConfigError>([&] { buildRobot(robot); },
                                     {"floating_base", "column named 'joint.l,knee'", "','"});
}

TEST(UrdfRobotErrors, UnknownJointAndBaseLink) {
  expectErrorContaining<ConfigError>([] { buildRobot(lynxWith("torso_roll,", "torso_rol,")); },
                                     {"key 'joints'", "unknown joint 'torso_rol'", "torso_roll"});
  expectErrorContaining<ConfigError>([] { buildRobot(lynxWith("torso_roll,", "torso_pitch,")); },
                                     {"key 'joints'", "'torso_pitch' is listed twice"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(lynxWith("  angle_unit: rad\n", "  angle_unit: rad\n  base_link: pelvis\n"));
      },
      {"key 'base_link'", "unknown base link 'pelvis'"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(
            lynxWith("  angle_unit: rad\n", "  angle_unit: rad\n  locked_joints: {neck: 0}\n"));
      },
      {"key 'locked_joints'", "unknown joint 'neck'"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(
            lynxWith("  angle_unit: rad\n", "  angle_unit: rad\n  locked_joints: {l_knee: 0}\n"));
      },
      {"key 'locked_joints'", "'l_knee' is both controlled and in 'locked_joints'"});
}

TEST(UrdfRobotErrors, FootFrameMissingFromTheUrdf) {
  expectErrorContaining<ConfigError>([] { buildRobot(lynxWith("frame: l_sole", "frame: l_sol")); },
                                     {"key 'feet'", "unknown frame 'l_sol'", "l_sole"});
}

TEST(UrdfRobotErrors, FeetSyntax) {
  expectErrorContaining<ConfigError>([] { buildRobot(lynxWith("    left:", "    middle:")); },
                                     {"key 'feet'", "unknown foot 'middle'", "'left' and 'right'"});
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("rectangle: {x: [0.08, -0.08]", "rectangle: {x: [-0.08, 0.08]")); },
      {"key 'feet'", "foot 'left'", "'x' is [front, back]", "-0.08 must be greater than 0.08"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(lynxWith("{frame: l_sole, rectangle",
                            "{frame: l_sole, points: [[0, 0, 0]], rectangle"));
      },
      {"key 'feet'", "exactly one of 'points' and 'rectangle'"});
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("{frame: l_sole, rectangle", "{frme: l_sole, rectangle")); },
      {"key 'feet'", "unknown key 'frme'", "did you mean 'frame'"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(
            lynxWith("{frame: r_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}",
                     "{frame: r_sole, points: [[0.1, 0], [0, 0, 0]]}"));
      },
      {"key 'feet'", "foot 'right', point 0", "list of 3 numbers"});
}

TEST(UrdfRobotErrors, ContactPointsNotCoplanarWithTheSole) {
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(
            lynxWith("{frame: r_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}",
                     "{frame: r_sole, points: [[0.08, 0.04, 0], [0.08, -0.04, 0], "
                     "[-0.08, 0.04, 0.01]]}"));
      },
      {"key 'feet'", "foot 'right'", "not coplanar", "point 2 has z = 0.01",
       "same z in the sole frame"});
}

TEST(UrdfRobotErrors, PostureOutsideTheJointLimits) {
  // lynx knee limits [-2.1, 0] rad.
  expectErrorContaining<ConfigError>([] { buildRobot(lynxWith("l_knee: -0.6", "l_knee: 0.2")); },
                                     {"key 'initial_posture'", "joint 'l_knee' = 0.2 rad",
                                      "outside its URDF limits [-2.1, 0] rad"});
  // In degrees (the default unit) the message uses degrees.
  std::string deg = lynxWith("  angle_unit: rad\n", "");
  deg.replace(deg.find("l_knee: -0.6"), 12, "l_knee: 5");
  expectErrorContaining<ConfigError>([&] { buildRobot(deg); },
                                     {"key 'initial_posture'", "joint 'l_knee' = 5 deg",
                                      "outside its URDF limits [-120.321, 0] deg"});
}

TEST(UrdfRobotErrors, IcubZeroElbowIsOutsideItsLimit) {
  SKIP_WITHOUT_ICUB();
  expectErrorContaining<ConfigError>(
      [] { buildRobot(icubRobot("{}")); },
      {"key 'initial_posture'", "joint 'l_elbow' = 0 deg", "outside its URDF limits [15", "106"});
}

TEST(UrdfRobotErrors, UnknownOrUncontrolledPostureJoint) {
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("l_knee: -0.6", "l_kne: -0.6")); },
      {"key 'initial_posture'", "unknown joint 'l_kne'", "did you mean 'l_knee'"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(
            "robot:\n  plugin: urdf_robot\n  urdf: $DATA/robots/lynx/model.urdf\n"
            "  joints: [l_knee]\n  initial_posture: {r_knee: -10}\n"
            "  feet: {left: {frame: l_sole, points: [[0, 0, 0]]}}\n");
      },
      {"key 'initial_posture'", "'r_knee' is not a controlled joint", "locked_joints"});
}

TEST(UrdfRobotErrors, NotANumber) {
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("l_knee: -0.6", "l_knee: .nan")); },
      {"key 'initial_posture'", "joint 'l_knee'", "not a finite number"});
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("l_knee: -0.6", "l_knee: bent")); },
      {"key 'initial_posture'", "joint 'l_knee'", "expected a number"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(
            lynxWith("y: [0.04, -0.04], z: 0}}\n    right", "y: [.nan, -0.04], z: 0}}\n    right"));
      },
      {"key 'feet'", "foot 'left'", "not a finite number"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(
            lynxWith("  angle_unit: rad\n", "  angle_unit: rad\n  locked_joints: {neck: .inf}\n"));
      },
      {"key 'locked_joints'"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(lynxWith("guess_translation: [0.05, 0, 0]", "guess_translation: [.nan, 0, 0]"));
      },
      {"key 'guess_translation'", "NaN is not allowed"});
}

TEST(UrdfRobotErrors, TiltedFootIsNamed) {
  // The right ankle pitched by 0.3 rad more than the walking posture: only the right sole tilts.
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("r_ankle_pitch: 0.3", "r_ankle_pitch: 0.6")); },
      {"key 'initial_posture'", "foot 'right' (r_sole) is tilted by 17.18", "within 1 deg"});
  try {
    buildRobot(lynxWith("r_ankle_pitch: 0.3", "r_ankle_pitch: 0.6"));
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).find("foot 'left'"), std::string::npos) << e.what();
  }
  // Half a degree is accepted.
  EXPECT_NO_THROW(buildRobot(lynxWith("r_ankle_pitch: 0.3", "r_ankle_pitch: 0.3087")));
}

TEST(UrdfRobotErrors, SchemaChecksUnitAndSizes) {
  expectErrorContaining<ConfigError>(
      [] { buildRobot(lynxWith("angle_unit: rad", "angle_unit: grad")); },
      {"key 'angle_unit'", "not one of: deg, rad"});
  expectErrorContaining<ConfigError>(
      [] {
        buildRobot(lynxWith("guess_translation: [0.05, 0, 0]", "guess_translation: [0.05, 0]"));
      },
      {"key 'guess_translation'", "expected 3 elements"});
  expectErrorContaining<ConfigError>([] { buildRobot(lynxWith("  feet:", "  fet:")); },
                                     {"unknown key 'fet'", "did you mean 'feet'"});
}

}  // namespace
}  // namespace walking_test
