// `ocelot view DIR`, run as a user would, on output folders that view_make_run writes (the real
// problem's columns, the robot walking forward, recorded as `ocelot run` records it; see
// make_run.cpp): the link poses against the robot library's forward kinematics, primitive shapes
// and capsules, each bad input, and that neither view nor plot loads a plugin a run names.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <Eigen/Geometry>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include "ocelot/config.hpp"
#include "ocelot/registry.hpp"
#include "ocelot/robot/model.hpp"
#include "ocelot/walking/resources.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out;  // stdout and stderr
};

Result run(const std::string& cmd) {
  FILE* p = popen((cmd + " 2>&1").c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

bool contains(const std::string& s, const std::string& what) {
  return s.find(what) != std::string::npos;
}

std::vector<std::string> split(const std::string& line) {
  std::vector<std::string> out;
  std::stringstream ss(line);
  std::string f;
  while (std::getline(ss, f, ',')) out.push_back(f);
  return out;
}

struct Csv {
  std::vector<std::string> header;
  std::vector<std::vector<double>> rows;
  int col(const std::string& name) const {
    for (size_t i = 0; i < header.size(); ++i)
      if (header[i] == name) return static_cast<int>(i);
    return -1;
  }
};

Csv readCsv(const fs::path& p) {
  std::ifstream in(p);
  Csv c;
  std::string line;
  std::getline(in, line);
  c.header = split(line);
  while (std::getline(in, line)) {
    std::vector<double> r;
    for (const auto& f : split(line)) r.push_back(std::stod(f));
    c.rows.push_back(r);
  }
  return c;
}

const std::string kSource = OCELOT_SOURCE_DIR;
const std::string kLynx = kSource + "/robots/lynx/walking.yaml";

class View : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("ocelot_view_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  // A run of `config` (view_make_run) in dir_/run.
  fs::path makeRun(const std::string& config, const std::string& extra = "") {
    const fs::path d = dir_ / "run";
    const Result r =
        run(std::string(OCELOT_MAKE_RUN) + " " + config + " " + d.string() + " " + extra);
    EXPECT_EQ(r.code, 0) << r.out;
    return d;
  }
  Result view(const fs::path& d, const std::string& env = "") {
    return run(env + (env.empty() ? "" : " ") + OCELOT_CLI + " view " + d.string());
  }
  // The page's scene data (the JSON in <script id="ocelot-data">).
  std::string pageData(const fs::path& d) {
    const std::string page = readFile(d / "replay.html");
    const std::string open = "<script id=\"ocelot-data\" type=\"application/json\">";
    const size_t a = page.find(open);
    const size_t b = page.find("</script>", a);
    EXPECT_NE(a, std::string::npos);
    return a == std::string::npos ? "" : page.substr(a + open.size(), b - a - open.size());
  }
  // The shapes of one link in the page's data, e.g. [{"type":"box",...}].
  std::string linkShapes(const std::string& data, const std::string& link) {
    const std::string key = "{\"name\":\"" + link + "\",";
    const size_t a = data.find(key);
    if (a == std::string::npos) return "";
    const size_t s = data.find("\"shapes\":[", a);
    size_t depth = 0, i = s + 9;
    for (; i < data.size(); ++i) {
      if (data[i] == '[') ++depth;
      if (data[i] == ']' && --depth == 0) break;
    }
    return data.substr(s + 9, i - s - 8);
  }
  fs::path dir_;
};

ocelot::PluginRegistry& registry() {
  static ocelot::PluginRegistry* r = [] {
    auto* reg = new ocelot::PluginRegistry;
    reg->loadAll();
    return reg;
  }();
  return *r;
}

}  // namespace

// link_poses.csv at a sample row is the robot library's forward kinematics of that row's
// configuration (base, normalised quaternion, joints), for every link written.
TEST_F(View, LinkPosesAreTheRobotsForwardKinematics) {
  const fs::path d = makeRun(kLynx);
  const Result r = view(d);
  ASSERT_EQ(r.code, 0) << r.out;
  const Csv traj = readCsv(d / "trajectory.csv");
  const Csv poses = readCsv(d / "link_poses.csv");
  ASSERT_EQ(poses.rows.size(), traj.rows.size());
  ASSERT_EQ((poses.header.size() - 1) % 7, 0u);
  EXPECT_EQ(poses.header[1], "root_link_x");  // the floating base first

  ocelot::Config c = ocelot::loadConfig((d / "config.yaml").string());
  ocelot::Setup s = ocelot::buildSetup(c, registry());
  auto robot = s.resources.get<ocelot::walking::RobotResource>("robot", "test");
  const ocelot::robot::Model& model = *robot->model;
  ocelot::robot::Data data(model);
  for (size_t k : {size_t(0), size_t(13)}) {
    const auto& row = traj.rows[k];
    Eigen::VectorXd q(model.nq());
    const char* base[] = {"base_x", "base_y", "base_z", "base_qw", "base_qx", "base_qy", "base_qz"};
    for (int i = 0; i < 7; ++i) q[i] = row[traj.col(base[i])];
    q.segment<4>(3).normalize();
    for (int j = 0; j < model.numJoints(); ++j)
      q[7 + j] = row[traj.col("joint." + model.jointNames()[j])];
    ocelot::robot::computeKinematics(model, data, q);
    ASSERT_DOUBLE_EQ(poses.rows[k][0], row[0]);
    int links = 0;
    for (size_t col = 1; col + 6 < poses.header.size(); col += 7) {
      const std::string link = poses.header[col].substr(0, poses.header[col].size() - 2);
      const Eigen::Vector3d p = ocelot::robot::framePosition(model, data, model.frameIndex(link));
      const Eigen::Quaterniond qf(
          ocelot::robot::frameRotation(model, data, model.frameIndex(link)));
      const auto& w = poses.rows[k];
      for (int a = 0; a < 3; ++a) EXPECT_NEAR(w[col + a], p[a], 1e-8) << link << " row " << k;
      const Eigen::Quaterniond qw(w[col + 3], w[col + 4], w[col + 5], w[col + 6]);
      EXPECT_NEAR(std::abs(qw.dot(qf.normalized())), 1.0, 1e-8) << link << " row " << k;
      ++links;
    }
    EXPECT_EQ(links, 27);  // lynx's links with geometry
  }
  // The robot moves: the base advances 0.2 m/s in the synthetic run.
  EXPECT_NEAR(poses.rows.back()[1] - poses.rows.front()[1], 0.4, 1e-6);
}

// lynx has boxes, cylinders and spheres only: all drawn as they are, none substituted.
TEST_F(View, LynxIsDrawnWithItsPrimitiveShapes) {
  const fs::path d = makeRun(kLynx);
  const Result r = view(d);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "27 links drawn (0 as capsules for meshes), 8 contact points"))
      << r.out;
  const std::string data = pageData(d);
  EXPECT_FALSE(contains(data, "\"substitute\":true"));
  EXPECT_FALSE(contains(data, "\"type\":\"capsule\""));
  EXPECT_TRUE(contains(linkShapes(data, "root_link"), "{\"type\":\"box\",\"size\":[0.12,0.2,0.1]"))
      << linkShapes(data, "root_link");
  EXPECT_TRUE(contains(linkShapes(data, "torso_1"), "\"type\":\"cylinder\",\"size\":[0.04,0.06,0]"))
      << linkShapes(data, "torso_1");
  EXPECT_TRUE(contains(linkShapes(data, "head"), "\"type\":\"sphere\""))
      << linkShapes(data, "head");
  // The markers: CoM, contact centroid, and the contact_centroid cost's reference.
  for (const char* p :
       {"\"name\":\"com\"", "\"name\":\"contact_centroid\"", "\"name\":\"centroid_reference\""})
    EXPECT_TRUE(contains(data, p)) << p;
}

