// `ocelot plot DIR`, run as a user would, on output folders written by the tests: a small
// walking-like trajectory with contact columns (right foot swinging in 1.0 < t < 1.6, left foot in
// 2.4 < t < 3.0) and a summary.json written by the core's own writer.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "ocelot/output.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out;  // stdout and stderr
};

Result run(const std::string& args, const std::string& env = "") {
  const std::string cmd = env + (env.empty() ? "" : " ") + OCELOT_CLI + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

bool haveGnuplot() {
  return std::system("command -v gnuplot > /dev/null 2>&1") == 0;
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

const double kWeight = 320.0;  // m g of the synthetic robot, N
const std::vector<std::string> kFigures = {"contact_point", "com_position", "angular_momentum",
                                           "contact_phases", "mpc_timing"};

struct RunOptions {
  bool contacts = true;
  bool steps = true;
};

// The trajectory.csv text: 41 knots, t = 0 .. 4 s.
std::string walkingTrajectory(const RunOptions& o) {
  std::vector<std::string> header{"time"};
  if (o.contacts) {
    for (const char* foot : {"left", "right"})
      for (int i = 0; i < 4; ++i)
        for (const char* q : {"px", "py", "pz", "fx", "fy", "fz", "ufz", "upx"})
          header.push_back(std::string(foot) + "_" + std::to_string(i) + "_" + q);
  }
  for (const char* c :
       {"com_x", "com_y", "com_z", "momentum_lin_x", "momentum_lin_y", "momentum_lin_z",
        "momentum_ang_x", "momentum_ang_y", "momentum_ang_z", "joint.r_knee"})
    header.push_back(c);
  std::ostringstream os;
  for (size_t i = 0; i < header.size(); ++i) os << (i ? "," : "") << header[i];
  os << "\n";
  os.precision(10);
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.1 * k;
    os << t;
    if (o.contacts) {
      const bool right_swing = t > 1.0 + 1e-9 && t < 1.6 - 1e-9;
      const bool left_swing = t > 2.4 + 1e-9 && t < 3.0 - 1e-9;
      for (int f = 0; f < 2; ++f) {
        const bool swing = f == 0 ? left_swing : right_swing;
        const bool other_swing = f == 0 ? right_swing : left_swing;
        // A swinging foot keeps 0.5% of the weight (below the 1% threshold).
        const double total = swing         ? 0.005 * kWeight
                             : other_swing ? 0.995 * kWeight
                                           : 0.5 * kWeight;
        const double height = swing ? 0.04 * std::sin(M_PI * (t - (f == 0 ? 2.4 : 1.0)) / 0.6) : 0;
        for (int i = 0; i < 4; ++i)
          os << "," << 0.05 * t + 0.1 * i << "," << (f == 0 ? 0.1 : -0.1) << "," << height
             << ",0,0," << total / 4 << ",0,0";
      }
    }
    os << "," << 0.05 * t << "," << 0.02 * std::sin(2 * t) << ",0.52,1.2,0,0,"
       << 0.1 * std::sin(3 * t) << "," << 0.2 * std::cos(2 * t) << "," << 0.05 * t << ",0.3\n";
  }
  return os.str();
}

std::string walkingSummary(const RunOptions& o, bool mpc = true) {
  ocelot::SummaryData s;
  s.status = "completed_with_failures";
  s.is_mpc = mpc;
  s.message = "20 MPC iterations, 1 failed";
  s.worst_constraint = "plugin \"x\" [mpc_iterations]";  // strings that must not confuse the reader
  for (int i = 0; mpc && i < 20; ++i) {
    ocelot::MpcIterationRecord r;
    r.index = i;
    r.t = 0.2 * i;
    r.solve_time_s = 0.05 + 0.02 * std::sin(i);
    r.solver_iterations = 8 + i % 5;
    r.status = i == 7 ? ocelot::SolveStatus::MaxIterations : ocelot::SolveStatus::Success;
    r.used_fallback = i == 7;
    r.objective = i == 3 ? NAN : 1.5;  // written as null
    s.mpc_iterations.push_back(r);
  }
  if (o.steps)
    s.extra.emplace_back(
        "steps",
        "[{\"foot\": \"right\", \"liftoff_time\": 0.98, \"touchdown_time\": 1.62, \"advance_m\": "
        "0.1}, {\"foot\": \"left\", \"liftoff_time\": 2.38, \"touchdown_time\": null, "
        "\"advance_m\": 0.1}]");
  return ocelot::summaryJson(s);
}

class Plot : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("ocelot_plot_" + std::string(info->name()) + "_" + std::to_string(::getpid()));
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }
  void write(const std::string& name, const std::string& text) {
    std::ofstream(dir_ / name, std::ios::binary) << text;
  }
  void writeRun(const RunOptions& o = {}) {
    write("trajectory.csv", walkingTrajectory(o));
    write("summary.json", walkingSummary(o));
  }
  Result plot(const std::string& extra = "") { return run("plot " + dir_.string() + extra); }
  fs::path plots() const { return dir_ / "plots"; }

  // The PNG and SVG of a figure exist and are not trivial.
  void expectFigure(const std::string& name) {
    const fs::path png = plots() / (name + ".png"), svg = plots() / (name + ".svg");
    ASSERT_TRUE(fs::exists(png)) << png;
    ASSERT_TRUE(fs::exists(svg)) << svg;
    const std::string p = readFile(png), s = readFile(svg);
    EXPECT_EQ(p.substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8)) << png;
    EXPECT_GT(p.size(), 8000u) << png;
    EXPECT_TRUE(contains(s, "<svg")) << svg;
    EXPECT_GT(s.size(), 8000u) << svg;
    EXPECT_TRUE(fs::exists(plots() / (name + ".gp"))) << name;
  }
  void expectNoFigure(const std::string& name) {
    for (const char* ext : {".png", ".svg", ".gp"})
      EXPECT_FALSE(fs::exists(plots() / (name + ext))) << name << ext;
  }

  fs::path dir_;
};

