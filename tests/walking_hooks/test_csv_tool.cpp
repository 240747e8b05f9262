// The trajectory.csv reader and the ocelot-walking-metrics tool, run as a user would.
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "ocelot/error.hpp"
#include "support.hpp"

namespace fs = std::filesystem;
using namespace ocelot::walking;
using namespace walking_test;

namespace {

// A directory of this process under the system's temporary directory, removed
// when the process ends.
fs::path scratch(const std::string& name) {
  struct Root {
    fs::path path =
        fs::temp_directory_path() / ("ocelot_walking_hooks_" + std::to_string(::getpid()));
    ~Root() {
      std::error_code ignored;
      fs::remove_all(path, ignored);
    }
  };
  static const Root root;
  const fs::path dir = root.path / name;
  fs::create_directories(dir);
  return dir;
}

void writeText(const fs::path& p, const std::string& text) {
  std::ofstream out(p);
  out << text;
}

std::string readError(const fs::path& p) {
  try {
    readTrajectoryCsv(p.string());
  } catch (const ocelot::Error& e) {
    return e.what();
  }
  return "no error";
}

struct Result {
  int code;
  std::string out, err;
};

Result run(const std::string& args) {
  const fs::path err = scratch("tool") / "stderr.txt";
  const std::string cmd = std::string(OCELOT_WALKING_METRICS) + " " + args + " 2>" + err.string();
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  std::ifstream in(err);
  std::stringstream ss;
  ss << in.rdbuf();
  return {WEXITSTATUS(status), out, ss.str()};
}

}  // namespace

TEST(TrajectoryCsv, RoundTrip) {
  const fs::path f = scratch("roundtrip") / "trajectory.csv";
  const KnotTable written = table(twoSteps());
  writeCsv(f.string(), written);
  const KnotTable read = readTrajectoryCsv(f.string());
  EXPECT_EQ(read.source, f.string());
  EXPECT_EQ(read.names, written.names);
  ASSERT_EQ(read.numKnots(), written.numKnots());
  for (int k = 0; k < read.numKnots(); ++k) {
    EXPECT_NEAR(read.time[k], written.time[k], 1e-12);
    for (size_t c = 0; c < read.names.size(); ++c)
      EXPECT_NEAR(read.rows[k][c], written.rows[k][c], 1e-9);
  }
  const WalkingMetrics m = computeMetrics(read, settings());
  EXPECT_EQ(m.steps.size(), 2u);
}