// A link with only meshes becomes capsules from its origin to its children's joint origins (to the
// children with geometry; a leaf to its frames or its centre of mass); primitives stay primitives.
TEST_F(View, MeshOnlyLinksBecomeCapsulesAlongTheTree) {
  const std::string urdf = R"(<?xml version="1.0"?>
<robot name="meshy">
  <link name="base"><inertial><mass value="5"/><inertia ixx="0.1" ixy="0" ixz="0" iyy="0.1" iyz="0" izz="0.1"/></inertial>
    <visual><geometry><box size="0.2 0.3 0.1"/></geometry></visual></link>
  <link name="thigh"><inertial><mass value="2"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshy/thigh.stl"/></geometry></visual></link>
  <link name="imu"/>
  <link name="shank"><inertial><origin xyz="0 0 -0.1"/><mass value="1"/><inertia ixx="0.01" ixy="0" ixz="0" iyy="0.01" iyz="0" izz="0.01"/></inertial>
    <visual><geometry><mesh filename="package://meshy/shank.stl"/></geometry></visual></link>
  <link name="hand"><inertial><origin xyz="0.05 0 0"/><mass value="0.5"/><inertia ixx="0.001" ixy="0" ixz="0" iyy="0.001" iyz="0" izz="0.001"/></inertial>
    <visual><geometry><mesh filename="package://meshy/hand.stl"/></geometry></visual></link>
  <link name="l_sole"/>
  <link name="r_sole"/>
  <joint name="hip" type="revolute"><parent link="base"/><child link="thigh"/><origin xyz="0 0.1 -0.05"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="imu_fixed" type="fixed"><parent link="thigh"/><child link="imu"/><origin xyz="0.03 0 -0.1"/></joint>
  <joint name="knee" type="revolute"><parent link="thigh"/><child link="shank"/><origin xyz="0 0 -0.3"/><axis xyz="0 1 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
  <joint name="sole_fixed" type="fixed"><parent link="shank"/><child link="l_sole"/><origin xyz="0 0 -0.25"/></joint>
  <joint name="r_sole_fixed" type="fixed"><parent link="base"/><child link="r_sole"/><origin xyz="0 -0.1 -0.6"/></joint>
  <joint name="wrist" type="fixed"><parent link="base"/><child link="hand"/><origin xyz="0 -0.2 0"/></joint>
</robot>
)";
  std::ofstream(dir_ / "meshy.urdf") << urdf;
  std::ofstream(dir_ / "meshy.yaml") << R"(
