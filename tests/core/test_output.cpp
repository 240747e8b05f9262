// The result files: atomic, exclusive temporary files, write failures, JSON and CSV encoding,
// the output-folder lock and the removal of an earlier run's files.
#include <sys/resource.h>
#include <unistd.h>

#include <csignal>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>

#include "ocelot/csv_fields.hpp"
#include "ocelot/error.hpp"
#include "ocelot/output.hpp"
#include "test_support.hpp"

namespace fs = std::filesystem;
using namespace ocelot;

namespace {

std::string readFile(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

fs::path freshDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("ocelot_output_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

std::vector<std::string> filesIn(const fs::path& dir) {
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(dir)) names.push_back(e.path().filename().string());
  std::sort(names.begin(), names.end());
  return names;
}

// RFC 4180 records of a whole text, written independently of the reader under test.
std::vector<std::vector<std::string>> parseRfc4180(const std::string& text) {
  std::vector<std::vector<std::string>> records(1);
  std::string field;
  bool quoted = false, was_quoted = false;
  for (size_t i = 0; i < text.size(); ++i) {
    const char c = text[i];
    if (quoted) {
      if (c == '"' && i + 1 < text.size() && text[i + 1] == '"') {
        field += '"';
        ++i;
      } else if (c == '"') {
        quoted = false;
      } else {
        field += c;
      }
    } else if (c == '"' && field.empty() && !was_quoted) {
      quoted = was_quoted = true;
    } else if (c == ',' || c == '\n') {
      records.back().push_back(field);
      field.clear();
      was_quoted = false;
      if (c == '\n') records.emplace_back();
    } else {
      field += c;
    }
  }
  if (records.back().empty()) records.pop_back();
  return records;
}

// In a child process: writes 5000 bytes with files limited to 1000, exits 3 with the error.
[[noreturn]] void writeUnderAFileSizeLimit(const std::string& path) {
  std::signal(SIGXFSZ, SIG_IGN);  // the write fails with EFBIG instead of killing the child
  const rlimit limit{1000, 1000};
  setrlimit(RLIMIT_FSIZE, &limit);
  try {
    writeFileAtomic(path, std::string(5000, 'x'));
  } catch (const Error& e) {
    std::cerr << e.what() << "\n";
    std::exit(3);
  }
  std::exit(0);
}

}  // namespace

// A file planted at the temporary name (a symlink to a victim, or to a path that does not
// exist) is neither followed nor reused: the victim keeps its content, nothing is created.
TEST(OutputFiles, TemporaryFileNeverFollowsAPlantedSymlink) {
  const fs::path dir = freshDir("symlink");
  const fs::path target = dir / "summary.json", victim = dir / "victim.txt";
  std::ofstream(victim) << "precious\n";
  const std::string planted = target.string() + ".tmp" + std::to_string(::getpid());
  fs::create_symlink(victim, planted);
  writeFileAtomic(target.string(), "{}\n");
  EXPECT_EQ(readFile(victim), "precious\n");
  EXPECT_EQ(readFile(target), "{}\n");
  EXPECT_TRUE(fs::is_symlink(planted));

  const fs::path nowhere = dir / "created_by_the_writer";
  fs::remove(planted);
  fs::create_symlink(nowhere, planted);
  writeFileAtomic(target.string(), "{\"a\": 1}\n");
  EXPECT_FALSE(fs::exists(nowhere));
  EXPECT_EQ(readFile(target), "{\"a\": 1}\n");
  // Only the planted link is left besides the files.
  EXPECT_EQ(filesIn(dir),
            (std::vector<std::string>{"summary.json", fs::path(planted).filename().string(),
                                      "victim.txt"}));
}

// A write that the kernel stops (here a file-size limit, RLIMIT_FSIZE, in a child process:
// EFBIG after a short write) removes its temporary file, leaves the target as it was, and the
// error names the file and the reason.
TEST(OutputFiles, AFailedWriteRemovesItsTemporaryFileAndNamesIt) {
  GTEST_FLAG_SET(death_test_style, "threadsafe");
  const fs::path dir = freshDir("full");
  const fs::path target = dir / "trajectory.csv";
  writeFileAtomic(target.string(), "time\n0\n");
  EXPECT_EXIT(
      writeUnderAFileSizeLimit(target.string()), testing::ExitedWithCode(3),
      "cannot write .*trajectory.csv: writing its temporary file .*trajectory.csv.tmp[0-9]+ "
      "failed: File too large \\(the temporary file was removed");
  EXPECT_EQ(filesIn(dir), std::vector<std::string>{"trajectory.csv"});
  EXPECT_EQ(readFile(target), "time\n0\n");
}

// summary.json parses as JSON (a strict parser, which also checks UTF-8) for names holding
// quotes, backslashes, control characters, valid and invalid UTF-8; valid UTF-8 is kept and
// each byte that is not UTF-8 becomes U+FFFD.
TEST(OutputFiles, SummaryJsonIsValidJsonForAnyName) {
  const std::string fffd = "\xEF\xBF\xBD";
  const std::vector<std::pair<std::string, std::string>> names = {
      {"plain", "plain"},
      {"say \"hi\"", "say \"hi\""},
      {"back\\slash\\", "back\\slash\\"},
      {"ctl\x01\x1f\b\f\n\r\t\x7f end", "ctl\x01\x1f\b\f\n\r\t\x7f end"},
      {std::string("nul\0x", 5), std::string("nul\0x", 5)},
      {"caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\xA6\xB6", "caf\xC3\xA9 \xE2\x82\xAC \xF0\x9F\xA6\xB6"},
      {"lone \x80 byte", "lone " + fffd + " byte"},
      {"cut \xE2\x82", "cut " + fffd + fffd},
      {"overlong \xC0\xAF", "overlong " + fffd + fffd},
      {"surrogate \xED\xA0\x80", "surrogate " + fffd + fffd + fffd},
      {"too high \xF4\x90\x80\x80", "too high " + fffd + fffd + fffd + fffd},
      {"latin1 \xE9t\xE9", "latin1 " + fffd + "t" + fffd},
  };
  for (const auto& [name, expected] : names) {
    SummaryData s;
    s.status = name;
    s.worst_constraint = name;
    s.message = name;
    s.is_mpc = true;
    s.mpc_iterations.resize(1);
    s.extra = {{name, "1"}};
    const std::string text = summaryJson(s);
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const std::exception& e) {
      ADD_FAILURE() << "not valid JSON for name '" << name << "': " << e.what() << "\n" << text;
      continue;
    }
    EXPECT_EQ(j["status"], expected) << text;
    EXPECT_EQ(j["worst_constraint"], expected) << text;
    EXPECT_EQ(j["message"], expected) << text;
    EXPECT_TRUE(j.contains(expected)) << text;
  }
}

