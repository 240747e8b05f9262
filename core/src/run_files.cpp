#include "ocelot/run_files.hpp"

#include <charconv>
#include <cmath>
#include <nlohmann/json.hpp>
#include <unordered_set>

#include "ocelot/error.hpp"

namespace ocelot {

// ---- trajectory.csv ---------------------------------------------------------------

int TrajectoryTable::column(const std::string& name) const {
  for (std::size_t i = 0; i < header.size(); ++i)
    if (header[i] == name) return static_cast<int>(i);
  return -1;
}

std::vector<double> TrajectoryTable::columnValues(std::size_t c) const {
  std::vector<double> v;
  v.reserve(numRows());
  for (std::size_t r = 0; r < numRows(); ++r) v.push_back(at(r, c));
  return v;
}

namespace {

struct CsvRecord {
  std::vector<std::string> fields;
  int line = 0;        // where the record starts
  bool ended = false;  // by a line end; false: by the end of the text
};

bool isBlank(char c) {
  return c == ' ' || c == '\t';
}

// RFC 4180 records, one at a time; a quoted field may hold commas, quotes ("") and
// line ends.
class CsvScanner {
 public:
  CsvScanner(const std::string& text, const std::string& source) : s_(text), source_(source) {}

  bool next(CsvRecord& r) {
    if (i_ >= s_.size()) return false;
    r.fields.clear();
    r.line = line_;
    r.ended = false;
    while (true) {
      r.fields.push_back(field(r));
      if (i_ >= s_.size()) return true;  // the text ends inside the record
      if (s_[i_] == ',') {
        ++i_;
        continue;
      }
      ++i_;  // the line end: field() stops only at ',', '\n' or the end
      ++line_;
      r.ended = true;
      return true;
    }
  }

 private:
  [[noreturn]] void fail(int line, const std::string& what) const {
    throw Error(source_ + ":" + std::to_string(line) + ": " + what);
  }

  std::string field(const CsvRecord& r) {
    const std::size_t n = s_.size();
    while (i_ < n && isBlank(s_[i_])) ++i_;
    std::string out;
    if (i_ < n && s_[i_] == '"') {
      ++i_;
      while (true) {
        if (i_ >= n) return out;  // cut inside the quotes: the record is partial
        const char c = s_[i_++];
        if (c == '"') {
          if (i_ < n && s_[i_] == '"') {
            out += '"';
            ++i_;
            continue;
          }
          break;
        }
        if (c == '\n') ++line_;
        out += c;
      }
      while (i_ < n && (isBlank(s_[i_]) || (s_[i_] == '\r' && (i_ + 1 == n || s_[i_ + 1] == '\n'))))
        ++i_;
      if (i_ < n && s_[i_] != ',' && s_[i_] != '\n')
        fail(line_, "text after the closing quote of field " + std::to_string(r.fields.size() + 1));
      return out;
    }
    const std::size_t start = i_;
    while (i_ < n && s_[i_] != ',' && s_[i_] != '\n') {
      if (s_[i_] == '"')
        fail(line_, "a quote inside unquoted field " + std::to_string(r.fields.size() + 1) +
                        " (quote the whole field)");
      ++i_;
    }
    std::size_t end = i_;
    while (end > start && (isBlank(s_[end - 1]) || s_[end - 1] == '\r')) --end;
    return s_.substr(start, end - start);
  }

