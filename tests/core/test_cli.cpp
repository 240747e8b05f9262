// The command-line tool, run as a user would.
#include <unistd.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <random>
#include <sstream>

#include "ocelot/output.hpp"
#include "ocelot/solver.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;

namespace {

struct Result {
  int code;
  std::string out;
};

Result run(const std::string& args) {
  const std::string cmd = std::string(OCELOT_CLI) + " " + args + " 2>&1";
  FILE* p = popen(cmd.c_str(), "r");
  std::string out;
  std::array<char, 4096> buf;
  while (fgets(buf.data(), buf.size(), p)) out += buf.data();
  const int status = pclose(p);
  return {WEXITSTATUS(status), out};
}

std::string example(const std::string& f) {
  return std::string(OCELOT_SOURCE_DIR) + "/examples/" + f;
}

std::string readFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

TEST(Cli, HelpForEveryCommand) {
  EXPECT_EQ(run("--help").code, 0);
  for (const char* c : {"plugins", "validate", "run", "check"}) {
    Result r = run(std::string(c) + " --help");
    EXPECT_EQ(r.code, 0) << c;
    EXPECT_NE(r.out.find("usage: ocelot"), std::string::npos) << r.out;
  }
  Result bad = run("frobnicate");
  EXPECT_NE(bad.code, 0);
  EXPECT_NE(bad.out.find("unknown command 'frobnicate'"), std::string::npos);
}

TEST(Cli, PluginsListsEveryPluginWithSchema) {
  Result r = run("plugins --json");
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* s :
       {"\"kind\": \"transcription\"", "\"name\": \"multiple_shooting\"",
        "\"library\": ", "\"description\": ", "\"parameters\": [", "\"name\": \"quadrature\""})
    EXPECT_NE(r.out.find(s), std::string::npos) << s;
  Result text = run("plugins");
  EXPECT_NE(text.out.find("multiple_shooting"), std::string::npos);
}

TEST(Cli, ConfigReferenceIsUpToDate) {
  Result r = run("plugins --markdown");
  ASSERT_EQ(r.code, 0);
  const std::string committed =
      readFile(fs::path(OCELOT_SOURCE_DIR) / "docs" / "config-reference.md");
  EXPECT_TRUE(committed == r.out)
      << "docs/config-reference.md is stale: regenerate it with\n"
         "  build/bin/ocelot plugins --markdown > docs/config-reference.md";
}

TEST(Cli, ValidateAndSetOverride) {
  Result r = run("validate " + example("double_integrator.yaml") + " --set horizon.intervals=10");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("11 knots"), std::string::npos) << r.out;
  Result missing = run("validate /nonexistent.yaml");
  EXPECT_EQ(missing.code, 1);
  EXPECT_NE(missing.out.find("does not exist"), std::string::npos);
  Result badset =
      run("validate " + example("double_integrator.yaml") + " --set solver.plugin=ipop");
  EXPECT_EQ(badset.code, 1);
  EXPECT_NE(badset.out.find("did you mean 'ipopt'"), std::string::npos) << badset.out;
}

TEST(Cli, RunWritesSummaryAndTrajectory) {
  const fs::path dir = fs::temp_directory_path() / ("ocelot_cli_run_" + std::to_string(getpid()));
  fs::remove_all(dir);
  Result r = run("run " + example("double_integrator.yaml") + " --output " + dir.string() +
                 " --set horizon.intervals=20");
  ASSERT_EQ(r.code, 0) << r.out;
  const std::string summary = readFile(dir / "summary.json");
  for (const char* k : {"\"status\": \"success\"", "\"objective\"", "\"solver_iterations\"",
                        "\"solve_time_s\"", "\"max_constraint_violation\""})
    EXPECT_NE(summary.find(k), std::string::npos) << k << "\n" << summary;
  std::ifstream csv(dir / "trajectory.csv");
  std::string header;
  std::getline(csv, header);
  EXPECT_EQ(header, "time,position,velocity,acceleration");
  int rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 21);
}

TEST(Cli, SingleHorizonSolvesAnMpcConfigOnceAndWritesTheWholePlan) {
  const fs::path dir =
      fs::temp_directory_path() / ("ocelot_cli_single_horizon_" + std::to_string(getpid()));
  fs::remove_all(dir);
  Result r = run("run " + example("double_integrator_mpc.yaml") + " --output " + dir.string() +
                 " --single-horizon");
  ASSERT_EQ(r.code, 0) << r.out;
  EXPECT_EQ(r.out.find("mpc "), std::string::npos) << r.out;
  const std::string summary = readFile(dir / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"success\""), std::string::npos) << summary;
  EXPECT_EQ(summary.find("mpc_iterations"), std::string::npos) << summary;
  std::ifstream csv(dir / "trajectory.csv");
  int rows = -1;  // the header
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, 21);  // all knots of the 20-interval horizon
  fs::remove_all(dir);
}

