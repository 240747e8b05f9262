#include "ocelot/params.hpp"

#include <algorithm>
#include <cerrno>
#include <climits>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <sstream>

#include "ocelot/error.hpp"

namespace ocelot {

const char* paramTypeName(ParamType type) {
  switch (type) {
    case ParamType::Bool:
      return "bool";
    case ParamType::Int:
      return "int";
    case ParamType::Double:
      return "double";
    case ParamType::String:
      return "string";
    case ParamType::DoubleList:
      return "list of doubles";
    case ParamType::StringList:
      return "list of strings";
    case ParamType::Map:
      return "map";
    case ParamType::Any:
      return "any";
  }
  return "?";
}

Schema& Schema::add(ParamSpec spec) {
  params_.push_back(std::move(spec));
  return *this;
}
Schema& Schema::required(const std::string& name, ParamType type, const std::string& doc) {
  ParamSpec s;
  s.name = name;
  s.type = type;
  s.doc = doc;
  s.required = true;
  return add(s);
}
Schema& Schema::optional(const std::string& name, ParamType type, const std::string& doc) {
  ParamSpec s;
  s.name = name;
  s.type = type;
  s.doc = doc;
  s.optional = true;
  return add(s);
}
Schema& Schema::withDefault(const std::string& name, ParamType type,
                            const std::string& default_yaml, const std::string& doc) {
  ParamSpec s;
  s.name = name;
  s.type = type;
  s.doc = doc;
  s.default_value = default_yaml;
  return add(s);
}
Schema& Schema::positive() {
  params_.back().min = 0.0;
  params_.back().min_exclusive = true;
  return *this;
}
Schema& Schema::nonNegative() {
  params_.back().min = 0.0;
  return *this;
}
Schema& Schema::range(double lo, double hi) {
  params_.back().min = lo;
  params_.back().max = hi;
  return *this;
}
Schema& Schema::choices(std::vector<std::string> values) {
  params_.back().choices = std::move(values);
  return *this;
}
Schema& Schema::size(int n) {
  params_.back().list_size = n;
  return *this;
}
Schema& Schema::allowInfinite() {
  params_.back().allow_infinite = true;
  return *this;
}
Schema& Schema::allowUnknown(bool allow) {
  allow_unknown_ = allow;
  return *this;
}
const ParamSpec* Schema::find(const std::string& name) const {
  for (const auto& p : params_)
    if (p.name == name) return &p;
  return nullptr;
}

std::string nodeLocation(const YAML::Node& node, const std::string& file) {
  const YAML::Mark m = node.Mark();
  std::ostringstream os;
  os << (file.empty() ? "<config>" : file);
  if (m.line >= 0) os << ":" << m.line + 1 << ":" << m.column + 1;
  return os.str();
}

size_t editDistance(const std::string& a, const std::string& b) {
  std::vector<size_t> prev(b.size() + 1), cur(b.size() + 1);
  for (size_t j = 0; j <= b.size(); ++j) prev[j] = j;
  for (size_t i = 1; i <= a.size(); ++i) {
    cur[0] = i;
    for (size_t j = 1; j <= b.size(); ++j) {
      const size_t sub = prev[j - 1] + (a[i - 1] == b[j - 1] ? 0 : 1);
      cur[j] = std::min({prev[j] + 1, cur[j - 1] + 1, sub});
    }
    std::swap(prev, cur);
  }
  return prev[b.size()];
}

std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates) {
  std::string best;
  size_t best_d = std::string::npos;
  for (const auto& c : candidates) {
    const size_t d = editDistance(word, c);
    if (d < best_d) {
      best_d = d;
      best = c;
    }
  }
  // Accept up to half of the word's length in edits (at least 2).
  if (best_d == std::string::npos || best_d > std::max<size_t>(2, word.size() / 2)) return "";
  return best;
}