  const std::string& s_;
  const std::string& source_;
  std::size_t i_ = 0;
  int line_ = 1;
};

bool isBlankRecord(const CsvRecord& r) {
  return r.fields.size() == 1 && r.fields[0].empty();
}

// A finite decimal number, nothing else in the field (a leading '+' is accepted).
bool parseFinite(const std::string& f, double& v, bool& finite) {
  const char* begin = f.data();
  const char* end = f.data() + f.size();
  if (begin != end && *begin == '+' && end - begin > 1 && begin[1] != '-' && begin[1] != '+')
    ++begin;
  if (begin == end) return false;
  const auto [ptr, ec] = std::from_chars(begin, end, v);
  if (ptr != end) return false;
  finite = ec == std::errc() && std::isfinite(v);
  return ec == std::errc() || ec == std::errc::result_out_of_range;
}

}  // namespace

TrajectoryTable parseTrajectoryCsv(const std::string& text, const std::string& source) {
  TrajectoryTable t;
  t.source = source;
  auto fail = [&](int line, const std::string& what) {
    throw Error(source + ":" + std::to_string(line) + ": " + what);
  };
  CsvScanner scanner(text, source);
  CsvRecord r;
  bool have_header = false;
  while (scanner.next(r)) {
    if (!have_header) {
      if (isBlankRecord(r) && r.ended) continue;
      if (!r.ended) fail(r.line, "the header row has no line end (the file was cut inside it)");
      if (r.fields[0] != "time")
        fail(r.line, "the header's first column is '" + r.fields[0] + "', expected 'time'");
      std::unordered_set<std::string> seen;
      for (std::size_t i = 0; i < r.fields.size(); ++i) {
        if (r.fields[i].empty())
          fail(r.line, "header column " + std::to_string(i + 1) + " has no name");
        if (!seen.insert(r.fields[i]).second) {
          std::size_t first = 0;
          while (r.fields[first] != r.fields[i]) ++first;
          fail(r.line, "column '" + r.fields[i] + "' appears twice (columns " +
                           std::to_string(first + 1) + " and " + std::to_string(i + 1) + ")");
        }
      }
      t.header = r.fields;
      have_header = true;
      continue;
    }
    if (isBlankRecord(r)) continue;
    const std::size_t ncol = t.header.size();
    if (!r.ended) {
      t.partial_last_line = "line " + std::to_string(r.line) + ": " +
                            std::to_string(r.fields.size()) + " of " + std::to_string(ncol) +
                            " fields, no line end";
      break;
    }
    if (r.fields.size() != ncol)
      fail(r.line, "ragged row: " + std::to_string(r.fields.size()) + " fields, the header has " +
                       std::to_string(ncol));
    for (std::size_t c = 0; c < ncol; ++c) {
      const std::string& f = r.fields[c];
      double v = 0.0;
      bool finite = false;
      const std::string where =
          "column '" + t.header[c] + "' (field " + std::to_string(c + 1) + "): '" + f + "'";
      if (!parseFinite(f, v, finite)) fail(r.line, where + " is not a number");
      if (!finite) fail(r.line, where + " is not a finite number");
      t.values.push_back(v);
    }
  }
  if (!have_header) fail(1, "empty file (no header row)");
  return t;
}

TrajectoryTable readTrajectoryFile(const std::string& path, std::size_t max_bytes) {
  return parseTrajectoryCsv(readInputFile(path, "trajectory file", max_bytes), path);
}

// ---- summary.json ------------------------------------------------------------------

const JsonValue* JsonValue::find(const std::string& key) const {
  for (const auto& [k, v] : members)
    if (k == key) return &v;
  return nullptr;
}

double JsonValue::numberOr(const std::string& key) const {
  const JsonValue* v = find(key);
  return v && v->kind == Kind::Number ? v->number : std::numeric_limits<double>::quiet_NaN();
}

std::string JsonValue::stringOr(const std::string& key) const {
  const JsonValue* v = find(key);
  return v && v->kind == Kind::String ? v->text : std::string();
}

namespace {

constexpr std::size_t kMaxJsonDepth = 64;
constexpr std::size_t kMaxJsonValues = std::size_t{1} << 22;

using Json = nlohmann::json;

// Builds a JsonValue through nlohmann-json's SAX parser, bounded in depth and size.
class JsonBuilder : public nlohmann::json_sax<Json> {
 public:
  explicit JsonBuilder(const std::string& text) : text_(text) {}

  JsonValue root;
  std::string error;  // set when the parse stopped