TEST(Cli, CheckPassesOnAnExample) {
  Result r = run("check " + example("goddard.yaml") + " --set horizon.intervals=10 --seed 5");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("seed 5"), std::string::npos);
  EXPECT_NE(r.out.find("PASSED"), std::string::npos) << r.out;
}

TEST(Cli, CheckConditioningNamesTheWeakestEqualityRows) {
  Result r = run("check " + example("goddard.yaml") + " --set horizon.intervals=10 --conditioning");
  EXPECT_EQ(r.code, 0) << r.out;
  EXPECT_NE(r.out.find("at the initial guess, equality Jacobian: "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("  5. "), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("integrator defect, interval "), std::string::npos) << r.out;
  Result plain = run("check " + example("goddard.yaml") + " --set horizon.intervals=10");
  EXPECT_EQ(plain.out.find("equality Jacobian"), std::string::npos) << plain.out;
  for (const char* seed : {"abc", "-3", "5x"}) {
    Result bad = run("check " + example("goddard.yaml") + " --seed " + seed);
    EXPECT_NE(bad.code, 0) << seed;
    EXPECT_NE(bad.out.find("--seed needs a non-negative integer, not '" + std::string(seed) + "'"),
              std::string::npos)
        << bad.out;
  }
}

#include <signal.h>
#include <spawn.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <thread>

extern char** environ;

namespace {
int countOccurrences(const std::string& s, const std::string& what) {
  int n = 0;
  for (size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + 1)) ++n;
  return n;
}

// The rows of trajectory.csv, each checked complete (a line end, the header's column count).
int completeRows(const fs::path& csv_path) {
  const std::string text = readFile(csv_path);
  const size_t eol = text.find('\n');
  if (eol == std::string::npos) {
    ADD_FAILURE() << csv_path << " has no complete header: '" << text << "'";
    return -1;
  }
  const int columns = countOccurrences(text.substr(0, eol), ",") + 1;
  int rows = 0;
  for (size_t pos = eol + 1; pos < text.size(); ++rows) {
    const size_t end = text.find('\n', pos);
    if (end == std::string::npos) {
      ADD_FAILURE() << csv_path << ": a cut last row '" << text.substr(pos) << "'";
      return -1;
    }
    EXPECT_EQ(countOccurrences(text.substr(pos, end - pos), ",") + 1, columns)
        << csv_path << " row " << rows;
    pos = end + 1;
  }
  return rows;
}

pid_t spawnOcelot(std::vector<std::string> args) {
  args.insert(args.begin(), OCELOT_CLI);
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid = -1;
  EXPECT_EQ(posix_spawn(&pid, OCELOT_CLI, nullptr, nullptr, argv.data(), environ), 0);
  return pid;
}

// summary.json parsed, or null when there is none (yet).
nlohmann::json readSummary(const fs::path& dir) {
  const fs::path p = dir / "summary.json";
  if (!fs::exists(p)) return nullptr;
  return nlohmann::json::parse(readFile(p));  // replaced atomically: always complete
}

// "N MPC iterations, F failed" of the iterations summary.json lists.
std::string tallyOf(const nlohmann::json& summary) {
  int failed = 0;
  for (const auto& it : summary["mpc_iterations"])
    if (!ocelot::solveStatusNameSucceeded(it["status"].get<std::string>())) ++failed;
  return std::to_string(summary["mpc_iterations"].size()) + " MPC iterations, " +
         std::to_string(failed) + " failed";
}

// SIGINT or SIGTERM during a long MPC run: exit 128 + the signal, status interrupted, both
// files complete and agreeing, and the message counting the iterations written.
void interruptAndCheck(int signal, const std::string& name) {
  const fs::path dir =
      fs::temp_directory_path() / ("ocelot_cli_interrupt_" + name + "_" + std::to_string(getpid()));
  fs::remove_all(dir);
  const pid_t pid =
      spawnOcelot({"run", example("double_integrator_mpc.yaml"), "--output", dir.string(),
                   "--quiet", "--set", "mpc.duration=1000", "--set", "horizon.intervals=200"});
  // Wait until a few iterations are on disk, then signal. No deadline (a loaded host or a
  // sanitizer is slower, never wrong): the run is 1000 s long, and ctest's timeout bounds a
  // hang. A run that ends early is reported as such.
  int status = 0;
  bool exited = false;
  while (countOccurrences(readFile(dir / "summary.json"), "\"solver_iterations\"") < 4) {
    if ((exited = waitpid(pid, &status, WNOHANG) == pid)) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(exited) << "ocelot ended before its fourth iteration";
  kill(pid, signal);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "ocelot did not exit cleanly on " << name;
  EXPECT_EQ(WEXITSTATUS(status), 128 + signal) << name;
  const nlohmann::json summary = readSummary(dir);
  EXPECT_EQ(summary["status"], "interrupted");
  const size_t iterations = summary["mpc_iterations"].size();
  EXPECT_GE(iterations, 3u);
  EXPECT_EQ(summary["message"], tallyOf(summary) + "; interrupted by " + name);
  EXPECT_EQ(summary["trajectory_rows"], iterations);  // one applied interval each
  EXPECT_EQ(completeRows(dir / "trajectory.csv"), static_cast<int>(iterations));
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "leftover " << e.path();
}

}  // namespace

TEST(Cli, InterruptedMpcRunLeavesValidFiles) {
  interruptAndCheck(SIGINT, "SIGINT");
}

TEST(Cli, SigtermExits143WithValidFiles) {
  interruptAndCheck(SIGTERM, "SIGTERM");
}

// A real run killed (SIGKILL, SIGINT or SIGTERM) at random moments, from its start to its end:
// whatever the moment, summary.json parses, trajectory.csv holds only complete rows, and the two
// agree: trajectory_rows (one per listed iteration) rows are there, and after SIGKILL at most
// the rows of one more iteration, that summary.json does not list yet.
TEST(Cli, AfterAnySignalSummaryAndTrajectoryAgree) {
  unsigned seed = 20261218;
  if (const char* s = std::getenv("OCELOT_TEST_SEED")) seed = static_cast<unsigned>(std::stoul(s));
  std::cout << "seed " << seed << " (OCELOT_TEST_SEED)\n";
  std::mt19937 rng(seed);
  const fs::path dir = fs::temp_directory_path() / ("ocelot_cli_kill_" + std::to_string(getpid()));
  const int kIterations = 20;                                 // mpc.duration 1 s of dt 0.05 s
  const int signals[] = {SIGINT, SIGTERM, SIGKILL, SIGKILL};  // the last trial: SIGKILL
  int with_rows = 0, one_ahead = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const int signal = signals[trial % 4];
    // Kill once the run has written `after` iterations, and a random moment more.
    const int after = std::uniform_int_distribution<int>(-1, kIterations)(rng);
    const int extra_us = std::uniform_int_distribution<int>(0, 20000)(rng);
    SCOPED_TRACE("trial " + std::to_string(trial) + ": signal " + std::to_string(signal) +
                 " after " + std::to_string(after) + " iterations + " + std::to_string(extra_us) +
                 " us (seed " + std::to_string(seed) + ")");
    fs::remove_all(dir);
    const pid_t pid = spawnOcelot({"run", example("double_integrator_mpc.yaml"), "--output",
                                   dir.string(), "--quiet", "--set", "mpc.duration=1"});
    int status = 0;
    bool ended = false;
    while (after >= 0) {  // no deadline: the run ends by itself
      const nlohmann::json s = readSummary(dir);
      if (s.is_object() && s.contains("mpc_iterations") &&
          static_cast<int>(s["mpc_iterations"].size()) >= after)
        break;
      if ((ended = waitpid(pid, &status, WNOHANG) == pid)) break;
      std::this_thread::sleep_for(std::chrono::microseconds(500));
    }
    if (!ended) {
      std::this_thread::sleep_for(std::chrono::microseconds(extra_us));
      kill(pid, signal);
      ended = waitpid(pid, &status, 0) == pid;
    }
    if (ended && signal != SIGKILL && WIFEXITED(status)) {
      EXPECT_TRUE(WEXITSTATUS(status) == 0 || WEXITSTATUS(status) == 128 + signal)
          << WEXITSTATUS(status);
    }

    const nlohmann::json summary = readSummary(dir);
    if (summary.is_null()) continue;  // killed before it wrote one: nothing to agree on
    ASSERT_TRUE(fs::exists(dir / "trajectory.csv"));
    const int rows = completeRows(dir / "trajectory.csv");
    const int listed = static_cast<int>(summary["mpc_iterations"].size());
    EXPECT_EQ(summary["trajectory_rows"], listed);
    if (summary["status"] == "running") {
      EXPECT_EQ(signal, SIGKILL) << "a run stopped by SIGINT or SIGTERM says so";
      EXPECT_TRUE(rows == listed || rows == listed + 1) << rows << " rows, " << listed;
      one_ahead += rows == listed + 1;
    } else {
      EXPECT_EQ(rows, listed);
      EXPECT_EQ(summary["message"].get<std::string>().rfind(tallyOf(summary), 0), 0u)
          << summary["message"];
    }
    if (listed > 0) ++with_rows;
  }
  std::cout << with_rows << " of 24 runs stopped after writing rows; in " << one_ahead
            << " trajectory.csv held one iteration more than summary.json listed\n";
  EXPECT_GE(with_rows, 6) << "too few kills landed while the run was writing";
  // After all those kills a complete run into the folder leaves only its own files.
  ASSERT_EQ(run("run " + example("double_integrator_mpc.yaml") + " --output " + dir.string() +
                " --quiet --set mpc.duration=1")
                .code,
            0);
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  EXPECT_EQ(names, (std::vector<std::string>{".ocelot.lock", "config.yaml", "summary.json",
                                             "trajectory.csv", "visual.csv", "visual.json"}));
  EXPECT_EQ(completeRows(dir / "trajectory.csv"), kIterations);
  fs::remove_all(dir);
}