horizon: {intervals: 2, dt: 0.1}
robot:
  plugin: urdf_robot
  urdf: meshy.urdf
  joints: [hip, knee]
  feet:
    left: {frame: l_sole, rectangle: {x: [0.05, -0.05], y: [0.02, -0.02]}}
    right: {frame: r_sole, rectangle: {x: [0.05, -0.05], y: [0.02, -0.02]}}
dynamics: [{plugin: floating_base}]
constraints: [{plugin: unit_quaternion}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";
  const fs::path d = makeRun((dir_ / "meshy.yaml").string());
  const Result r = view(d);
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "4 links drawn (3 as capsules for meshes)")) << r.out;
  const std::string data = pageData(d);
  // Primitive: the base's box, not substituted.
  EXPECT_TRUE(contains(linkShapes(data, "base"), "\"type\":\"box\",\"size\":[0.2,0.3,0.1]"));
  EXPECT_FALSE(contains(linkShapes(data, "base"), "\"substitute\":true"));
  // thigh: one capsule to the knee (0.3 m, centred at its middle), none to the imu frame.
  const std::string thigh = linkShapes(data, "thigh");
  EXPECT_TRUE(
      std::regex_search(thigh, std::regex("^\\[\\{\"type\":\"capsule\",\"size\":\\[[0-9.e-]+,"
                                          "0\\.3,0\\],\"position\":\\[0,0,-0\\.15\\]")))
      << thigh;
  EXPECT_EQ(thigh.find("capsule", thigh.find("capsule") + 1), std::string::npos) << thigh;
  EXPECT_TRUE(contains(thigh, "\"substitute\":true"));
  // shank (a leaf of geometry): to its frame-only child, the sole, 0.25 m below.
  EXPECT_TRUE(contains(linkShapes(data, "shank"), "0.25,0],\"position\":[0,0,-0.125]"))
      << linkShapes(data, "shank");
  // hand (no child at all): to its centre of mass, 0.05 m along x.
  EXPECT_TRUE(contains(linkShapes(data, "hand"), "0.05,0],\"position\":[0.025,0,0]"))
      << linkShapes(data, "hand");
  // Frames without geometry are not drawn.
  EXPECT_EQ(linkShapes(data, "imu"), "");
}

