// The command-line tool, run as a user would.
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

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
  const fs::path dir = fs::temp_directory_path() / "ocelot_cli_run";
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
  const fs::path dir = fs::temp_directory_path() / "ocelot_cli_single_horizon";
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
}  // namespace

TEST(Cli, InterruptedMpcRunLeavesValidFiles) {
  const fs::path dir = fs::temp_directory_path() / "ocelot_cli_interrupt";
  fs::remove_all(dir);
  const std::string cfg = example("double_integrator_mpc.yaml");
  std::vector<std::string> args = {OCELOT_CLI,   "run",
                                   cfg,          "--output",
                                   dir.string(), "--quiet",
                                   "--set",      "mpc.duration=1000",
                                   "--set",      "horizon.intervals=200"};
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  pid_t pid;
  ASSERT_EQ(posix_spawn(&pid, OCELOT_CLI, nullptr, nullptr, argv.data(), environ), 0);
  // Wait until a few iterations are on disk, then interrupt. No deadline (a loaded
  // host or a sanitizer is slower, never wrong): the run is 1000 s long, and ctest's
  // timeout bounds a hang. A run that ends early is reported as such.
  int status = 0;
  bool exited = false;
  while (countOccurrences(readFile(dir / "summary.json"), "\"solver_iterations\"") < 4) {
    if (waitpid(pid, &status, WNOHANG) == pid) {
      exited = true;
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ASSERT_FALSE(exited) << "ocelot ended before its fourth iteration";
  kill(pid, SIGINT);
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFEXITED(status)) << "ocelot did not exit cleanly on SIGINT";
  EXPECT_EQ(WEXITSTATUS(status), 130);
  const std::string summary = readFile(dir / "summary.json");
  EXPECT_NE(summary.find("\"status\": \"interrupted\""), std::string::npos) << summary;
  ASSERT_EQ(summary.back(), '\n');
  EXPECT_EQ(summary[summary.size() - 2], '}');
  const int iterations = countOccurrences(summary, "\"solve_time_s\"") - 1;  // minus the total
  EXPECT_GE(iterations, 3);
  // Every CSV row is complete and there is one row per finished iteration.
  std::ifstream csv(dir / "trajectory.csv");
  std::string header, line;
  std::getline(csv, header);
  const int columns = countOccurrences(header, ",") + 1;
  int rows = 0;
  while (std::getline(csv, line)) {
    EXPECT_EQ(countOccurrences(line, ",") + 1, columns) << line;
    ++rows;
  }
  EXPECT_EQ(rows, iterations);
  for (const auto& e : fs::directory_iterator(dir))
    EXPECT_EQ(e.path().string().find(".tmp"), std::string::npos) << "leftover " << e.path();
}