namespace {

bool isIntegerText(const std::string& s) {
  const size_t start = (!s.empty() && (s[0] == '+' || s[0] == '-')) ? 1 : 0;
  if (start == s.size()) return false;
  return std::all_of(s.begin() + static_cast<long>(start), s.end(),
                     [](char c) { return c >= '0' && c <= '9'; });
}

}  // namespace

bool isPlainScalar(const YAML::Node& n) {
  // "?": a plain scalar as parsed; "": a node built in code. Quoted scalars carry "!".
  return n.IsScalar() && (n.Tag() == "?" || n.Tag().empty());
}

bool readNumber(const YAML::Node& n, double& out) {
  if (!isPlainScalar(n)) return false;
  const std::string& s = n.Scalar();
  if (s == "inf" || s == "+inf") {
    out = INFINITY;
    return true;
  }
  if (s == "-inf") {
    out = -INFINITY;
    return true;
  }
  double v = 0;
  if (!YAML::convert<double>::decode(n, v)) return false;
  out = v;
  return true;
}

bool readInteger(const YAML::Node& n, int& out) {
  if (!isPlainScalar(n) || !isIntegerText(n.Scalar())) return false;
  errno = 0;
  const long long v = std::strtoll(n.Scalar().c_str(), nullptr, 10);
  if (errno == ERANGE || v < INT_MIN || v > INT_MAX) return false;
  out = static_cast<int>(v);
  return true;
}

bool readBool(const YAML::Node& n, bool& out) {
  if (!isPlainScalar(n) || (n.Scalar() != "true" && n.Scalar() != "false")) return false;
  out = n.Scalar() == "true";
  return true;
}

std::string printableText(const std::string& text, size_t max_chars) {
  std::string out;
  for (size_t i = 0; i < text.size() && i < max_chars; ++i) {
    const unsigned char c = static_cast<unsigned char>(text[i]);
    if (c >= 0x20 && c < 0x7f) {
      out += static_cast<char>(c);
    } else {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\x%02x", c);
      out += buf;
    }
  }
  if (text.size() > max_chars) out += "...";
  return out;
}

std::string describeNode(const YAML::Node& n) {
  if (n.IsSequence()) return "a list";
  if (n.IsMap()) return "a map";
  if (!n.IsScalar()) return "null";
  const std::string text = printableText(n.Scalar(), 40);
  if (n.Tag() == "!") return "the quoted string '\"" + text + "\"'";
  if (!isPlainScalar(n)) return "'" + text + "' tagged " + n.Tag();
  return "'" + text + "'";
}