// iCub's URDF (meshes only, not in the repository): every link is drawn with stand-ins.
TEST_F(View, IcubIsDrawnWithCapsules) {
  const char* env = std::getenv("OCELOT_ICUB_URDF");
  const std::string urdf = env ? env : kSource + "/../shared/robots/iCubGazeboV2_5/model.urdf";
  if (!fs::exists(urdf)) GTEST_SKIP() << "no iCub model at " << urdf << " (OCELOT_ICUB_URDF)";
  const fs::path d = makeRun(kSource + "/examples/icub_walking.yaml",
                             "--set robot.urdf=" + fs::absolute(urdf).string());
  const Result r = view(d);
  ASSERT_EQ(r.code, 0) << r.out;
  std::smatch m;
  ASSERT_TRUE(
      std::regex_search(r.out, m, std::regex("([0-9]+) links drawn \\(([0-9]+) as capsules")))
      << r.out;
  EXPECT_EQ(m[1], m[2]);
  EXPECT_GT(std::stoi(m[1]), 20);
  const std::string data = pageData(d);
  EXPECT_FALSE(contains(data, "\"type\":\"box\""));
  EXPECT_FALSE(contains(data, "\"substitute\":false"));
  // Standing on the ground: the lowest link origin (the soles) at z >= 0, the head above 0.8 m.
  const Csv poses = readCsv(d / "link_poses.csv");
  double lo = 1e9, hi = -1e9;
  for (size_t col = 3; col < poses.header.size(); col += 7)
    lo = std::min(lo, poses.rows[0][col]), hi = std::max(hi, poses.rows[0][col]);
  EXPECT_GT(lo, -0.02);
  EXPECT_GT(hi, 0.8);
}

TEST_F(View, DirWithoutVisualIsAnError) {
  const Result r = view(dir_);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(
      contains(r.out, (dir_ / "visual.json").string() + " not found: DIR must be the output"))
      << r.out;
  const Result none = view(dir_ / "nowhere");
  EXPECT_EQ(none.code, 1);
  EXPECT_TRUE(contains(none.out, "is not a directory")) << none.out;
}

TEST_F(View, TruncatedVisualFramesAreReplayedUpToTheLastCompleteRow) {
  const fs::path d = makeRun(kLynx);
  std::string text = readFile(d / "visual.csv");
  text.resize(text.size() - 300);  // the last row cut in the middle
  std::ofstream(d / "visual.csv", std::ios::binary | std::ios::trunc) << text;
  const Result r = view(d);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "visual.csv is truncated: its last line is incomplete (line 22:"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "replaying what is there, 20 complete rows (t = 0 .. 1.9 s)"))
      << r.out;
  EXPECT_EQ(readCsv(d / "link_poses.csv").rows.size(), 20u);
  EXPECT_TRUE(fs::exists(d / "replay.html"));
}

