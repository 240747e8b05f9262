#include "ocelot/output.hpp"

#include <unistd.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <sstream>

#include "ocelot/error.hpp"

namespace ocelot {

void writeFileAtomic(const std::string& path, const std::string& content) {
  const std::string tmp = path + ".tmp" + std::to_string(::getpid());
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw Error("cannot write " + tmp);
    out << content;
    out.flush();
    if (!out) throw Error("writing " + tmp + " failed (disk full?)");
  }
  if (std::rename(tmp.c_str(), path.c_str()) != 0) {
    std::remove(tmp.c_str());
    throw Error("cannot replace " + path);
  }
}

std::string jsonEscape(const std::string& s) {
  std::string out = "\"";
  for (char ch : s) {
    switch (ch) {
      case '"':
        out += "\\\"";
        break;
      case '\\':
        out += "\\\\";
        break;
      case '\n':
        out += "\\n";
        break;
      case '\t':
        out += "\\t";
        break;
      default:
        if (static_cast<unsigned char>(ch) < 0x20) {
          char buf[8];
          std::snprintf(buf, sizeof buf, "\\u%04x", ch);
          out += buf;
        } else {
          out += ch;
        }
    }
  }
  return out + "\"";
}

std::string jsonNumber(double v) {
  if (!std::isfinite(v)) return "null";
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

TrajectoryCsv::TrajectoryCsv(std::string path, const VariableLayout& layout)
    : path_(std::move(path)) {
  header_.push_back("time");
  // Columns follow the knot vector z = [states, controls, parameters].
  for (int i = 0; i < layout.knotSize(); ++i) header_.push_back(layout.componentName(i));
  flush();
}

void TrajectoryCsv::append(const std::vector<double>& times,
                           const std::vector<std::vector<double>>& knots) {
  std::ostringstream os;
  os.precision(10);
  for (size_t r = 0; r < knots.size(); ++r) {
    os << times[r];
    for (double v : knots[r]) os << ',' << v;
    os << '\n';
  }
  body_ += os.str();
  flush();
}

void TrajectoryCsv::replace(const std::vector<double>& times,
                            const std::vector<std::vector<double>>& knots) {
  body_.clear();
  append(times, knots);
}

void TrajectoryCsv::flush() {
  std::string content;
  for (size_t i = 0; i < header_.size(); ++i) content += (i ? "," : "") + header_[i];
  content += '\n';
  content += body_;
  writeFileAtomic(path_, content);
}

std::string summaryJson(const SummaryData& s) {
  std::ostringstream os;
  os << "{\n";
  os << "  \"status\": " << jsonEscape(s.status) << ",\n";
  os << "  \"objective\": " << jsonNumber(s.objective) << ",\n";
  os << "  \"solver_iterations\": " << s.solver_iterations << ",\n";
  os << "  \"solve_time_s\": " << jsonNumber(s.solve_time_s) << ",\n";
  os << "  \"max_constraint_violation\": " << jsonNumber(s.max_constraint_violation) << ",\n";
  os << "  \"worst_constraint\": " << jsonEscape(s.worst_constraint) << ",\n";
  os << "  \"message\": " << jsonEscape(s.message);
  if (s.is_mpc) {
    os << ",\n  \"mpc_iterations\": [";
    for (size_t i = 0; i < s.mpc_iterations.size(); ++i) {
      const auto& r = s.mpc_iterations[i];
      os << (i ? "," : "") << "\n    {\"t\": " << jsonNumber(r.t)
         << ", \"solve_time_s\": " << jsonNumber(r.solve_time_s)
         << ", \"eval_time_s\": " << jsonNumber(r.eval_time_s)
         << ", \"linear_solver_time_s\": " << jsonNumber(r.linear_solver_time_s)
         << ", \"solver_iterations\": " << r.solver_iterations
         << ", \"status\": " << jsonEscape(solveStatusName(r.status))
         << ", \"objective\": " << jsonNumber(r.objective)
         << ", \"used_fallback\": " << (r.used_fallback ? "true" : "false")
         << ", \"applied_unconverged\": " << (r.applied_unconverged ? "true" : "false") << "}";
    }
    os << "\n  ]";
  }
  for (const auto& [k, v] : s.extra) os << ",\n  " << jsonEscape(k) << ": " << v;
  os << "\n}\n";
  return os.str();
}

}  // namespace ocelot