namespace {

[[noreturn]] void failAt(const YAML::Node& node, const std::string& file,
                         const std::string& context, const std::string& key,
                         const std::string& message) {
  throw ConfigError(nodeLocation(node, file) + ": " + context + ", key '" + key + "': " + message);
}

void checkNumber(const ParamSpec& spec, double v, const YAML::Node& n, const std::string& file,
                 const std::string& context) {
  if (std::isnan(v)) failAt(n, file, context, spec.name, "NaN is not allowed");
  if (std::isinf(v) && !spec.allow_infinite)
    failAt(n, file, context, spec.name, n.Scalar() + " is not allowed: expected a finite number");
  if (spec.min) {
    const bool bad = spec.min_exclusive ? !(v > *spec.min) : !(v >= *spec.min);
    if (bad) {
      std::ostringstream os;
      os << "value " << v << " out of range: must be " << (spec.min_exclusive ? "> " : ">= ")
         << *spec.min;
      failAt(n, file, context, spec.name, os.str());
    }
  }
  if (spec.max && v > *spec.max) {
    std::ostringstream os;
    os << "value " << v << " out of range: must be <= " << *spec.max;
    failAt(n, file, context, spec.name, os.str());
  }
}

void checkType(const ParamSpec& spec, const YAML::Node& n, const std::string& file,
               const std::string& context) {
  auto wrong = [&](const std::string& got) {
    failAt(n, file, context, spec.name,
           std::string("expected ") + paramTypeName(spec.type) + ", got " + got);
  };
  auto describe = [&]() { return describeNode(n); };
  double d;
  switch (spec.type) {
    case ParamType::Bool: {
      bool b;
      if (!readBool(n, b)) wrong(describe() + " (expected true or false)");
      break;
    }
    case ParamType::Int: {
      int v = 0;
      if (!readInteger(n, v)) {
        if (isPlainScalar(n) && isIntegerText(n.Scalar()))
          failAt(n, file, context, spec.name,
                 "value " + n.Scalar() + " out of range: an int is at most " +
                     std::to_string(INT_MAX) + " in magnitude");
        wrong(describe());
      }
      checkNumber(spec, static_cast<double>(v), n, file, context);
      break;
    }
    case ParamType::Double:
      if (!readNumber(n, d)) wrong(describe());
      checkNumber(spec, d, n, file, context);
      break;
    case ParamType::String:
      if (!n.IsScalar()) wrong(describe());
      if (!spec.choices.empty() &&
          std::find(spec.choices.begin(), spec.choices.end(), n.Scalar()) == spec.choices.end()) {
        std::string list;
        for (const auto& c : spec.choices) list += (list.empty() ? "" : ", ") + c;
        const std::string near = closestMatch(n.Scalar(), spec.choices);
        failAt(n, file, context, spec.name,
               "'" + n.Scalar() + "' is not one of: " + list +
                   (near.empty() ? "" : " (did you mean '" + near + "'?)"));
      }
      break;
    case ParamType::DoubleList:
      if (n.IsScalar()) {  // a single number stands for a one-element list
        if (!readNumber(n, d)) wrong(describe());
        checkNumber(spec, d, n, file, context);
        if (spec.list_size && *spec.list_size != 1)
          failAt(n, file, context, spec.name,
                 "expected " + std::to_string(*spec.list_size) + " elements, got 1");
        break;
      }
      if (!n.IsSequence()) wrong(describe());
      for (const auto& e : n) {
        if (!readNumber(e, d))
          failAt(e, file, context, spec.name,
                 "list element " + describeNode(e) + " is not a number");
        checkNumber(spec, d, e, file, context);
      }
      if (spec.list_size && static_cast<int>(n.size()) != *spec.list_size)
        failAt(n, file, context, spec.name,
               "expected " + std::to_string(*spec.list_size) + " elements, got " +
                   std::to_string(n.size()));
      break;
    case ParamType::StringList:
      if (!n.IsSequence()) wrong(describe());
      for (const auto& e : n)
        if (!e.IsScalar())
          failAt(e, file, context, spec.name,
                 "list element " + describeNode(e) + " is not a string");
      if (spec.list_size && static_cast<int>(n.size()) != *spec.list_size)
        failAt(n, file, context, spec.name,
               "expected " + std::to_string(*spec.list_size) + " elements, got " +
                   std::to_string(n.size()));
      break;
    case ParamType::Map:
      if (!n.IsMap()) wrong(describe());
      break;
    case ParamType::Any:
      break;
  }
}

}  // namespace