TEST_F(View, TrajectoryWithoutContactColumnsShowsTheRobotWithoutForces) {
  const fs::path d = makeRun(kLynx, "--drop '(left|right)_[0-9]+_u?[pf][xyz]'");
  ASSERT_FALSE(contains(readFile(d / "trajectory.csv"), "left_0_fz"));
  const Result r = view(d);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "note: robot: the trajectory has no contact force columns")) << r.out;
  EXPECT_TRUE(contains(r.out, "the robot is shown without forces")) << r.out;
  EXPECT_TRUE(contains(r.out, "the contact points are placed by the feet's kinematics")) << r.out;
  const std::string data = pageData(d);
  EXPECT_TRUE(contains(data, "shown without forces"));  // the page's legend says so too
  // Forces unknown (null), positions from the feet: the soles at z = 0 in the standing run.
  EXPECT_TRUE(std::regex_search(data, std::regex("\"contact_frames\":\\[\\[[-0-9.e]+,[-0-9.e]+,"
                                                 "[-0-9.e]+,null,null,null")))
      << data.substr(data.find("\"contact_frames\""), 200);
}

// The run recorded everything the page needs: the URDF (or any file the config names) may be
// gone since.
TEST_F(View, NeedsNoFileTheRunsConfigNames) {
  fs::copy_file(kSource + "/robots/lynx/model.urdf", dir_ / "lynx.urdf");
  const fs::path d = makeRun(kLynx, "--set robot.urdf=" + (dir_ / "lynx.urdf").string());
  fs::remove(dir_ / "lynx.urdf");
  fs::remove(d / "config.yaml");
  const Result r = view(d);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "27 links drawn")) << r.out;
}

// Viewing or plotting someone else's run directory runs none of their code: view used to load
// every library in the plugin_path of DIR/config.yaml.
TEST_F(View, ViewAndPlotNeverLoadAPluginTheRunNames) {
  const fs::path d = makeRun(kLynx);
  {
    std::ofstream config(d / "config.yaml", std::ios::app);
    config << "plugin_path: [" << OCELOT_MARKER_PLUGIN_DIR << "]\n";
  }
  const fs::path marker = dir_ / "loaded";
  const std::string env = "OCELOT_TEST_MARKER=" + marker.string();
  // The marker plugin works: listing the plugins of its folder (which loads them) leaves the mark.
  const Result v =
      run(env + " OCELOT_PLUGIN_PATH=" + OCELOT_MARKER_PLUGIN_DIR + " " + OCELOT_CLI + " plugins");
  ASSERT_TRUE(fs::exists(marker)) << v.out;
  fs::remove(marker);
  const Result r = view(d, env);
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(fs::exists(marker)) << "ocelot view loaded the run's plugin";
  run(env + " " + OCELOT_CLI + " plot " + d.string());
  EXPECT_FALSE(fs::exists(marker)) << "ocelot plot loaded the run's plugin";
}

TEST_F(View, MissingThreeJsSaysHowToInstallIt) {
  const fs::path d = makeRun(kLynx);
  const Result r = view(d, "OCELOT_THREE_DIR=" + (dir_ / "no_three").string());
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.out, "three.js not found")) << r.out;
  EXPECT_TRUE(contains(r.out, "'npm ci' in " + kSource + "/viewer")) << r.out;
  EXPECT_TRUE(contains(r.out, "scripts/install-deps.sh")) << r.out;
}

// A run without visual.json (an older ocelot): the message says to run it again; --config, which
// used to rebuild the setup from a config's plugins, is refused.
TEST_F(View, RunWithoutVisualRecordSaysToRunAgain) {
  const fs::path d = makeRun(kLynx);
  fs::remove(d / "visual.json");
  const Result r = view(d);
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.out, "visual.json not found: 'ocelot run' records it")) << r.out;
  EXPECT_TRUE(contains(r.out, "ocelot run " + (d / "config.yaml").string() + " --output")) << r.out;
  const Result with = run(std::string(OCELOT_CLI) + " view " + d.string() + " --config " + kLynx);
  EXPECT_EQ(with.code, 1);
  EXPECT_TRUE(contains(with.out, "--config is no longer taken")) << with.out;
}