  bool null() override { return add(JsonValue{}); }
  bool boolean(bool b) override {
    JsonValue v;
    v.kind = JsonValue::Kind::Bool;
    v.boolean = b;
    return add(std::move(v));
  }
  bool number_integer(number_integer_t n) override { return number(static_cast<double>(n)); }
  bool number_unsigned(number_unsigned_t n) override { return number(static_cast<double>(n)); }
  bool number_float(number_float_t x, const string_t&) override { return number(x); }
  bool string(string_t& s) override {
    JsonValue v;
    v.kind = JsonValue::Kind::String;
    v.text = std::move(s);
    return add(std::move(v));
  }
  bool binary(binary_t&) override { return stop("binary values are not JSON"); }
  bool start_object(std::size_t) override { return open(JsonValue::Kind::Object); }
  bool key(string_t& k) override {
    if (!keys_.back().insert(k).second) return stop("the key '" + k + "' appears twice", false);
    stack_.back()->members.emplace_back(std::move(k), JsonValue{});
    return true;
  }
  bool end_object() override {
    stack_.pop_back();
    keys_.pop_back();
    return true;
  }
  bool start_array(std::size_t) override { return open(JsonValue::Kind::Array); }
  bool end_array() override {
    stack_.pop_back();
    keys_.pop_back();
    return true;
  }
  bool parse_error(std::size_t position, const std::string&,
                   const nlohmann::detail::exception& e) override {
    // e.what(): "[json.exception.parse_error.101] parse error at line 4, column 12: syntax
    // error ..." or "[json.exception.out_of_range.406] number overflow parsing '1e400'".
    std::string what = e.what();
    if (what.rfind("[json.exception.", 0) == 0) what = what.substr(what.find(']') + 2);
    const std::size_t colon = what.find(": ");
    if (what.rfind("parse error at line ", 0) == 0 && colon != std::string::npos)
      what = what.substr(colon + 2);
    std::size_t line = 1, line_start = 0;
    for (std::size_t k = 0; k < position && k < text_.size(); ++k)
      if (text_[k] == '\n') {
        ++line;
        line_start = k + 1;
      }
    error = "not valid JSON (line " + std::to_string(line) + ", column " +
            std::to_string(position - line_start) + ": " + what + ")";
    return false;
  }

 private:
  // The path of the value in open container `depth` at its last element (`next`: one past
  // the last array item), for messages: "mpc_iterations[3].t".
  std::string path(std::size_t depth, bool next) const {
    std::string w;
    for (std::size_t d = 0; d < depth; ++d) {
      const JsonValue* c = stack_[d];
      const bool last = d + 1 == depth;
      if (c->kind == JsonValue::Kind::Object && !c->members.empty())
        w += (w.empty() ? "" : ".") + c->members.back().first;
      else if (c->kind == JsonValue::Kind::Array)
        w += "[" + std::to_string(c->items.size() - (last && next ? 0 : 1)) + "]";
    }
    return w.empty() ? "the top level" : w;
  }
  // Stops the parse; `at_value`: at the next value, else at the innermost open container.
  bool stop(const std::string& what, bool at_value = true) {
    error = what + " (at " +
            (at_value ? path(stack_.size(), true) : path(stack_.size() - 1, false)) + ")";
    return false;
  }
  bool number(double x) {  // finite: nlohmann-json reports an overflow as a parse error
    JsonValue v;
    v.kind = JsonValue::Kind::Number;
    v.number = x;
    return add(std::move(v));
  }
  JsonValue* place(JsonValue v) {
    if (++values_ > kMaxJsonValues) {
      stop("more than " + std::to_string(kMaxJsonValues) + " values");
      return nullptr;
    }
    if (stack_.empty()) {
      root = std::move(v);
      return &root;
    }
    JsonValue& parent = *stack_.back();
    if (parent.kind == JsonValue::Kind::Array) {
      parent.items.push_back(std::move(v));
      return &parent.items.back();
    }
    parent.members.back().second = std::move(v);
    return &parent.members.back().second;
  }
  bool add(JsonValue v) { return place(std::move(v)) != nullptr; }
  bool open(JsonValue::Kind kind) {
    if (stack_.size() >= kMaxJsonDepth)
      return stop("nested deeper than " + std::to_string(kMaxJsonDepth) + " levels");
    JsonValue v;
    v.kind = kind;
    JsonValue* placed = place(std::move(v));
    if (!placed) return false;
    // The parent's vector does not grow while this child is open: the pointer stays valid.
    stack_.push_back(placed);
    keys_.emplace_back();
    return true;
  }

  const std::string& text_;
  std::vector<JsonValue*> stack_;
  std::vector<std::unordered_set<std::string>> keys_;
  std::size_t values_ = 0;
};

const char* kindName(JsonValue::Kind k) {
  switch (k) {
    case JsonValue::Kind::Null:
      return "null";
    case JsonValue::Kind::Bool:
      return "a boolean";
    case JsonValue::Kind::Number:
      return "a number";
    case JsonValue::Kind::String:
      return "a string";
    case JsonValue::Kind::Array:
      return "an array";
    case JsonValue::Kind::Object:
      return "an object";
  }
  return "?";
}

// Typed reads of the core's keys; a missing key leaves the default.
class SummaryFields {
 public:
  SummaryFields(const JsonValue& object, std::string where, const std::string& source)
      : o_(object), where_(std::move(where)), source_(source) {}

