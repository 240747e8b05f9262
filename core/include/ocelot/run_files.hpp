#pragma once
// Readers of the files a run writes (docs/output-formats.md): trajectory.csv and
// summary.json. `ocelot plot`, the walking metrics and the fuzzers read them through
// here, so every reader takes the same input the same way. Files are read with
// readInputFile (regular files only, bounded size); every error names the file and
// the line (CSV) or the key (JSON).
#include <cstddef>
#include <limits>
#include <string>
#include <utility>
#include <vector>

#include "ocelot/file.hpp"

namespace ocelot {

// ---- trajectory.csv ---------------------------------------------------------------

// A header row of RFC 4180 fields (quoted or not; "" is a quote inside quotes; CRLF
// or LF line ends; spaces around unquoted fields are dropped) whose first field is
// `time`, then one row of finite numbers per knot, as wide as the header. Blank lines
// are skipped.
struct TrajectoryTable {
  std::string source;               // the file, for messages
  std::vector<std::string> header;  // `time` first; names are unique and not empty
  std::vector<double> values;       // the rows, one after the other
  // A last line without a line end was cut while being written (its last number may
  // be cut too): it is left out and described here ("line 43: 4 of 9 fields, no line
  // end"). Empty when the file ends with a line end.
  std::string partial_last_line;

  std::size_t numColumns() const { return header.size(); }
  std::size_t numRows() const { return header.empty() ? 0 : values.size() / header.size(); }
  double at(std::size_t row, std::size_t column) const {
    return values[row * header.size() + column];
  }
  // The index of a column, or -1.
  int column(const std::string& name) const;
  std::vector<double> columnValues(std::size_t column) const;
};

// Parses trajectory.csv text. Throws Error "<source>:<line>: what" for an empty text,
// a header cut inside (no line end), a first field other than `time`, an empty or
// repeated name, a row with more or fewer fields than the header, a field that is not
// a finite number (naming its column), and a malformed quoted field.
TrajectoryTable parseTrajectoryCsv(const std::string& text, const std::string& source);
// Reads and parses a trajectory.csv (Error from readInputFile when it cannot be read).
TrajectoryTable readTrajectoryFile(const std::string& path,
                                   std::size_t max_bytes = kMaxInputFileBytes);

// ---- summary.json ------------------------------------------------------------------

// A value of a JSON document (hooks add keys of their own to summary.json). Numbers
// are finite; null stands for a non-finite one (as the writer writes it).
struct JsonValue {
  enum class Kind { Null, Bool, Number, String, Array, Object };
  Kind kind = Kind::Null;
  bool boolean = false;
  double number = std::numeric_limits<double>::quiet_NaN();
  std::string text;
  std::vector<JsonValue> items;                            // Array
  std::vector<std::pair<std::string, JsonValue>> members;  // Object, keys unique

  const JsonValue* find(const std::string& key) const;
  // NaN unless the key holds a number.
  double numberOr(const std::string& key) const;
  // Empty unless the key holds a string.
  std::string stringOr(const std::string& key) const;
};

// One element of mpc_iterations.
struct SummaryIteration {
  double t = std::numeric_limits<double>::quiet_NaN();
  double solve_time_s = std::numeric_limits<double>::quiet_NaN();
  double eval_time_s = std::numeric_limits<double>::quiet_NaN();
  double linear_solver_time_s = std::numeric_limits<double>::quiet_NaN();
  int solver_iterations = 0;
  int linearizations = -1;  // -1: not reported (or a run before they were)
  int qp_iterations = -1;
  double factorization_time_s = std::numeric_limits<double>::quiet_NaN();
  int softened_rows = 0;
  double softened_violation = 0.0;
  std::string softened_worst;
  std::string status;
  double objective = std::numeric_limits<double>::quiet_NaN();
  bool used_fallback = false;
  bool applied_unconverged = false;
};

// The keys the core writes; a number written as null (non-finite) reads as NaN.
struct RunSummary {
  std::string source;
  std::string status;
  double objective = std::numeric_limits<double>::quiet_NaN();
  int solver_iterations = 0;
  double solve_time_s = std::numeric_limits<double>::quiet_NaN();
  double max_constraint_violation = std::numeric_limits<double>::quiet_NaN();
  std::string worst_constraint;
  std::string message;
  bool has_mpc_iterations = false;  // a receding-horizon run
  std::vector<SummaryIteration> mpc_iterations;
  JsonValue document;  // the whole file, for the keys hooks add
};

// Parses summary.json text. Throws Error "<source>: ..." for text that is not JSON
// (with line and column), a top level that is not an object, a repeated key, nesting
// deeper than 64 levels, more than 4 Mi values, a number out of double's range, a
// core key of the wrong type, and an mpc_iterations element that lacks t, status,
// solver_iterations or solve_time_s; the key is named ("mpc_iterations[3].status").
RunSummary parseSummaryJson(const std::string& text, const std::string& source);
RunSummary readSummaryFile(const std::string& path, std::size_t max_bytes = kMaxInputFileBytes);

}  // namespace ocelot
