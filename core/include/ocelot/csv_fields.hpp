#pragma once
// Fields of a trajectory.csv line: `ocelot plot`, `ocelot view` and the walking
// metrics read them the same way.
#include <cstdlib>
#include <string>
#include <vector>

namespace ocelot::csv {

inline std::string trim(const std::string& s) {
  const size_t a = s.find_first_not_of(" \t\r");
  if (a == std::string::npos) return "";
  const size_t b = s.find_last_not_of(" \t\r");
  return s.substr(a, b - a + 1);
}

// The comma-separated fields of a line, trimmed; a trailing comma gives an empty last field.
inline std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> out;
  size_t start = 0;
  while (true) {
    const size_t comma = line.find(',', start);
    out.push_back(
        trim(line.substr(start, comma == std::string::npos ? std::string::npos : comma - start)));
    if (comma == std::string::npos) return out;
    start = comma + 1;
  }
}

// True when the whole (trimmed) field is a number.
inline bool parseNumber(const std::string& field, double& v) {
  const std::string f = trim(field);
  if (f.empty()) return false;
  char* end = nullptr;
  v = std::strtod(f.c_str(), &end);
  return end == f.c_str() + f.size();
}

}  // namespace ocelot::csv