// Damaged or hostile records are refused with the file and the key, and their strings never
// reach the page unescaped.
TEST_F(View, BadVisualRecordIsAnErrorNamingTheKey) {
  const fs::path d = makeRun(kLynx);
  const std::string good = readFile(d / "visual.json");
  auto viewWith = [&](const std::string& from, const std::string& to) {
    std::string text = good;
    const size_t at = text.find(from);
    EXPECT_NE(at, std::string::npos) << from;
    if (at != std::string::npos) text.replace(at, from.size(), to);
    std::ofstream(d / "visual.json", std::ios::trunc) << text;
    return view(d);
  };
  Result r = viewWith("\"type\": \"box\"", "\"type\": \"cone\"");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.out, "visual.json: links.0.shapes.0.type: 'cone' is not box")) << r.out;
  r = viewWith("\"size\": [0.12, 0.2, 0.1]", "\"size\": [0.12, \"x\", 0.1]");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.out, "links.0.shapes.0.size.1: expected a finite number")) << r.out;
  r = viewWith("\"format\": \"ocelot-visual 1\"", "\"format\": \"ocelot-visual 9\"");
  EXPECT_TRUE(contains(r.out, "format: expected \"ocelot-visual 1\"")) << r.out;
  r = viewWith("{\"name\": \"root_link\"", "{\"name\": \"root_link</script><script>alert(1)//\"");
  EXPECT_EQ(r.code, 1);  // the columns of visual.csv no longer match
  EXPECT_TRUE(contains(r.out, "visual.csv does not match")) << r.out;
  r = viewWith("\"notes\": [", "\"notes\": [\"</script><script>alert(1)</script>\"");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(contains(readFile(d / "replay.html"), "</script><script>alert(1)"));
  r = viewWith("{", "[");
  EXPECT_EQ(r.code, 1);
  EXPECT_TRUE(contains(r.out, (d / "visual.json").string() + ":")) << r.out;
}

// `ocelot run` records visual.json as it starts and visual.csv with trajectory.csv, row for row;
// a setup with nothing visual cannot be viewed.
TEST_F(View, RunRecordsTheVisualsAndNothingVisualIsAnError) {
  const fs::path d = dir_ / "di";
  const Result r = run(std::string(OCELOT_CLI) + " run " + kSource +
                       "/examples/double_integrator.yaml --output " + d.string() +
                       " --set horizon.intervals=10 --quiet");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(readFile(d / "visual.json"), "\"links\": [\n  ]"))
      << readFile(d / "visual.json");
  const Result w = view(d);
  EXPECT_EQ(w.code, 1);
  EXPECT_TRUE(contains(w.out, "can be drawn: no resource or component")) << w.out;

  // lynx, one short horizon and a few solver iterations: the rows, not the solve, are checked.
  const fs::path l = dir_ / "lynx";
  const Result lr = run(std::string(OCELOT_CLI) + " run " + kLynx + " --output " + l.string() +
                        " --single-horizon --quiet --set horizon.intervals=3"
                        " --set solver.ipopt.options.max_iter=2");
  ASSERT_TRUE(fs::exists(l / "visual.json")) << lr.out;
  const Csv traj = readCsv(l / "trajectory.csv");
  const Csv frames = readCsv(l / "visual.csv");
  ASSERT_EQ(frames.rows.size(), traj.rows.size()) << lr.out;
  ASSERT_EQ(frames.rows.size(), 4u) << lr.out;
  for (size_t k = 0; k < traj.rows.size(); ++k) EXPECT_EQ(frames.rows[k][0], traj.rows[k][0]);
  EXPECT_EQ(frames.header[1], "link.root_link_x");
  const Result lv = view(l);
  EXPECT_EQ(lv.code, 0) << lv.out;
}