TEST(TrajectoryCsv, ErrorsNameFileAndLine) {
  const fs::path dir = scratch("errors");
  const std::string missing = (dir / "nonexistent.csv").string();
  EXPECT_NE(readError(missing).find("trajectory file '" + missing + "': does not exist"),
            std::string::npos)
      << readError(missing);

  const fs::path ragged = dir / "ragged.csv";
  writeText(ragged, "time,com_x,com_y\n0,1,2\n0.1,1\n");
  EXPECT_NE(readError(ragged).find(ragged.string() + ":3: ragged row: 2 fields, the header has 3"),
            std::string::npos)
      << readError(ragged);

  const fs::path nan = dir / "nan.csv";
  writeText(nan, "time,com_x,com_y\n0,1,2\n0.1,abc,2\n");
  EXPECT_NE(
      readError(nan).find(nan.string() + ":3: column 'com_x' (field 2): 'abc' is not a number"),
      std::string::npos)
      << readError(nan);
  writeText(nan, "time,com_x,com_y\n0,1,2\n0.1,1,nan\n");
  EXPECT_NE(readError(nan).find(":3: column 'com_y' (field 3): 'nan' is not a finite number"),
            std::string::npos)
      << readError(nan);
  writeText(nan, "time,com_x,com_y\n0,1,\n");
  EXPECT_NE(readError(nan).find(":2: column 'com_y' (field 3): '' is not a number"),
            std::string::npos)
      << readError(nan);

  const fs::path empty = dir / "empty.csv";
  writeText(empty, "");
  EXPECT_NE(readError(empty).find(":1: empty file"), std::string::npos) << readError(empty);

  const fs::path header = dir / "header.csv";
  writeText(header, "t,com_x\n0,1\n");
  EXPECT_NE(readError(header).find(":1: the header's first column is 't', expected 'time'"),
            std::string::npos)
      << readError(header);
  writeText(header, "time,com_x,com_x\n0,1,2\n");
  EXPECT_NE(readError(header).find(":1: column 'com_x' appears twice"), std::string::npos)
      << readError(header);

  // A header only reads as an empty table; the metrics then refuse it.
  writeText(header, "time,com_x\n");
  const KnotTable t = readTrajectoryCsv(header.string());
  EXPECT_EQ(t.numKnots(), 0);
  EXPECT_THROW(computeMetrics(t, settings()), ocelot::Error);

  // Missing columns are named with the file.
  const fs::path partial = dir / "partial.csv";
  writeText(partial, "time,com_x\n0,1\n");
  try {
    computeMetrics(readTrajectoryCsv(partial.string()), settings());
    ADD_FAILURE() << "no error";
  } catch (const ocelot::Error& e) {
    EXPECT_NE(std::string(e.what()).find(partial.string() + ":1: missing column 'left_0_px'"),
              std::string::npos)
        << e.what();
  }
  // Windows line ends and spaces around fields are accepted.
  writeText(partial, "time, com_x\r\n0, 1.5\r\n");
  const KnotTable crlf = readTrajectoryCsv(partial.string());
  ASSERT_EQ(crlf.numKnots(), 1);
  EXPECT_EQ(crlf.names, std::vector<std::string>{"com_x"});
  EXPECT_EQ(crlf.rows[0][0], 1.5);
}

TEST(WalkingMetricsTool, PassesAndFailsLimits) {
  const fs::path dir = scratch("run");
  writeCsv((dir / "trajectory.csv").string(), table(twoSteps()));
  const std::string mass = " --mass " + std::to_string(kMass);

  // A run directory or the file itself; JSON on stdout.
  Result ok = run(dir.string() + mass +
                  " --max-below 0.001 --max-cone 1e-4 --max-slide 0.001 --min-steps 2 "
                  "--min-centroid-advance 0.15 --com-velocity 0.04 --alternating");
  EXPECT_EQ(ok.code, 0) << ok.out << ok.err;
  EXPECT_NE(ok.out.find("\"num_steps\": 2"), std::string::npos) << ok.out;
  EXPECT_NE(ok.out.find("\"steps\": [{\"foot\": \"right\""), std::string::npos) << ok.out;
  EXPECT_TRUE(ok.err.empty()) << ok.err;
  EXPECT_EQ(run((dir / "trajectory.csv").string() + mass).code, 0);

  // Failed limits: exit 1, each named on stderr.
  Result fail =
      run(dir.string() + mass + " --min-steps 3 --com-velocity 0.1 --min-centroid-advance 1");
  EXPECT_EQ(fail.code, 1) << fail.out << fail.err;
  EXPECT_NE(fail.out.find("\"num_steps\": 2"), std::string::npos) << fail.out;
  for (const char* check :
       {"FAILED min-steps: 2 steps", "FAILED com-velocity", "FAILED min-centroid-advance"})
    EXPECT_NE(fail.err.find(check), std::string::npos) << check << "\n" << fail.err;
  // Within the relative tolerance: 0.04 is within 30% of 0.05, not within 10%.
  EXPECT_EQ(run(dir.string() + mass + " --com-velocity 0.05").code, 0);
  EXPECT_EQ(run(dir.string() + mass + " --com-velocity 0.05 --com-velocity-tolerance 0.1").code, 1);

  // A point 2 mm below the ground, a friction excess, two right steps.
  auto knots = twoSteps();
  knots[3].p[kLeft][1].z() = -0.002;
  knots[6].f[kRight][0].x() = kWeight / 8;  // |f_t| = f_n: excess 0.7 f_n
  for (int k = 7; k <= 9; ++k) {            // the right foot steps again instead of the left
    knots[k] = standing(0.1 * k);
    placeFoot(knots[k], kLeft, Eigen::Vector3d::Zero(), kWeight / 4);
    placeFoot(knots[k], kRight, Eigen::Vector3d(0.25, 0, 0.05), 0);
  }
  for (size_t k = 10; k < knots.size(); ++k) {
    placeFoot(knots[k], kLeft, Eigen::Vector3d::Zero(), kWeight / 8);
    placeFoot(knots[k], kRight, Eigen::Vector3d(0.3, 0, 0), kWeight / 8);
  }
  walkCom(knots, 0.04);
  const fs::path bad = scratch("bad") / "trajectory.csv";
  writeCsv(bad.string(), table(knots));
  Result r = run(bad.string() + mass + " --max-below 0.001 --max-cone 1e-4 --alternating");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  for (const char* check :
       {"FAILED max-below: the lowest point is 0.002 m below the surface at knot 3 (t 0.3 s), "
        "point left_1 (limit 0.001 m)",
        "FAILED max-cone: the friction-cone excess is 0.0875 of the weight at knot 6",
        "FAILED alternating: the steps do not alternate (right, right)"})
    EXPECT_NE(r.err.find(check), std::string::npos) << check << "\n" << r.err;
  EXPECT_EQ(run(bad.string() + mass + " --max-slide 0.001").code, 0);
  EXPECT_EQ(run(bad.string() + mass + " --max-below 0.003").code, 0);
}

