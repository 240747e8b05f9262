// The `urdf_robot` resource: the robot model of the walking problem, its feet
// (sole frames and contact points) and the standing configuration that starts it.
#include <urdf_parser/urdf_parser.h>

#include <Eigen/Geometry>
#include <Eigen/SVD>
#include <algorithm>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <sstream>

#include "ocelot/error.hpp"
#include "ocelot/file.hpp"
#include "robot_visual.hpp"
#include "walking_robot.hpp"

namespace fs = std::filesystem;

namespace ocelot::walking {
namespace {

using Eigen::Matrix3d;
using Eigen::Vector3d;

constexpr double kDegree = M_PI / 180.0;
constexpr double kLimitTolerance = 1e-6;     // [rad or m] posture values this close to a limit
constexpr double kFlatTolerance = 1.0;       // [deg] largest sole tilt of the standing pose
constexpr double kCoplanarTolerance = 1e-9;  // [m]

Vector3d vector3(const Params& p, const std::string& key, const YAML::Node& n,
                 const std::string& what) {
  if (!n.IsSequence() || n.size() != 3)
    p.fail(key, what + ": expected a list of 3 numbers [x, y, z]");
  return {finiteNumber(p, key, n[0], what), finiteNumber(p, key, n[1], what),
          finiteNumber(p, key, n[2], what)};
}

// feet: {left: {frame: l_sole, points: [[x, y, z], ...]}, right: {frame, rectangle: {...}}}
std::vector<Foot> readFeet(const Params& p) {
  const YAML::Node feet = p.node("feet");
  std::vector<Foot> out;
  for (auto it = feet.begin(); it != feet.end(); ++it) {
    const std::string name = it->first.Scalar();
    if (name != "left" && name != "right")
      p.fail("feet", "unknown foot '" + name + "': the feet are named 'left' and 'right'");
    const std::string what = "foot '" + name + "'";
    const YAML::Node f = it->second;
    checkMapKeys(p, "feet", f, {"frame", "points", "rectangle"}, what);
    if (!f["frame"] || !f["frame"].IsScalar())
      p.fail("feet", what + ": missing 'frame' (the sole frame, e.g. l_sole)");
    if (!!f["points"] == !!f["rectangle"])
      p.fail("feet", what + ": give exactly one of 'points' and 'rectangle'");
    Foot foot;
    foot.name = name;
    foot.frame = f["frame"].Scalar();
    if (f["points"]) {
      if (!f["points"].IsSequence() || f["points"].size() == 0)
        p.fail("feet", what + ": 'points' must be a non-empty list of [x, y, z]");
      for (size_t i = 0; i < f["points"].size(); ++i)
        foot.points.push_back(
            vector3(p, "feet", f["points"][i], what + ", point " + std::to_string(i)));
    } else {
      const YAML::Node r = f["rectangle"];
      checkMapKeys(p, "feet", r, {"x", "y", "z"}, what + ", rectangle");
      auto pair = [&](const char* k, const char* a, const char* b) {
        const YAML::Node e = r[k];
        if (!e || !e.IsSequence() || e.size() != 2)
          p.fail("feet", what + ", rectangle: '" + k + "' must be [" + a + ", " + b + "]");
        const double hi = finiteNumber(p, "feet", e[0], what + ", rectangle " + k);
        const double lo = finiteNumber(p, "feet", e[1], what + ", rectangle " + k);
        if (!(hi > lo))
          p.fail("feet", what + ", rectangle: '" + k + "' is [" + a + ", " + b + "], so " +
                             formatNumber(hi) + " must be greater than " + formatNumber(lo));
        return std::pair<double, double>(hi, lo);
      };
      const auto [front, back] = pair("x", "front", "back");
      const auto [left, right] = pair("y", "left", "right");
      const double z = r["z"] ? finiteNumber(p, "feet", r["z"], what + ", rectangle z") : 0.0;
      // Corners: front left, front right, rear left, rear right.
      for (double x : {front, back})
        for (double y : {left, right}) foot.points.emplace_back(x, y, z);
    }
    for (size_t i = 1; i < foot.points.size(); ++i)
      if (std::abs(foot.points[i].z() - foot.points[0].z()) > kCoplanarTolerance)
        p.fail("feet", what + ": contact points are not coplanar with the sole frame " +
                           foot.frame + ": point 0 has z = " + formatNumber(foot.points[0].z()) +
                           " but point " + std::to_string(i) +
                           " has z = " + formatNumber(foot.points[i].z()) +
                           " (all points must have the same z in the sole frame)");
    out.push_back(std::move(foot));
  }
  if (out.empty()) p.fail("feet", "no feet given (expected 'left' and/or 'right')");
  std::sort(out.begin(), out.end(), [](const Foot& a, const Foot& b) { return a.name < b.name; });
  for (size_t i = 1; i < out.size(); ++i)
    if (out[i].frame == out[0].frame)
      p.fail("feet", "feet '" + out[0].name + "' and '" + out[i].name + "' are both on frame '" +
                         out[0].frame + "'; each foot needs its own sole frame");
  return out;
}

// A ModelError of the robot library as a ConfigError about the key it concerns.
[[noreturn]] void failModel(const Params& p, const std::string& message) {
  std::string m = message;
  auto replace = [&m](const std::string& from, const std::string& to) {
    for (size_t i = m.find(from); i != std::string::npos; i = m.find(from, i + to.size()))
      m.replace(i, from.size(), to);
  };
  replace("ModelOptions::locked_joint_positions", "'locked_joints'");
  replace("locked_joint_positions", "'locked_joints'");
  replace("ModelOptions::joints", "'joints'");
  replace("ModelOptions::frames", "the foot frames");
  std::string key = "urdf";
  if (m.find("base link") != std::string::npos)
    key = "base_link";
  else if (m.find("'locked_joints'") != std::string::npos ||
           m.find("locked position") != std::string::npos)
    key = "locked_joints";
  else if (m.find("'joints'") != std::string::npos ||
           m.find("controlled joint") != std::string::npos)
    key = "joints";
  else if (m.find("foot frames") != std::string::npos)
    key = "feet";
  p.fail(key, m);
}

// Joint name -> value (scaled to the model's units) of a map parameter.
std::map<std::string, double> jointValues(const Params& p, const std::string& key,
                                          const urdf::ModelInterface& urdf, double degree) {
  std::map<std::string, double> out;
  const YAML::Node n = p.node(key);
  std::vector<std::string> names;
  for (const auto& [name, joint] : urdf.joints_) names.push_back(name);
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string name = it->first.Scalar();
    auto joint = urdf.getJoint(name);
    if (!joint) {
      const std::string near = closestMatch(name, names);
      p.fail(key, "unknown joint '" + name + "'" +
                      (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
    const double v = finiteNumber(p, key, it->second, "joint '" + name + "'");
    const bool angular =
        joint->type == urdf::Joint::REVOLUTE || joint->type == urdf::Joint::CONTINUOUS;
    out[name] = v * (angular ? degree : 1.0);
  }
  return out;
}

// Base rotation of the standing configuration, from the sole rotations at rho = 1.
Matrix3d standingBaseRotation(const std::vector<Matrix3d>& soles, bool level) {
  if (level) {
    // Chordal mean of the sole rotations; the base undoes it, so the mean sole is the identity.
    Matrix3d sum = Matrix3d::Zero();
    for (const auto& R : soles) sum += R;
    Eigen::JacobiSVD<Matrix3d> svd(sum, Eigen::ComputeFullU | Eigen::ComputeFullV);
    Matrix3d D = Matrix3d::Identity();
    D(2, 2) = (svd.matrixU() * svd.matrixV().transpose()).determinant() < 0 ? -1.0 : 1.0;
    return (svd.matrixU() * D * svd.matrixV().transpose()).transpose();
  }
  Vector3d x = Vector3d::Zero();
  for (const auto& R : soles) x += R.col(0);
  const double yaw = std::atan2(x.y(), x.x());
  return Eigen::AngleAxisd(-yaw, Vector3d::UnitZ()).toRotationMatrix();
}

std::shared_ptr<RobotResource> buildUrdfRobot(const BuildContext& ctx, const Params& p) {
  // The file.
  const std::string given = p.getString("urdf");
  fs::path path(given);
  if (path.is_relative() && !ctx.config_dir.empty()) path = fs::path(ctx.config_dir) / path;
  const std::string file = path.lexically_normal().string();
  std::error_code ec;
  if (!fs::exists(path, ec))
    p.fail("urdf",
           "URDF file '" + file + "' does not exist" +
               (file != given ? " ('" + given + "' resolved against the config directory)" : ""));
  if (fs::is_directory(path, ec)) p.fail("urdf", "'" + file + "' is a directory, not a URDF file");
  urdf::ModelInterfaceSharedPtr urdf;
  try {
    urdf = readUrdf(file);
  } catch (const Error& e) {
    p.fail("urdf", e.what());
  }

  const double degree = p.getString("angle_unit") == "deg" ? kDegree : 1.0;
  const std::string unit = p.getString("angle_unit");
  std::vector<Foot> feet = readFeet(p);

  robot::ModelOptions opt;
  opt.urdf_path = file;
  if (p.has("base_link")) opt.base_link = p.getString("base_link");
  opt.joints = p.getStrings("joints");
  opt.locked_joint_positions = jointValues(p, "locked_joints", *urdf, degree);
  for (const Foot& f : feet) opt.frames.push_back(f.frame);
  auto res = std::make_shared<VisualRobotResource>();  // drawn by `ocelot view`
  try {
    res->model = robot::loadModel(opt);
  } catch (const robot::ModelError& e) {
    failModel(p, e.what());
  }
  const robot::Model& model = *res->model;
  res->urdf_path = file;
  for (Foot& f : feet) f.frame_index = model.frameIndex(f.frame);
  res->feet = feet;

  // Posture: every controlled joint, unspecified ones at 0, within the URDF limits.
  const int n = model.numJoints();
  Eigen::VectorXd s = Eigen::VectorXd::Zero(n);
  const auto& names = model.jointNames();
  for (const auto& [name, value] : jointValues(p, "initial_posture", *urdf, degree)) {
    if (std::find(names.begin(), names.end(), name) == names.end())
      p.fail("initial_posture", "joint '" + name +
                                    "' is not a controlled joint (not in 'joints'); give the "
                                    "position of a locked joint in 'locked_joints'");
    s[model.jointIndex(name)] = value;
  }
  const std::vector<bool> prismatic = prismaticJoints(file, names);
  for (int j = 0; j < n; ++j) {
    const double lo = model.jointLowerLimits()[j], hi = model.jointUpperLimits()[j];
    if (s[j] < lo - kLimitTolerance || s[j] > hi + kLimitTolerance) {
      const double k = prismatic[j] ? 1.0 : degree;
      const std::string u = prismatic[j] ? " m" : " " + unit;
      p.fail("initial_posture", "joint '" + names[j] + "' = " + formatNumber(s[j] / k) + u +
                                    " is outside its URDF limits [" + formatNumber(lo / k) + ", " +
                                    formatNumber(hi / k) + "]" + u);
    }
    s[j] = std::clamp(s[j], lo, hi);  // values within kLimitTolerance land on the limit
  }

  // Standing configuration: base rotation from the soles, then translation.
  robot::Data data(model);
  Eigen::VectorXd q = Eigen::VectorXd::Zero(model.nq());
  q[3] = 1.0;
  q.tail(n) = s;
  robot::computeKinematics(model, data, q);
  std::vector<Matrix3d> soles;
  for (const Foot& f : feet) soles.push_back(robot::frameRotation(model, data, f.frame_index));
  const bool level = p.getString("base_orientation") == "level_soles";
  Vector3d mean_x = Vector3d::Zero();
  for (const auto& R : soles) mean_x += R.col(0);
  if (!level && mean_x.head<2>().norm() < 1e-3 * soles.size())
    p.fail("feet",
           "the soles' x axes point (almost) vertically in the initial posture, so no "
           "yaw can align them with the world x axis");
  Eigen::Quaterniond rot(standingBaseRotation(soles, level));
  if (rot.w() < 0) rot.coeffs() = -rot.coeffs();
  q.segment<4>(3) << rot.w(), rot.x(), rot.y(), rot.z();
  robot::computeKinematics(model, data, q);
  Vector3d centroid = Vector3d::Zero();
  double lowest = std::numeric_limits<double>::infinity();
  std::string tilted;
  for (const Foot& f : feet) {
    for (const Vector3d& pt : f.points) {
      const Vector3d w = robot::framePosition(model, data, f.frame_index, pt);
      centroid += w;
      lowest = std::min(lowest, w.z());
    }
    const double zz = std::clamp(robot::frameRotation(model, data, f.frame_index)(2, 2), -1.0, 1.0);
    const double tilt = std::acos(zz) / kDegree;
    if (tilt > kFlatTolerance)
      tilted += (tilted.empty() ? "" : "; ") + std::string("foot '") + f.name + "' (" + f.frame +
                ") is tilted by " + formatNumber(tilt) + " deg";
  }
  if (!tilted.empty())
    p.fail("initial_posture",
           "the soles must be flat (within " + formatNumber(kFlatTolerance) +
               " deg) in the standing configuration, but " + tilted +
               (level ? "" : "; change the leg posture, or set base_orientation: level_soles"));
  centroid /= res->numPoints();
  q.head<3>() = -Vector3d(centroid.x(), centroid.y(), lowest);
  res->initial_q = q;
  const std::vector<double> t = p.getDoubles("guess_translation");
  res->guess_translation = Vector3d(t[0], t[1], t[2]);
  return res;
}

const char* kExample = R"(
horizon: {intervals: 2, dt: 0.1}
robot:
  plugin: urdf_robot
  urdf: $DATA/robots/lynx/model.urdf
  joints: [l_hip_pitch, l_knee, l_ankle_pitch, r_hip_pitch, r_knee, r_ankle_pitch]
  locked_joints: {l_elbow: 30, r_elbow: 30}
  initial_posture: {l_hip_pitch: 15, l_knee: -30, l_ankle_pitch: 15,
                    r_hip_pitch: 15, r_knee: -30, r_ankle_pitch: 15}
  feet:
    left: {frame: l_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04]}}
    right: {frame: r_sole, points: [[0.08, 0.04, 0], [0.08, -0.04, 0], [-0.08, 0.04, 0], [-0.08, -0.04, 0]]}
  guess_translation: [0.1, 0, 0]
dynamics: [{plugin: floating_base}]
constraints: [{plugin: unit_quaternion}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";

}  // namespace

std::shared_ptr<urdf::ModelInterface> readUrdf(const std::string& path) {
  const std::string text = readInputFile(path, "URDF file");
  urdf::ModelInterfaceSharedPtr urdf = urdf::parseURDF(text);
  if (!urdf || !urdf->getRoot())
    throw ConfigError("malformed URDF file '" + path +
                      "' (urdfdom could not parse it; its messages are printed above)");
  return urdf;
}

std::vector<bool> prismaticJoints(const std::string& urdf_path,
                                  const std::vector<std::string>& joints) {
  urdf::ModelInterfaceSharedPtr urdf = readUrdf(urdf_path);
  std::vector<bool> out;
  for (const auto& name : joints) {
    auto joint = urdf->getJoint(name);
    out.push_back(joint && joint->type == urdf::Joint::PRISMATIC);
  }
  return out;
}

std::shared_ptr<const RobotResource> robotResource(const BuildContext& ctx) {
  if (!ctx.resources)
    throw ConfigError("plugin '" + ctx.instance_name + "' needs the robot (config key 'robot')");
  return ctx.resources->get<RobotResource>("robot", ctx.instance_name);
}

double standingComHeight(const RobotResource& robot) {
  const robot::Model& model = *robot.model;
  robot::Data data(model);
  robot::computeKinematics(model, data, robot.initial_q);
  robot::computeCentroidal(model, data);
  double lowest = std::numeric_limits<double>::infinity();
  for (const Foot& f : robot.feet)
    for (const Vector3d& pt : f.points)
      lowest = std::min(lowest, robot::framePosition(model, data, f.frame_index, pt).z());
  return robot::centerOfMass(model, data).z() - lowest;
}

void registerUrdfRobot(PluginRegistrar& registrar) {
  registrar.addResource(
      PluginKind::Robot, "urdf_robot",
      "The walking robot from a URDF: model, feet and the standing configuration",
      Schema()
          .required("urdf", ParamType::String,
                    "path of the URDF file; a relative path resolves against the config's "
                    "directory")
          .optional("base_link", ParamType::String,
                    "link used as floating base (default: the URDF root link, e.g. root_link)")
          .required("joints", ParamType::StringList,
                    "the controlled joints, in the order of the joints state")
          .withDefault("locked_joints", ParamType::Map, "{}",
                       "joint -> fixed position (angle_unit for revolute joints, m for "
                       "prismatic) of joints that are not controlled; others are locked at 0")
          .withDefault("initial_posture", ParamType::Map, "{}",
                       "controlled joint -> position in the standing configuration (angle_unit "
                       "for revolute joints, m for prismatic); unspecified joints are 0; must be "
                       "within the URDF limits")
          .withDefault("angle_unit", ParamType::String, "deg",
                       "unit of the angles of initial_posture and locked_joints: deg or rad")
          .choices({"deg", "rad"})
          .required("feet", ParamType::Map,
                    "foot (left, right) -> {frame: <sole frame>, points: [[x, y, z], ...]} or "
                    "{frame, rectangle: {x: [front, back], y: [left, right], z: z0}} (corners "
                    "front-left, front-right, rear-left, rear-right); contact points in the sole "
                    "frame [m], all with the same z")
          .withDefault("base_orientation", ParamType::String, "yaw",
                       "base rotation of the standing configuration: yaw (a rotation about "
                       "world z that points the mean sole x axis along world x) or "
                       "level_soles (the rotation that makes the mean sole frame the world "
                       "frame, for postures whose soles are not level with a level base)")
          .choices({"yaw", "level_soles"})
          .withDefault("guess_translation", ParamType::DoubleList, "[0, 0, 0]",
                       "translation of the whole robot in the initial guess at knots >= 1 [m]")
          .size(3)
          .range(-1e3, 1e3),
      buildUrdfRobot, kExample);
}

}  // namespace ocelot::walking