#define REQUIRE_GNUPLOT() \
  if (!haveGnuplot()) GTEST_SKIP() << "gnuplot is not installed (apt-get install gnuplot-nox)"

}  // namespace

TEST_F(Plot, HelpListsTheFigures) {
  const Result r = run("plot --help");
  EXPECT_EQ(r.code, 0);
  for (const char* s : {"usage: ocelot plot DIR", "--point", "contact_point", "com_position",
                        "angular_momentum", "contact_phases", "mpc_timing", "gnuplot-nox"})
    EXPECT_TRUE(contains(r.out, s)) << s << "\n" << r.out;
}

TEST_F(Plot, DrawsEveryFigureOfAWalkingRun) {
  REQUIRE_GNUPLOT();
  writeRun();
  const Result r = plot();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_FALSE(contains(r.out, "warning")) << r.out;
  EXPECT_FALSE(contains(r.out, "skipped")) << r.out;
  for (const auto& f : kFigures) {
    expectFigure(f);
    EXPECT_TRUE(contains(r.out, "wrote " + (plots() / f).string() + ".png and .svg")) << r.out;
  }
  EXPECT_TRUE(contains(r.out, "20 MPC iterations (1 failed)")) << r.out;
  const std::string mpc = readFile(plots() / "mpc_timing.dat");
  EXPECT_TRUE(contains(mpc, "\n7 1.4 ")) << mpc;  // iteration 7 at t = 1.4 s ...
  EXPECT_TRUE(contains(readFile(plots() / "mpc_timing.gp"), "failed solve")) << "not marked";
  // The scripts redraw the figures when run by hand in DIR/plots.
  const std::string gp = readFile(plots() / "com_position.gp");
  EXPECT_TRUE(contains(gp, "\"com_position.dat\"")) << gp;
  EXPECT_TRUE(contains(gp, "pngcairo")) << gp;
  EXPECT_TRUE(contains(gp, "CoM z [m]")) << gp;
  EXPECT_TRUE(contains(readFile(plots() / "angular_momentum.gp"), "[kg m^2/s]"));
  EXPECT_TRUE(contains(readFile(plots() / "contact_point.gp"), "normal force f_z [N]"));
}