TEST(WalkingMetricsTool, SlidingInContactFails) {
  auto knots = twoSteps();
  for (size_t k = 3; k < knots.size(); ++k) knots[k].p[kLeft][0].y() += 0.004;
  const fs::path f = scratch("slide") / "trajectory.csv";
  writeCsv(f.string(), table(knots));
  Result r = run(f.string() + " --mass 30 --max-slide 0.001");
  EXPECT_EQ(r.code, 1) << r.out << r.err;
  EXPECT_NE(r.err.find("FAILED max-slide: a point in contact slides 0.004 m at knot 3 (t 0.3 s), "
                       "point left_0"),
            std::string::npos)
      << r.err;
}

TEST(WalkingMetricsTool, BadInputExitsTwo) {
  const fs::path dir = scratch("input");
  writeCsv((dir / "trajectory.csv").string(), table(twoSteps()));
  Result no_mass = run(dir.string());
  EXPECT_EQ(no_mass.code, 2);
  EXPECT_NE(no_mass.err.find("--mass KG is required"), std::string::npos) << no_mass.err;
  Result missing = run((dir / "nothing").string() + " --mass 30");
  EXPECT_EQ(missing.code, 2);
  EXPECT_NE(missing.err.find("does not exist"), std::string::npos) << missing.err;
  EXPECT_EQ(run(dir.string() + " --mass abc").code, 2);
  EXPECT_EQ(run(dir.string() + " --mass -1").code, 2);
  EXPECT_EQ(run(dir.string() + " --mass 30 --frobnicate 1").code, 2);
  EXPECT_EQ(run(dir.string() + " --mass 30 --max-below").code, 2);
  EXPECT_EQ(run(dir.string() + " --mass 30 --com-velocity-tolerance 0.1").code, 2);
  EXPECT_EQ(run("--mass 30").code, 2);
  const fs::path ragged = dir / "ragged.csv";
  writeText(ragged, "time,com_x\n0,1,2\n");
  Result r = run(ragged.string() + " --mass 30");
  EXPECT_EQ(r.code, 2);
  EXPECT_NE(r.err.find(ragged.string() + ":2: ragged row"), std::string::npos) << r.err;
  Result help = run("--help");
  EXPECT_EQ(help.code, 0);
  EXPECT_NE(help.out.find("usage: ocelot-walking-metrics"), std::string::npos);
}