Params validateParams(const Schema& schema, const YAML::Node& node, const std::string& file,
                      const std::string& context, const std::vector<std::string>& reserved_keys) {
  YAML::Node filled = node ? YAML::Clone(node) : YAML::Node(YAML::NodeType::Map);
  if (!filled.IsMap())
    throw ConfigError(nodeLocation(node, file) + ": " + context + ": expected a map of parameters");
  std::vector<std::string> valid;
  for (const auto& p : schema.params()) valid.push_back(p.name);
  for (const auto& r : reserved_keys) valid.push_back(r);
  std::map<std::string, YAML::Node> seen;
  for (auto it = node.begin(); it != node.end(); ++it) {
    if (!it->first.IsScalar())
      throw ConfigError(nodeLocation(it->first, file) + ": " + context +
                        ": a key must be a name, not " + describeNode(it->first));
    const std::string key = it->first.Scalar();
    if (!seen.emplace(key, it->first).second)
      throw ConfigError(nodeLocation(it->first, file) + ": " + context + ": duplicate key '" + key +
                        "' (first at " + nodeLocation(seen[key], file) + ")");
    if (std::find(reserved_keys.begin(), reserved_keys.end(), key) != reserved_keys.end()) continue;
    const ParamSpec* spec = schema.find(key);
    if (!spec) {
      if (schema.allowsUnknown()) continue;
      const std::string near = closestMatch(key, valid);
      throw ConfigError(nodeLocation(it->first, file) + ": " + context + ": unknown key '" + key +
                        "'" + (near.empty() ? "" : " (did you mean '" + near + "'?)"));
    }
    checkType(*spec, it->second, file, context);
  }
  for (const auto& p : schema.params()) {
    if (node && node[p.name]) continue;
    if (p.required)
      throw ConfigError(nodeLocation(node, file) + ": " + context + ": missing required key '" +
                        p.name + "' (" + p.doc + ")");
    if (!p.default_value.empty()) filled[p.name] = YAML::Load(p.default_value);
  }
  return Params(filled, file, context, node);
}

Params::Params(YAML::Node node, std::string file, std::string context, YAML::Node source)
    : node_(std::move(node)),
      source_(source ? source : node_),
      file_(std::move(file)),
      context_(std::move(context)) {}

bool Params::has(const std::string& key) const {
  return node_ && node_[key].IsDefined();
}

std::string Params::where(const std::string& key) const {
  const YAML::Node n = (source_ && source_.IsMap() && source_[key]) ? source_[key] : source_;
  return nodeLocation(n, file_) + ", key '" + key + "'";
}

void Params::fail(const std::string& key, const std::string& message) const {
  throw ConfigError(where(key) + " of " + context_ + ": " + message);
}

YAML::Node Params::node(const std::string& key) const {
  if (!has(key)) fail(key, "missing");
  return node_[key];
}

bool Params::getBool(const std::string& key) const {
  const YAML::Node n = node(key);
  bool b = false;
  if (!readBool(n, b)) fail(key, "expected true or false, got " + describeNode(n));
  return b;
}
int Params::getInt(const std::string& key) const {
  const YAML::Node n = node(key);
  int v = 0;
  if (!readInteger(n, v)) fail(key, "expected an int, got " + describeNode(n));
  return v;
}
double Params::getDouble(const std::string& key) const {
  const YAML::Node n = node(key);
  double d = 0;
  if (!readNumber(n, d)) fail(key, "expected a number, got " + describeNode(n));
  if (std::isnan(d)) fail(key, "NaN is not allowed");
  return d;
}
std::string Params::getString(const std::string& key) const {
  const YAML::Node n = node(key);
  if (!n.IsScalar()) fail(key, "expected a string, got " + describeNode(n));
  return n.Scalar();
}
std::vector<double> Params::getDoubles(const std::string& key) const {
  std::vector<double> out;
  const YAML::Node n = node(key);
  if (n.IsScalar()) {
    out.push_back(getDouble(key));
    return out;
  }
  if (!n.IsSequence()) fail(key, "expected a list of numbers, got " + describeNode(n));
  for (const auto& e : n) {
    double d = 0;
    if (!readNumber(e, d) || std::isnan(d))
      fail(key, "list element " + describeNode(e) + " is not a number");
    out.push_back(d);
  }
  return out;
}
std::vector<std::string> Params::getStrings(const std::string& key) const {
  std::vector<std::string> out;
  const YAML::Node n = node(key);
  if (!n.IsSequence()) fail(key, "expected a list of strings, got " + describeNode(n));
  for (const auto& e : n) {
    if (!e.IsScalar()) fail(key, "list element " + describeNode(e) + " is not a string");
    out.push_back(e.Scalar());
  }
  return out;
}

}  // namespace ocelot
