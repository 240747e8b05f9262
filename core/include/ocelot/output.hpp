#pragma once
// Result files, written as a run goes and replaced atomically and durably (a new temporary file
// in the same directory, fsync, rename, fsync of the directory), so an interrupted run leaves
// valid files covering every finished iteration. Formats and guarantees:
// docs/output-formats.md, docs/reliability.md.
#include <string>
#include <utility>
#include <vector>

#include "ocelot/mpc.hpp"
#include "ocelot/variables.hpp"

namespace ocelot {

// Atomically replace `path` with `content`. The temporary file is created exclusively
// (O_EXCL: a planted file or symlink is never followed) and removed on any failure. Throws
// Error naming the file, the failed step and the system's reason.
void writeFileAtomic(const std::string& path, const std::string& content);

// A JSON string literal of `s`: quotes, backslashes and control characters escaped, valid
// UTF-8 kept, every byte of invalid UTF-8 replaced by U+FFFD.
std::string jsonEscape(const std::string& s);
std::string jsonNumber(double v);  // null for NaN/Inf

class TrajectoryCsv {
 public:
  // Writes the header row (RFC 4180: names holding a comma, quote, CR or LF are quoted).
  TrajectoryCsv(std::string path, const VariableLayout& layout);
  // Append rows (time + knot vector) and rewrite the file.
  void append(const std::vector<double>& times, const std::vector<std::vector<double>>& knots);
  void replace(const std::vector<double>& times, const std::vector<std::vector<double>>& knots);
  const std::vector<std::string>& header() const { return header_; }
  long rows() const { return rows_; }  // data rows in the file

 private:
  void flush();
  std::string path_;
  std::vector<std::string> header_;
  std::string body_;
  long rows_ = 0;
};

struct SummaryData {
  std::string status = "running";
  // The data rows of trajectory.csv this summary covers: the file holds at least these, and
  // after a SIGKILL possibly one more iteration's rows that are not listed here.
  long trajectory_rows = 0;
  double objective = 0.0;
  int solver_iterations = 0;
  double solve_time_s = 0.0;
  double max_constraint_violation = 0.0;
  std::string worst_constraint;
  std::string message;
  bool is_mpc = false;
  std::vector<MpcIterationRecord> mpc_iterations;
  std::vector<std::pair<std::string, std::string>> extra;  // key -> raw JSON value
};

std::string summaryJson(const SummaryData& s);

// An exclusive lock on an output folder, DIR/.ocelot.lock (flock), held while the object lives;
// the kernel releases it when the process ends, however it ends. The file holds the pid of the
// run that holds it.
class OutputDirLock {
 public:
  // Throws Error naming DIR and the other run's pid when another process holds the lock.
  explicit OutputDirLock(const std::string& dir);
  ~OutputDirLock();
  OutputDirLock(const OutputDirLock&) = delete;
  OutputDirLock& operator=(const OutputDirLock&) = delete;

 private:
  int fd_ = -1;
};

// What `ocelot plot` writes into DIR/plots: per figure, FIGURE.png, FIGURE.svg, FIGURE.gp and
// the figure's data files.
const std::vector<std::pair<std::string, std::vector<std::string>>>& plotFigureFiles();

// Removes from DIR every file that ocelot writes (`run`, `view`, `plot`; temporary files left by
// a killed writer included) and nothing else, summary.json first, so that a run starting into
// DIR never sits next to an earlier run's files. Returns the paths it removed.
std::vector<std::string> removeRunOutputs(const std::string& dir);

}  // namespace ocelot
