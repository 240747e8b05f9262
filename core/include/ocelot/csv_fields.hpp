#pragma once
// Fields of a trajectory.csv line (RFC 4180): `ocelot run` writes them, `ocelot plot`,
// `ocelot view` and the walking metrics read them the same way.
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

// A field as RFC 4180 writes it: in double quotes, its quotes doubled, when it holds a comma, a
// quote, CR or LF, or starts or ends with a blank (which the reader would trim); as it is
// otherwise.
inline std::string quoteField(const std::string& field) {
  const bool quote = field.find_first_of(",\"\r\n") != std::string::npos ||
                     (!field.empty() && trim(field).size() != field.size());
  if (!quote) return field;
  std::string out = "\"";
  for (char c : field) out += c == '"' ? std::string("\"\"") : std::string(1, c);
  return out + "\"";
}

// The comma-separated fields of a line; a trailing comma gives an empty last field. An
// unquoted field is trimmed; a quoted one ("a,b" or "say ""hi""") is taken as written, its
// doubled quotes made single (a field holding a line break spans lines: it needs a record
// reader, not this).
inline std::vector<std::string> splitFields(const std::string& line) {
  std::vector<std::string> out;
  size_t pos = 0;
  while (true) {
    const size_t first = line.find_first_not_of(" \t", pos);
    if (first != std::string::npos && line[first] == '"') {
      std::string field;
      size_t i = first + 1;
      for (; i < line.size(); ++i) {
        if (line[i] != '"') {
          field += line[i];
        } else if (i + 1 < line.size() && line[i + 1] == '"') {
          field += '"';
          ++i;
        } else {
          ++i;  // the closing quote
          break;
        }
      }
      const size_t comma = line.find(',', i);
      field += trim(line.substr(i, comma == std::string::npos ? std::string::npos : comma - i));
      out.push_back(field);
      if (comma == std::string::npos) return out;
      pos = comma + 1;
      continue;
    }
    const size_t comma = line.find(',', pos);
    out.push_back(
        trim(line.substr(pos, comma == std::string::npos ? std::string::npos : comma - pos)));
    if (comma == std::string::npos) return out;
    pos = comma + 1;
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
