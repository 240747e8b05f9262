#include "ocelot/params.hpp"

#include <algorithm>
#include <cmath>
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

[[noreturn]] void failAt(const YAML::Node& node, const std::string& file,
                         const std::string& context, const std::string& key,
                         const std::string& message) {
  throw ConfigError(nodeLocation(node, file) + ": " + context + ", key '" + key + "': " + message);
}

bool parseDouble(const YAML::Node& n, double& out) {
  if (!n.IsScalar()) return false;
  try {
    out = n.as<double>();
  } catch (const YAML::Exception&) {
    return false;
  }
  const std::string s = n.Scalar();
  if (s == ".inf" || s == "inf") out = INFINITY;
  if (s == "-.inf" || s == "-inf") out = -INFINITY;
  return true;
}

void checkNumber(const ParamSpec& spec, double v, const YAML::Node& n, const std::string& file,
                 const std::string& context) {
  if (std::isnan(v)) failAt(n, file, context, spec.name, "NaN is not allowed");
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
  auto describe = [&]() -> std::string {
    if (n.IsScalar()) return "'" + n.Scalar() + "'";
    if (n.IsSequence()) return "a list";
    if (n.IsMap()) return "a map";
    return "null";
  };
  double d;
  switch (spec.type) {
    case ParamType::Bool:
      try {
        if (!n.IsScalar()) wrong(describe());
        n.as<bool>();
      } catch (const YAML::Exception&) {
        wrong(describe());
      }
      break;
    case ParamType::Int:
      try {
        if (!n.IsScalar()) wrong(describe());
        const long v = n.as<long>();
        checkNumber(spec, static_cast<double>(v), n, file, context);
      } catch (const YAML::Exception&) {
        wrong(describe());
      }
      break;
    case ParamType::Double:
      if (!parseDouble(n, d)) wrong(describe());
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
        if (!parseDouble(n, d)) wrong(describe());
        checkNumber(spec, d, n, file, context);
        if (spec.list_size && *spec.list_size != 1)
          failAt(n, file, context, spec.name,
                 "expected " + std::to_string(*spec.list_size) + " elements, got 1");
        break;
      }
      if (!n.IsSequence()) wrong(describe());
      for (const auto& e : n) {
        if (!parseDouble(e, d)) failAt(e, file, context, spec.name, "list element is not a number");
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
        if (!e.IsScalar()) failAt(e, file, context, spec.name, "list element is not a string");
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
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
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
  return node(key).as<bool>();
}
int Params::getInt(const std::string& key) const {
  return node(key).as<int>();
}
double Params::getDouble(const std::string& key) const {
  double d = 0;
  if (!parseDouble(node(key), d)) fail(key, "not a number");
  return d;
}
std::string Params::getString(const std::string& key) const {
  return node(key).as<std::string>();
}
std::vector<double> Params::getDoubles(const std::string& key) const {
  std::vector<double> out;
  const YAML::Node n = node(key);
  if (n.IsScalar()) {
    out.push_back(getDouble(key));
    return out;
  }
  for (const auto& e : n) {
    double d = 0;
    if (!parseDouble(e, d)) fail(key, "list element is not a number");
    out.push_back(d);
  }
  return out;
}
std::vector<std::string> Params::getStrings(const std::string& key) const {
  std::vector<std::string> out;
  for (const auto& e : node(key)) out.push_back(e.as<std::string>());
  return out;
}

}  // namespace ocelot
