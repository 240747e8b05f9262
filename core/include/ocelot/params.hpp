#pragma once
// Parameter schemas and validated parameter access.
//
// Every plugin class declares a Schema: the parameters it accepts, with type,
// default and documentation. The core validates a config node against it before
// the plugin is built, so plugins read parameters without re-checking them.
#include <yaml-cpp/yaml.h>

#include <optional>
#include <string>
#include <vector>

namespace ocelot {

enum class ParamType {
  Bool,
  Int,
  Double,
  String,
  DoubleList,
  StringList,
  Map,  // free-form mapping passed through (e.g. solver options)
  Any,  // any YAML value, checked by the plugin
};

const char* paramTypeName(ParamType type);

struct ParamSpec {
  std::string name;
  ParamType type = ParamType::Double;
  std::string default_value;  // YAML text; empty means "required" unless optional is set
  std::string doc;
  bool required = false;
  bool optional = false;      // no default, may be absent
  std::optional<double> min;  // inclusive bounds for numbers and list elements
  std::optional<double> max;
  bool min_exclusive = false;
  bool allow_infinite = false;       // numbers may be .inf / -.inf (never NaN)
  std::vector<std::string> choices;  // allowed values for String
  std::optional<int> list_size;      // fixed size for lists
};

class Schema {
 public:
  Schema& add(ParamSpec spec);
  // Shorthands; `doc` says what it does and in which unit.
  Schema& required(const std::string& name, ParamType type, const std::string& doc);
  Schema& optional(const std::string& name, ParamType type, const std::string& doc);
  Schema& withDefault(const std::string& name, ParamType type, const std::string& default_yaml,
                      const std::string& doc);
  // Constrain the most recently added parameter.
  Schema& positive();
  Schema& nonNegative();
  Schema& range(double lo, double hi);
  Schema& choices(std::vector<std::string> values);
  Schema& size(int n);
  // Accept .inf and -.inf (e.g. bounds); numbers are finite otherwise.
  Schema& allowInfinite();
  // Parameters not listed are accepted when true (used by option pass-through slots).
  Schema& allowUnknown(bool allow = true);

  const std::vector<ParamSpec>& params() const { return params_; }
  bool allowsUnknown() const { return allow_unknown_; }
  const ParamSpec* find(const std::string& name) const;

 private:
  std::vector<ParamSpec> params_;
  bool allow_unknown_ = false;
};

// Where a YAML node came from: "file:line:column".
std::string nodeLocation(const YAML::Node& node, const std::string& file);

// Strict readers of YAML scalars, used by every schema check, the core's own
// sections and plugins that read values inside their maps. A number or a
// boolean is a plain scalar: neither quoted ("1") nor tagged (!!int 1). Each
// returns false when `n` is not one (and leaves `out` alone).
bool isPlainScalar(const YAML::Node& n);
// Decimal or exponent notation, .inf / -.inf (also inf / -inf) and .nan: the
// caller decides whether non-finite values are allowed.
bool readNumber(const YAML::Node& n, double& out);
// Decimal digits with an optional sign (no hex, octal or exponent), within int.
bool readInteger(const YAML::Node& n, int& out);
// true or false (not yes/no/on/off).
bool readBool(const YAML::Node& n, bool& out);
// The node for messages: its text ('1', or '"1"' when quoted), a list, a map or null.
std::string describeNode(const YAML::Node& n);
// `text` for a message: control and non-ASCII bytes as \xNN, at most `max_chars`
// characters (then "...").
std::string printableText(const std::string& text, size_t max_chars = 200);

// A validated parameter set: the plugin's YAML node with defaults filled in.
class Params {
 public:
  Params() = default;
  Params(YAML::Node node, std::string file, std::string context, YAML::Node source = {});

  bool has(const std::string& key) const;
  bool getBool(const std::string& key) const;
  int getInt(const std::string& key) const;
  double getDouble(const std::string& key) const;
  std::string getString(const std::string& key) const;
  std::vector<double> getDoubles(const std::string& key) const;
  std::vector<std::string> getStrings(const std::string& key) const;
  YAML::Node node(const std::string& key) const;
  const YAML::Node& root() const { return node_; }
  const std::string& file() const { return file_; }
  // e.g. "plugin 'contact_points' (config.yaml:12:5)"; prefix errors with it.
  const std::string& context() const { return context_; }
  // "config.yaml:14:9, key 'friction'" for a key of this parameter set.
  std::string where(const std::string& key) const;
  // A ConfigError about `key` with location and context.
  [[noreturn]] void fail(const std::string& key, const std::string& message) const;

 private:
  YAML::Node node_;
  YAML::Node source_;  // the node as written, for locations
  std::string file_;
  std::string context_;
};

// Validate `node` against `schema`, filling defaults. Errors name file:line:col,
// the key, and for unknown keys the closest valid one.
Params validateParams(const Schema& schema, const YAML::Node& node, const std::string& file,
                      const std::string& context, const std::vector<std::string>& reserved_keys);

// Levenshtein distance, used for "did you mean" suggestions.
size_t editDistance(const std::string& a, const std::string& b);
// The closest candidate, or empty when nothing is reasonably close.
std::string closestMatch(const std::string& word, const std::vector<std::string>& candidates);

}  // namespace ocelot