  [[noreturn]] void fail(const std::string& key, const std::string& what) const {
    throw Error(source_ + ": " + where_ + key + " " + what);
  }
  const JsonValue* get(const std::string& key, JsonValue::Kind kind, const char* expected,
                       bool null_ok = false) const {
    const JsonValue* v = o_.find(key);
    if (!v || (null_ok && v->kind == JsonValue::Kind::Null)) return nullptr;
    if (v->kind != kind)
      fail(key, std::string("is ") + kindName(v->kind) + ", expected " + expected);
    return v;
  }
  void require(const std::string& key) const {
    if (!o_.find(key)) fail(key, "is missing");
  }
  void number(const std::string& key, double& out) const {
    if (const JsonValue* v = get(key, JsonValue::Kind::Number, "a number or null", true))
      out = v->number;
  }
  void count(const std::string& key, int& out) const {
    const JsonValue* v = get(key, JsonValue::Kind::Number, "a whole number");
    if (!v) return;
    if (v->number != std::floor(v->number) || std::abs(v->number) > 2147483647.0)
      fail(key, "is " + std::to_string(v->number) + ", expected a whole number");
    out = static_cast<int>(v->number);
  }
  void text(const std::string& key, std::string& out) const {
    if (const JsonValue* v = get(key, JsonValue::Kind::String, "a string")) out = v->text;
  }
  void flag(const std::string& key, bool& out) const {
    if (const JsonValue* v = get(key, JsonValue::Kind::Bool, "true or false")) out = v->boolean;
  }

 private:
  const JsonValue& o_;
  std::string where_;
  const std::string& source_;
};

}  // namespace

RunSummary parseSummaryJson(const std::string& text, const std::string& source) {
  RunSummary s;
  s.source = source;
  JsonBuilder builder(text);
  if (!Json::sax_parse(text, &builder)) {
    throw Error(source + ": " + (builder.error.empty() ? "not valid JSON" : builder.error));
  }
  s.document = std::move(builder.root);
  if (s.document.kind != JsonValue::Kind::Object)
    throw Error(source + ": the top level is " + kindName(s.document.kind) +
                ", expected an object");
  const SummaryFields top(s.document, "", source);
  top.text("status", s.status);
  top.number("objective", s.objective);
  top.count("solver_iterations", s.solver_iterations);
  top.number("solve_time_s", s.solve_time_s);
  top.number("max_constraint_violation", s.max_constraint_violation);
  top.text("worst_constraint", s.worst_constraint);
  top.text("message", s.message);
  if (const JsonValue* its = top.get("mpc_iterations", JsonValue::Kind::Array, "an array")) {
    s.has_mpc_iterations = true;
    for (std::size_t i = 0; i < its->items.size(); ++i) {
      const std::string where = "mpc_iterations[" + std::to_string(i) + "]";
      const JsonValue& item = its->items[i];
      if (item.kind != JsonValue::Kind::Object)
        throw Error(source + ": " + where + " is " + kindName(item.kind) + ", expected an object");
      const SummaryFields f(item, where + ".", source);
      for (const char* key : {"t", "status", "solver_iterations", "solve_time_s"}) f.require(key);
      SummaryIteration it;
      f.number("t", it.t);
      f.number("solve_time_s", it.solve_time_s);
      f.number("eval_time_s", it.eval_time_s);
      f.number("linear_solver_time_s", it.linear_solver_time_s);
      f.count("solver_iterations", it.solver_iterations);
      f.count("linearizations", it.linearizations);
      f.count("qp_iterations", it.qp_iterations);
      f.number("factorization_time_s", it.factorization_time_s);
      f.count("softened_rows", it.softened_rows);
      f.number("softened_violation", it.softened_violation);
      f.text("softened_worst", it.softened_worst);
      f.text("status", it.status);
      f.number("objective", it.objective);
      f.flag("used_fallback", it.used_fallback);
      f.flag("applied_unconverged", it.applied_unconverged);
      s.mpc_iterations.push_back(std::move(it));
    }
  }
  return s;
}

RunSummary readSummaryFile(const std::string& path, std::size_t max_bytes) {
  return parseSummaryJson(readInputFile(path, "summary file", max_bytes), path);
}

}  // namespace ocelot
