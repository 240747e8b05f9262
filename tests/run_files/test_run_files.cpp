// parseTrajectoryCsv / parseSummaryJson: what ocelot writes reads back unchanged, a line
// cut while written is left out, and every bad input is an error naming the file and the
// line (CSV) or the key (JSON).
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <tuple>

#include "ocelot/error.hpp"
#include "ocelot/output.hpp"
#include "ocelot/run_files.hpp"

namespace ocelot {
namespace {

template <class Parse>
std::string errorOf(Parse parse, const std::string& text, const std::string& source) {
  try {
    parse(text, source);
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}
std::string csvError(const std::string& text) {
  return errorOf(parseTrajectoryCsv, text, "run/trajectory.csv");
}
std::string jsonError(const std::string& text) {
  return errorOf(parseSummaryJson, text, "run/summary.json");
}

#define EXPECT_CONTAINS(text, part) \
  EXPECT_NE(std::string(text).find(part), std::string::npos) << (text)

TEST(TrajectoryCsv, ReadsWhatTheWriterWrites) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("ocelot_run_files_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  VariableLayout layout;
  for (const auto& [name, kind, size] :
       {std::tuple{"position", VariableKind::State, 2}, {"force", VariableKind::Control, 1}}) {
    VariableSpec spec;
    spec.name = name;
    spec.kind = kind;
    spec.size = size;
    spec.owner = "test";
    layout.declare(spec);
  }
  layout.finalize();
  const std::string path = (dir / "trajectory.csv").string();
  TrajectoryCsv writer(path, layout);
  writer.append({0.0, 0.1}, {{1.0, -2.5e-7, 3.0}, {1.25, 0.0, -1e300}});
  const TrajectoryTable t = readTrajectoryFile(path);
  EXPECT_EQ(t.source, path);
  EXPECT_EQ(t.header, writer.header());
  ASSERT_EQ(t.numRows(), 2u);
  EXPECT_EQ(t.at(0, 2), -2.5e-7);
  EXPECT_EQ(t.at(1, 3), -1e300);
  EXPECT_EQ(t.columnValues(0), (std::vector<double>{0.0, 0.1}));
  EXPECT_EQ(t.column(writer.header()[3]), 3);
  EXPECT_EQ(t.column("nothing"), -1);
  EXPECT_TRUE(t.partial_last_line.empty());
  std::filesystem::remove_all(dir);
}

TEST(TrajectoryCsv, HeaderFieldsFollowRfc4180) {
  const TrajectoryTable t = parseTrajectoryCsv(
      "time, \"a,b\" ,\"say \"\"hi\"\"\",\"two\r\nlines\"\r\n\r\n0,1,2,\"3\"\r\n", "f.csv");
  EXPECT_EQ(t.header, (std::vector<std::string>{"time", "a,b", "say \"hi\"", "two\r\nlines"}));
  ASSERT_EQ(t.numRows(), 1u);
  EXPECT_EQ(t.at(0, 3), 3.0);
  // A quoted header spanning lines moves the line numbers of the rows after it.
  EXPECT_CONTAINS(csvError("time,\"a\nb\"\n0,x\n"), "run/trajectory.csv:3: column 'a\nb'");
}

TEST(TrajectoryCsv, ACutLastLineIsLeftOutAndDescribed) {
  TrajectoryTable t = parseTrajectoryCsv("time,x,y\n0,1,2\n0.1,1.", "f.csv");
  EXPECT_EQ(t.numRows(), 1u);
  EXPECT_EQ(t.partial_last_line, "line 3: 2 of 3 fields, no line end");
  // Complete-looking but not ended: the last number may be cut too.
  t = parseTrajectoryCsv("time,x\n0,1\n0.1,2", "f.csv");
  EXPECT_EQ(t.numRows(), 1u);
  EXPECT_EQ(t.partial_last_line, "line 3: 2 of 2 fields, no line end");
  t = parseTrajectoryCsv("time,x\n", "f.csv");
  EXPECT_EQ(t.numRows(), 0u);
  EXPECT_TRUE(t.partial_last_line.empty());
}

TEST(TrajectoryCsv, BadInputNamesTheFileAndTheLine) {
  EXPECT_CONTAINS(csvError(""), "run/trajectory.csv:1: empty file (no header row)");
  EXPECT_CONTAINS(csvError("\n\n"), ":1: empty file");
  EXPECT_CONTAINS(csvError("time,x"), ":1: the header row has no line end");
  EXPECT_CONTAINS(csvError("time,\"x\n"), ":1: the header row has no line end");
  EXPECT_CONTAINS(csvError("t,x\n0,1\n"), ":1: the header's first column is 't', expected 'time'");
  EXPECT_CONTAINS(csvError("time,x,,y\n"), ":1: header column 3 has no name");
  EXPECT_CONTAINS(csvError("time,x,y,x\n"), ":1: column 'x' appears twice (columns 2 and 4)");
  EXPECT_CONTAINS(csvError("time,x,y\n0,1,2\n\n0.1,1\n"),
                  ":4: ragged row: 2 fields, the header has 3");
  EXPECT_CONTAINS(csvError("time,x\n0,1,2\n"), ":2: ragged row: 3 fields, the header has 2");
  EXPECT_CONTAINS(csvError("time,x\n0,abc\n"), ":2: column 'x' (field 2): 'abc' is not a number");
  EXPECT_CONTAINS(csvError("time,x\n0,\n"), ":2: column 'x' (field 2): '' is not a number");
  EXPECT_CONTAINS(csvError("time,x\n0,1 2\n"), "'1 2' is not a number");
  EXPECT_CONTAINS(csvError("time,x\n0,0x10\n"), "'0x10' is not a number");
  EXPECT_CONTAINS(csvError("time,x\n0,nan\n"), ":2: column 'x' (field 2): 'nan' is not a finite");
  EXPECT_CONTAINS(csvError("time,x\n-inf,1\n"), "column 'time' (field 1): '-inf' is not a finite");
  EXPECT_CONTAINS(csvError("time,x\n0,1e400\n"), "'1e400' is not a finite number");
  EXPECT_CONTAINS(csvError("time,\"x\"y\n"), ":1: text after the closing quote of field 2");
  EXPECT_CONTAINS(csvError("time,x\n0,1\"2\n"), ":2: a quote inside unquoted field 2");
  EXPECT_EQ(parseTrajectoryCsv("time,x\n+1,-2\n", "f.csv").at(0, 0), 1.0);
}

TEST(TrajectoryCsv, AFileIsReadWithinItsSizeLimit) {
  const std::filesystem::path p =
      std::filesystem::temp_directory_path() / ("ocelot_run_files_big_" + std::to_string(getpid()));
  std::ofstream(p) << "time,x\n0,1\n";
  EXPECT_EQ(readTrajectoryFile(p.string()).numRows(), 1u);
  try {
    readTrajectoryFile(p.string(), 4);
    ADD_FAILURE() << "no error";
  } catch (const Error& e) {
    EXPECT_CONTAINS(e.what(), "trajectory file '" + p.string() + "': is 11 bytes");
  }
  std::filesystem::remove(p);
}

SummaryData mpcSummary() {
  SummaryData s;
  s.status = "completed_with_failures";
  s.objective = NAN;
  s.solver_iterations = 17;
  s.solve_time_s = 0.25;
  s.message = "2 iterations, \"1\" failed\n";
  s.worst_constraint = "knot 3";
  s.is_mpc = true;
  for (int i = 0; i < 2; ++i) {
    MpcIterationRecord r;
    r.t = 0.1 * i;
    r.solve_time_s = 0.1 + i;
    r.eval_time_s = 0.01;
    r.linear_solver_time_s = -1;
    r.solver_iterations = 8 + i;
    r.status = i ? SolveStatus::MaxIterations : SolveStatus::Success;
    r.objective = i ? INFINITY : 1.5;
    r.used_fallback = i == 1;
    s.mpc_iterations.push_back(r);
  }
  s.extra.emplace_back("steps", "[{\"foot\": \"left\", \"liftoff_time\": 0.5}]");
  return s;
}

TEST(SummaryJson, ReadsWhatTheWriterWrites) {
  const RunSummary r = parseSummaryJson(summaryJson(mpcSummary()), "s.json");
  EXPECT_EQ(r.status, "completed_with_failures");
  EXPECT_TRUE(std::isnan(r.objective));  // written as null
  EXPECT_EQ(r.solver_iterations, 17);
  EXPECT_EQ(r.solve_time_s, 0.25);
  EXPECT_EQ(r.message, "2 iterations, \"1\" failed\n");
  EXPECT_EQ(r.worst_constraint, "knot 3");
  ASSERT_TRUE(r.has_mpc_iterations);
  ASSERT_EQ(r.mpc_iterations.size(), 2u);
  EXPECT_EQ(r.mpc_iterations[1].t, 0.1);
  EXPECT_EQ(r.mpc_iterations[1].solve_time_s, 1.1);
  EXPECT_EQ(r.mpc_iterations[1].linear_solver_time_s, -1.0);
  EXPECT_EQ(r.mpc_iterations[1].solver_iterations, 9);
  EXPECT_EQ(r.mpc_iterations[1].status, "max_iterations");
  EXPECT_TRUE(std::isnan(r.mpc_iterations[1].objective));
  EXPECT_TRUE(r.mpc_iterations[1].used_fallback);
  EXPECT_FALSE(r.mpc_iterations[0].used_fallback);
  const JsonValue* steps = r.document.find("steps");
  ASSERT_TRUE(steps && steps->kind == JsonValue::Kind::Array && steps->items.size() == 1);
  EXPECT_EQ(steps->items[0].stringOr("foot"), "left");
  EXPECT_EQ(steps->items[0].numberOr("liftoff_time"), 0.5);
  EXPECT_TRUE(std::isnan(steps->items[0].numberOr("touchdown_time")));

  SummaryData single;
  single.status = "success";
  EXPECT_FALSE(parseSummaryJson(summaryJson(single), "s.json").has_mpc_iterations);
}

TEST(SummaryJson, BadInputNamesTheFileAndTheKey) {
  EXPECT_CONTAINS(jsonError(""), "run/summary.json: not valid JSON (line 1, column 1");
  EXPECT_CONTAINS(
      jsonError("{\n  \"status\": \"running\",\n  \"mpc_iterations\": [\n    {\"t\": 0"),
      "run/summary.json: not valid JSON (line 4, column 12");
  EXPECT_CONTAINS(jsonError("{} {}"), "not valid JSON (line 1, column 4");
  EXPECT_CONTAINS(jsonError("[1]"),
                  "run/summary.json: the top level is an array, expected an object");
  EXPECT_CONTAINS(jsonError("{\"a\": 1, \"a\": 2}"),
                  "the key 'a' appears twice (at the top level)");
  EXPECT_CONTAINS(jsonError("{\"x\": [{\"a\": 1, \"a\": 2}]}"),
                  "the key 'a' appears twice (at x[0])");
  EXPECT_CONTAINS(jsonError("{\"x\": 1e400}"),
                  "not valid JSON (line 1, column 11: number overflow parsing '1e400')");
  EXPECT_CONTAINS(jsonError("{\"x\":" + std::string(63, '[') + std::string(63, ']') + "}"),
                  "(no error)");
  EXPECT_CONTAINS(jsonError("{\"x\":" + std::string(64, '[') + std::string(64, ']') + "}"),
                  "nested deeper than 64 levels");
  EXPECT_CONTAINS(jsonError("{\"status\": 3}"),
                  "run/summary.json: status is a number, expected a string");
  EXPECT_CONTAINS(jsonError("{\"solver_iterations\": 2.5}"),
                  "solver_iterations is 2.500000, expected a whole number");
  EXPECT_CONTAINS(jsonError("{\"solver_iterations\": 1e10}"), "expected a whole number");
  EXPECT_CONTAINS(jsonError("{\"mpc_iterations\": {}}"),
                  "mpc_iterations is an object, expected an array");
  EXPECT_CONTAINS(jsonError("{\"mpc_iterations\": [3]}"),
                  "mpc_iterations[0] is a number, expected an object");
  const std::string it = "{\"t\": 0, \"status\": \"success\", \"solver_iterations\": 3, ";
  EXPECT_CONTAINS(jsonError("{\"mpc_iterations\": [" + it + "\"solve_time_s\": 1}, {\"t\": 1}]}"),
                  "mpc_iterations[1].status is missing");
  EXPECT_CONTAINS(jsonError("{\"mpc_iterations\": [" + it + "\"solve_time_s\": \"1\"}]}"),
                  "mpc_iterations[0].solve_time_s is a string, expected a number or null");
  EXPECT_CONTAINS(
      jsonError("{\"mpc_iterations\": [" + it + "\"solve_time_s\": 1, \"used_fallback\": 0}]}"),
      "mpc_iterations[0].used_fallback is a number, expected true or false");
  EXPECT_CONTAINS(jsonError("{\"message\": \"\xff\"}"), "not valid JSON");
}

}  // namespace
}  // namespace ocelot