TEST_F(Plot, ContactWhileTheFootCarriesMoreThanOnePercentOfTheWeight) {
  REQUIRE_GNUPLOT();
  writeRun();
  const Result r = plot();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "m g ~ 320 N")) << r.out;
  EXPECT_TRUE(contains(r.out, "left: 2 contact phases")) << r.out;
  EXPECT_TRUE(contains(r.out, "right: 2 contact phases")) << r.out;
  // Intervals "start end row", reaching half way to the neighbouring knots; the swinging foot's
  // 0.5% of the weight is not contact.
  const std::string phases = readFile(plots() / "contact_phases.dat");
  for (const char* iv : {"\n0 1.05 ", "\n1.55 4 ", "\n0 2.45 ", "\n2.95 4 "})
    EXPECT_TRUE(contains(phases, iv)) << iv << "\n" << phases;
  // The steps of summary.json, an open one (touchdown null) to the end of the trajectory.
  for (const char* iv : {"\n0.98 1.62 ", "\n2.38 4 "})
    EXPECT_TRUE(contains(phases, iv)) << iv << "\n" << phases;
  EXPECT_TRUE(contains(readFile(plots() / "contact_phases.gp"), "1% of m g = 3.2 N"));
  const std::string forces = readFile(plots() / "contact_forces.dat");
  EXPECT_TRUE(contains(forces, "\n1.2 318.4 1.6\n")) << forces;  // time, left, right totals
}

TEST_F(Plot, PointOptionChoosesTheRightFootPoint) {
  REQUIRE_GNUPLOT();
  writeRun();
  Result r = plot(" --point 2");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "right-foot contact point 2")) << r.out;
  const std::string dat = readFile(plots() / "contact_point.dat");
  EXPECT_TRUE(contains(dat, "right_2_fz [N], right_2_pz [m]")) << dat;
  EXPECT_TRUE(contains(dat, "\n1.2 0.4 ")) << dat;  // swinging: a quarter of 0.5% of m g

  r = plot(" --point 9");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "ocelot: error: plot: --point 9")) << r.out;
  EXPECT_TRUE(contains(r.out, "right-foot contact points 0, 1, 2, 3")) << r.out;
  for (const char* bad : {" --point -1", " --point two", " --point"}) {
    r = plot(bad);
    EXPECT_EQ(r.code, 1) << bad << r.out;
    EXPECT_TRUE(contains(r.out, "ocelot: error: plot: --point needs")) << r.out;
  }
}

TEST_F(Plot, DirWithoutTrajectoryIsAnError) {
  write("summary.json", walkingSummary({}));
  Result r = plot();
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(
      contains(r.out, "ocelot: error: plot: " + (dir_ / "trajectory.csv").string() + " not found"))
      << r.out;
  EXPECT_FALSE(fs::exists(plots()));

  r = run("plot " + (dir_ / "nonexistent").string());
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "is not a directory")) << r.out;
}

TEST_F(Plot, TruncatedLastLineIsLeftOutWithAWarning) {
  REQUIRE_GNUPLOT();
  writeRun();
  std::string text = walkingTrajectory({});
  text.resize(text.size() - text.size() / 4);  // cut inside a row, as a killed writer would
  const size_t complete = static_cast<size_t>(std::count(text.begin(), text.end(), '\n')) - 1;
  write("trajectory.csv", text);
  const Result r = plot();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "ocelot: warning: " + (dir_ / "trajectory.csv").string() +
                                  " is truncated: its last line is incomplete"))
      << r.out;
  EXPECT_TRUE(
      contains(r.out, "plotting what is there, the " + std::to_string(complete) + " complete rows"))
      << r.out;
  for (const auto& f : kFigures) expectFigure(f);
}

// An ended row is complete as written: one of the wrong width is damage, not a cut.
TEST_F(Plot, ARowWithFewerColumnsIsAnErrorNamingTheLine) {
  writeRun();
  std::string text = walkingTrajectory({});
  text += "4.1,1,2,3\n";  // a last row with too few columns, ended
  write("trajectory.csv", text);
  const Result r = plot();
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "plot: " + (dir_ / "trajectory.csv").string() +
                                  ":43: ragged row: 4 fields, the header has "))
      << r.out;
}