// The header of trajectory.csv is RFC 4180: names with a comma, a quote or a line break (or a
// blank at an end) are quoted, their quotes doubled; other names are written as they are.
TEST(OutputFiles, TrajectoryCsvHeaderIsRfc4180ForAnyName) {
  const std::vector<std::string> names = {"z,y",      "z\ny",  "say \"hi\"",
                                          "cr\rhere", " pad ", "plain"};
  VariableLayout layout;
  for (const auto& n : names) {
    VariableSpec v;
    v.name = n;
    layout.declare(v);
  }
  layout.finalize();
  const fs::path dir = freshDir("csv");
  TrajectoryCsv csv((dir / "trajectory.csv").string(), layout);
  csv.append({0.5}, {std::vector<double>(names.size(), 1.0)});
  const std::string text = readFile(dir / "trajectory.csv");
  const auto records = parseRfc4180(text);
  ASSERT_EQ(records.size(), 2u) << text;
  std::vector<std::string> expected = {"time"};
  expected.insert(expected.end(), names.begin(), names.end());
  EXPECT_EQ(records[0], expected) << text;
  EXPECT_EQ(records[1].size(), expected.size()) << text;
  EXPECT_EQ(csv.rows(), 1);
  // Names without a line break read back through the readers' field splitter.
  EXPECT_EQ(csv::splitFields("time,\"z,y\",\"say \"\"hi\"\"\",\" pad \",plain"),
            (std::vector<std::string>{"time", "z,y", "say \"hi\"", " pad ", "plain"}));
  EXPECT_EQ(csv::splitFields(" 1, 2.5 ,"), (std::vector<std::string>{"1", "2.5", ""}));
}

// One run at a time per folder: a second lock on it (another process, or this one) is refused,
// naming the folder and the holder's pid; the lock ends with its holder.
TEST(OutputFiles, TheOutputFolderLockRefusesASecondHolder) {
  const fs::path dir = freshDir("lock");
  {
    OutputDirLock first(dir.string());
    EXPECT_EQ(readFile(dir / ".ocelot.lock"), std::to_string(::getpid()) + "\n");
    expectErrorContaining<Error>(
        [&] { OutputDirLock second(dir.string()); },
        {"the output folder " + dir.string() + " is in use", "(pid " + std::to_string(::getpid())});
  }
  OutputDirLock again(dir.string());  // released with the first
}

// A new run removes what ocelot wrote of an earlier one, temporary files a killed writer left
// included, and nothing the user put there.
TEST(OutputFiles, RemoveRunOutputsRemovesOnlyOcelotsFiles) {
  const fs::path dir = freshDir("stale");
  fs::create_directories(dir / "plots");
  for (const char* f :
       {"summary.json", "trajectory.csv", "config.yaml", "visual.json", "visual.csv",
        "link_poses.csv", "replay.html", "summary.json.tmp123", "trajectory.csv.tmp45.2",
        "notes.txt", "summary.json.bak", "trajectory.csv.tmpx", "plots/com_position.png",
        "plots/com_position.svg", "plots/com_position.gp", "plots/contact_forces.dat",
        "plots/mpc_timing.dat", "plots/my_figure.png"})
    std::ofstream(dir / f) << "x";
  fs::create_directories(dir / "results");
  const auto removed = removeRunOutputs(dir.string());
  EXPECT_EQ(removed.size(), 14u);
  EXPECT_EQ(removed.front(), (dir / "summary.json").string());
  EXPECT_EQ(filesIn(dir), (std::vector<std::string>{"notes.txt", "plots", "results",
                                                    "summary.json.bak", "trajectory.csv.tmpx"}));
  EXPECT_EQ(filesIn(dir / "plots"), std::vector<std::string>{"my_figure.png"});
  fs::remove(dir / "plots" / "my_figure.png");
  std::ofstream(dir / "plots" / "mpc_timing.png") << "x";
  removeRunOutputs(dir.string());
  EXPECT_FALSE(fs::exists(dir / "plots"));  // emptied: removed
}