// Only --set may repeat: a second --output (or any other option) is refused, naming it.
TEST(Cli, ARepeatedSingleValuedOptionIsRefused) {
  Result r = run("run " + example("double_integrator.yaml") + " --output /tmp/a --output /tmp/b");
  EXPECT_EQ(r.code, 1);
  EXPECT_NE(r.out.find("run: --output is given twice (--output /tmp/a, then --output /tmp/b); "
                       "give it once"),
            std::string::npos)
      << r.out;
  EXPECT_FALSE(fs::exists("/tmp/a/summary.json"));
  Result q = run("run " + example("double_integrator.yaml") + " --quiet --output x --quiet");
  EXPECT_NE(q.out.find("--quiet is given twice"), std::string::npos) << q.out;
  Result seed = run("check " + example("goddard.yaml") + " --seed 1 --seed 2");
  EXPECT_NE(seed.out.find("check: --seed is given twice (--seed 1, then --seed 2)"),
            std::string::npos)
      << seed.out;
}

// A second run into a folder that a run is writing is refused, naming the folder and the pid
// of the run that holds it, and leaves that run's files alone.
TEST(Cli, ASecondRunIntoTheSameFolderIsRefused) {
  const fs::path dir =
      fs::temp_directory_path() / ("ocelot_cli_locked_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ofstream(dir / "summary.json") << "{\"status\": \"running\"}\n";
  {
    const ocelot::OutputDirLock held(dir.string());  // the "other run": this test process
    Result r = run("run " + example("double_integrator.yaml") + " --output " + dir.string());
    EXPECT_EQ(r.code, 1);
    EXPECT_NE(r.out.find("the output folder " + dir.string() +
                         " is in use by another ocelot run "
                         "(pid " +
                         std::to_string(getpid()) + ","),
              std::string::npos)
        << r.out;
    EXPECT_EQ(readFile(dir / "summary.json"), "{\"status\": \"running\"}\n");
  }
  Result r = run("run " + example("double_integrator.yaml") + " --output " + dir.string());
  EXPECT_EQ(r.code, 0) << r.out;
  fs::remove_all(dir);
}

// A run removes the files ocelot wrote of an earlier run in its folder (the plots, the replay
// page) and keeps the user's own.
TEST(Cli, ARunRemovesTheFilesOfAnEarlierRun) {
  const fs::path dir = fs::temp_directory_path() / ("ocelot_cli_stale_" + std::to_string(getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "plots");
  for (const char* f : {"replay.html", "link_poses.csv", "summary.json.tmp77", "notes.txt",
                        "plots/com_position.png", "plots/com_position.dat", "plots/mine.svg"})
    std::ofstream(dir / f) << "old";
  Result r = run("run " + example("double_integrator.yaml") + " --output " + dir.string());
  ASSERT_EQ(r.code, 0) << r.out;
  for (const char* gone : {"replay.html", "link_poses.csv", "summary.json.tmp77",
                           "plots/com_position.png", "plots/com_position.dat"})
    EXPECT_FALSE(fs::exists(dir / gone)) << gone;
  EXPECT_EQ(readFile(dir / "notes.txt"), "old");
  EXPECT_EQ(readFile(dir / "plots/mine.svg"), "old");
  fs::remove_all(dir);
}