TEST_F(Plot, WithoutContactColumnsTheContactFiguresAreSkipped) {
  REQUIRE_GNUPLOT();
  writeRun();
  ASSERT_EQ(plot().code, 0);  // first with contacts: their figures are there ...
  expectFigure("contact_point");
  write("trajectory.csv", walkingTrajectory({false, false}));
  const Result r = plot();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(
      r.out, "ocelot: note: skipped figure contact_point: " + (dir_ / "trajectory.csv").string() +
                 " has no right-foot normal force columns right_<i>_fz"))
      << r.out;
  EXPECT_TRUE(contains(r.out, "ocelot: note: skipped figure contact_phases: ")) << r.out;
  EXPECT_TRUE(contains(r.out, "has no normal force columns left_<i>_fz or right_<i>_fz")) << r.out;
  for (const char* f : {"com_position", "angular_momentum", "mpc_timing"}) expectFigure(f);
  // ... and are removed when skipped, not left stale.
  expectNoFigure("contact_point");
  expectNoFigure("contact_phases");
  EXPECT_FALSE(fs::exists(plots() / "contact_forces.dat"));
}

TEST_F(Plot, WithoutMpcIterationsTheMpcFigureIsSkipped) {
  REQUIRE_GNUPLOT();
  write("trajectory.csv", walkingTrajectory({}));
  Result r = plot();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "ocelot: note: skipped figure mpc_timing: there is no " +
                                  (dir_ / "summary.json").string()))
      << r.out;
  expectNoFigure("mpc_timing");
  for (const char* f : {"contact_point", "com_position", "angular_momentum", "contact_phases"})
    expectFigure(f);

  write("summary.json", walkingSummary({}, false));  // a single solve
  r = plot();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "skipped figure mpc_timing: " + (dir_ / "summary.json").string() +
                                  " has no mpc_iterations"))
      << r.out;

  write("summary.json", "{\n  \"status\": \"running\",\n  \"mpc_iterations\": [\n    {\"t\": 0");
  r = plot();
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_TRUE(contains(r.out, "warning: " + (dir_ / "summary.json").string() +
                                  ": not valid JSON (line 4, column 12: "))
      << r.out;
  expectNoFigure("mpc_timing");
}

TEST_F(Plot, TrajectoryWithoutRowsOrPlottableColumnsIsAnError) {
  write("trajectory.csv", "time,com_x,com_y,com_z\n");
  Result r = plot();
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "has no complete data row")) << r.out;

  write("trajectory.csv", "time,com_x,com_y,com_z\n0,1,2");
  r = plot();
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "no complete data row: its last line is incomplete")) << r.out;

  write("trajectory.csv", "t,x\n0,1\n");
  r = plot();
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, ":1: the header's first column is 't', expected 'time'")) << r.out;

  write("trajectory.csv", "time,position,velocity\n0,0,0\n0.1,0.1,1\n");  // not a walking run
  r = plot();
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "skipped figure com_position")) << r.out;
  EXPECT_TRUE(contains(r.out, "ocelot: error: plot: nothing to plot in")) << r.out;
}

TEST_F(Plot, MissingGnuplotSaysToInstallIt) {
  writeRun();
  const Result r = run("plot " + dir_.string(), "PATH=/nonexistent");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "ocelot: error: plot: gnuplot not found on PATH")) << r.out;
  EXPECT_TRUE(contains(r.out, "apt-get install gnuplot-nox")) << r.out;
  EXPECT_TRUE(fs::exists(plots() / "com_position.gp"));  // the scripts are ready to run
}

TEST_F(Plot, BadArguments) {
  Result r = run("plot");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "ocelot: error: plot: missing DIR argument")) << r.out;
  r = plot(" --pont 1");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "unknown option '--pont' (did you mean '--point'?)")) << r.out;
  r = plot(" other");
  EXPECT_EQ(r.code, 1) << r.out;
  EXPECT_TRUE(contains(r.out, "unexpected argument 'other'")) << r.out;
}
