#pragma once
// Result files, written as a run goes and replaced atomically (write to a
// temporary file in the same directory, then rename), so an interrupted run
// leaves valid files covering every finished iteration. Formats: docs/output-formats.md.
#include <string>
#include <utility>
#include <vector>

#include "ocelot/mpc.hpp"
#include "ocelot/variables.hpp"

namespace ocelot {

// Atomically replace `path` with `content`. Throws Error naming the file.
void writeFileAtomic(const std::string& path, const std::string& content);

std::string jsonEscape(const std::string& s);
std::string jsonNumber(double v);  // null for NaN/Inf

class TrajectoryCsv {
 public:
  TrajectoryCsv(std::string path, const VariableLayout& layout);
  // Append rows (time + knot vector) and rewrite the file.
  void append(const std::vector<double>& times, const std::vector<std::vector<double>>& knots);
  void replace(const std::vector<double>& times, const std::vector<std::vector<double>>& knots);
  const std::vector<std::string>& header() const { return header_; }

 private:
  void flush();
  std::string path_;
  std::vector<std::string> header_;
  std::string body_;
};

struct SummaryData {
  std::string status = "running";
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

}  // namespace ocelot
