#include "ocelot/variables.hpp"

#include <cstdio>

#include "ocelot/error.hpp"
#include "ocelot/params.hpp"

namespace ocelot {

std::string outputNameProblem(const std::string& name) {
  if (name.empty()) return "the name is empty";
  if (name.size() > kMaxNameLength)
    return "the name has " + std::to_string(name.size()) + " characters, more than " +
           std::to_string(kMaxNameLength);
  auto allowed = [](unsigned char c) {
    return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
           c == '-' || c == '.';
  };
  for (size_t i = 0; i < name.size(); ++i) {
    const unsigned char c = static_cast<unsigned char>(name[i]);
    if (allowed(c)) continue;
    char shown[16];
    if (c >= 0x20 && c < 0x7f)
      std::snprintf(shown, sizeof shown, "'%c'", c);
    else
      std::snprintf(shown, sizeof shown, "byte 0x%02x", c);
    return "character " + std::to_string(i + 1) + " is " + shown;
  }
  const unsigned char first = static_cast<unsigned char>(name[0]);
  if (!((first >= 'a' && first <= 'z') || (first >= 'A' && first <= 'Z') || first == '_'))
    return "it must start with a letter or '_'";
  return "";
}

bool isOutputName(const std::string& name) {
  return outputNameProblem(name).empty();
}

void checkOutputNames(const VariableSpec& spec) {
  const std::string bad_name = outputNameProblem(spec.name);
  if (!bad_name.empty())
    throw ConfigError("plugin '" + spec.owner + "' declares a variable named '" +
                      printableText(spec.name) + "': " + bad_name +
                      " (variable names appear in the outputs: ASCII letters, digits, '_', '-' "
                      "and '.', starting with a letter or '_')");
  for (const auto& column : spec.columns) {
    const std::string bad = outputNameProblem(column);
    if (!bad.empty())
      throw ConfigError("variable '" + spec.name + "' of plugin '" + spec.owner +
                        "' has a column named '" + printableText(column) + "': " + bad +
                        " (column names appear in trajectory.csv)");
  }
}

const char* variableKindName(VariableKind kind) {
  switch (kind) {
    case VariableKind::State:
      return "state";
    case VariableKind::Control:
      return "control";
    case VariableKind::Parameter:
      return "parameter";
  }
  return "?";
}

std::vector<std::string> columnNames(const VariableSpec& spec) {
  if (!spec.columns.empty()) return spec.columns;
  std::vector<std::string> out;
  if (spec.size == 1) return {spec.name};
  static const char* xyz[] = {"x", "y", "z"};
  static const char* wxyz[] = {"w", "x", "y", "z"};
  for (int i = 0; i < spec.size; ++i) {
    if (spec.shape == VariableShape::Vector3 && spec.size == 3)
      out.push_back(spec.name + "_" + xyz[i]);
    else if (spec.shape == VariableShape::Quaternion && spec.size == 4)
      out.push_back(spec.name + "_" + wxyz[i]);
    else
      out.push_back(spec.name + "_" + std::to_string(i));
  }
  return out;
}

void VariableLayout::declare(VariableSpec spec) {
  if (finalized_) throw Error("variable '" + spec.name + "' declared after the layout was fixed");
  if (spec.name.empty())
    throw ConfigError("plugin '" + spec.owner + "' declares a variable with no name");
  if (spec.size <= 0 || spec.size > kMaxVariableSize)
    throw ConfigError("variable '" + spec.name + "' of plugin '" + spec.owner + "' has size " +
                      std::to_string(spec.size) + "; expected 1 to " +
                      std::to_string(kMaxVariableSize));
  long long knot_size = spec.size;
  for (const auto& v : variables_) knot_size += v.spec.size;
  if (knot_size > kMaxKnotSize)
    throw ConfigError("variable '" + spec.name + "' of plugin '" + spec.owner +
                      "' makes the knot vector " + std::to_string(knot_size) +
                      " values long, more than " + std::to_string(kMaxKnotSize));
  auto it = index_.find(spec.name);
  if (it != index_.end())
    throw ConfigError("variable '" + spec.name + "' is claimed by two plugins: '" +
                      variables_[it->second].spec.owner + "' and '" + spec.owner + "'");
  auto check_size = [&](const std::vector<double>& v, const char* what) {
    if (!v.empty() && static_cast<int>(v.size()) != spec.size)
      throw ConfigError("variable '" + spec.name + "' of plugin '" + spec.owner + "': " + what +
                        " has " + std::to_string(v.size()) + " values, expected " +
                        std::to_string(spec.size));
  };
  check_size(spec.lower, "lower bound");
  check_size(spec.upper, "upper bound");
  check_size(spec.initial_guess, "initial guess");
  if (!spec.columns.empty() && static_cast<int>(spec.columns.size()) != spec.size)
    throw ConfigError("variable '" + spec.name + "': " + std::to_string(spec.columns.size()) +
                      " column names for size " + std::to_string(spec.size));
  index_[spec.name] = variables_.size();
  VariableInfo info;
  info.spec = std::move(spec);
  variables_.push_back(std::move(info));
}

void VariableLayout::finalize() {
  // Order: all states, then controls, then parameters, each in declaration order.
  nx_ = nu_ = np_ = 0;
  for (auto& v : variables_)
    if (v.spec.kind == VariableKind::State) {
      v.offset = nx_;
      nx_ += v.spec.size;
    }
  for (auto& v : variables_)
    if (v.spec.kind == VariableKind::Control) {
      v.offset = nu_;
      nu_ += v.spec.size;
    }
  for (auto& v : variables_)
    if (v.spec.kind == VariableKind::Parameter) {
      v.offset = np_;
      np_ += v.spec.size;
    }
  for (auto& v : variables_) {
    if (v.spec.kind == VariableKind::Control) v.offset += nx_;
    if (v.spec.kind == VariableKind::Parameter) v.offset += nx_ + nu_;
  }
  finalized_ = true;
}

bool VariableLayout::has(const std::string& name) const {
  return index_.count(name) > 0;
}

const VariableInfo& VariableLayout::get(const std::string& name,
                                        const std::string& requester) const {
  auto it = index_.find(name);
  if (it == index_.end()) {
    std::vector<std::string> names;
    for (const auto& v : variables_) names.push_back(v.spec.name);
    const std::string near = closestMatch(name, names);
    throw ConfigError((requester.empty() ? std::string() : "plugin '" + requester + "': ") +
                      "variable '" + name + "' is not declared by any plugin" +
                      (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
  return variables_[it->second];
}

const VariableInfo& VariableLayout::variableAt(int z) const {
  for (const auto& v : variables_)
    if (z >= v.offset && z < v.offset + v.spec.size) return v;
  throw Error("knot-vector index " + std::to_string(z) + " out of range");
}

std::string VariableLayout::componentName(int z) const {
  const VariableInfo& v = variableAt(z);
  return columnNames(v.spec)[z - v.offset];
}

}  // namespace ocelot
