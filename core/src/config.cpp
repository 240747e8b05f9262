#include "ocelot/config.hpp"

#include <yaml-cpp/eventhandler.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <map>
#include <set>
#include <sstream>

#include "ocelot/composite_dynamics.hpp"
#include "ocelot/error.hpp"
#include "ocelot/file.hpp"

namespace fs = std::filesystem;

namespace ocelot {

namespace {

const std::vector<std::string> kTopLevelKeys = {
    "description",   "plugin_path", "horizon",  "variables",   "bounds",    "initial_state",
    "robot",         "resources",   "dynamics", "constraints", "costs",     "integrator",
    "transcription", "solver",      "mpc",      "hooks",       "config_dir"};

std::string loc(const Config& c, const YAML::Node& n) {
  return nodeLocation(n, c.file);
}

[[noreturn]] void fail(const Config& c, const YAML::Node& n, const std::string& msg) {
  throw ConfigError(loc(c, n) + ": " + msg);
}

std::string markText(const std::string& name, const YAML::Mark& m) {
  return name + ":" + std::to_string(m.line + 1) + ":" + std::to_string(m.column + 1);
}

// Reads the event stream of a YAML text and refuses what YAML::Load accepts
// silently: a second document, a duplicate key (in any map of the tree, flow
// maps included; YAML::Node would keep the first), a key that is not a scalar,
// a recursive alias (a node tree with a cycle) and aliases that expand past
// kMaxYamlNodes. Keeps its own stack, so the depth costs no recursion.
class StructureCheck : public YAML::EventHandler {
 public:
  explicit StructureCheck(std::string name) : name_(std::move(name)) {}

  void OnDocumentStart(const YAML::Mark& mark) override {
    if (++documents_ > 1)
      fail(mark, "a second YAML document ('---'); a config file holds one document");
  }
  void OnDocumentEnd() override {}
  void OnNull(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    nodeStart(mark, nullptr);
    leaf(mark, anchor, 1);
  }
  void OnScalar(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                const std::string& value) override {
    nodeStart(mark, &value);
    leaf(mark, anchor, 1);
  }
  void OnAlias(const YAML::Mark& mark, YAML::anchor_t anchor) override {
    nodeStart(mark, nullptr);
    const auto it = sizes_.find(anchor);
    if (it == sizes_.end())
      fail(mark, "alias *" + names_[anchor] + " refers to a node that contains it");
    leaf(mark, 0, it->second);
  }
  void OnAnchor(const YAML::Mark&, const std::string& name) override { anchor_name_ = name; }
  void OnSequenceStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                       YAML::EmitterStyle::value) override {
    open(mark, anchor, false);
  }
  void OnSequenceEnd() override { close(); }
  void OnMapStart(const YAML::Mark& mark, const std::string&, YAML::anchor_t anchor,
                  YAML::EmitterStyle::value) override {
    open(mark, anchor, true);
  }
  void OnMapEnd() override { close(); }

 private:
  struct Frame {
    bool map = false;
    YAML::anchor_t anchor = 0;
    long long nodes = 1;  // this node and its content, aliases expanded
    bool next_is_key = true;
    std::map<std::string, YAML::Mark> keys;
  };

  [[noreturn]] void fail(const YAML::Mark& mark, const std::string& message) const {
    throw ConfigError(markText(name_, mark) + ": " + message);
  }
  // Every node: as a key of the enclosing map it must be a new scalar.
  void nodeStart(const YAML::Mark& mark, const std::string* scalar) {
    if (stack_.empty() || !stack_.back().map) return;
    Frame& f = stack_.back();
    const bool is_key = f.next_is_key;
    f.next_is_key = !f.next_is_key;
    if (!is_key) return;
    if (!scalar) fail(mark, "a map key must be a name, not a list, a map, an alias or null");
    const auto [it, fresh] = f.keys.emplace(*scalar, mark);
    if (!fresh)
      fail(mark, "duplicate key '" + *scalar + "' (first at " + markText(name_, it->second) +
                     "); give each key once");
  }
  void count(const YAML::Mark& mark, long long nodes) {
    total_ += nodes;
    if (total_ > kMaxYamlNodes)
      fail(mark, "the document has more than " + std::to_string(kMaxYamlNodes) +
                     " nodes (aliases expanded)");
  }
  void named(YAML::anchor_t anchor) {
    if (anchor == 0) return;
    names_[anchor] = anchor_name_;
  }
  void leaf(const YAML::Mark& mark, YAML::anchor_t anchor, long long nodes) {
    count(mark, nodes);
    named(anchor);
    if (anchor != 0) sizes_[anchor] = nodes;
    if (!stack_.empty()) stack_.back().nodes += nodes;
  }
  void open(const YAML::Mark& mark, YAML::anchor_t anchor, bool map) {
    nodeStart(mark, nullptr);
    count(mark, 1);
    named(anchor);
    Frame f;
    f.map = map;
    f.anchor = anchor;
    stack_.push_back(std::move(f));
  }
  void close() {
    const Frame f = std::move(stack_.back());
    stack_.pop_back();
    if (f.anchor != 0) sizes_[f.anchor] = f.nodes;
    if (!stack_.empty()) stack_.back().nodes += f.nodes;
  }

  std::string name_;
  int documents_ = 0;
  long long total_ = 0;
  std::vector<Frame> stack_;
  std::map<YAML::anchor_t, long long> sizes_;  // complete anchored nodes
  std::map<YAML::anchor_t, std::string> names_;
  std::string anchor_name_;
};

// Parses `text` (named `name` in messages) into one node after StructureCheck.
YAML::Node loadChecked(const std::string& text, const std::string& name) {
  try {
    std::istringstream in(text);
    YAML::Parser parser(in);
    StructureCheck check(name);
    while (parser.HandleNextDocument(check)) {
    }
    return YAML::Load(text);
  } catch (const YAML::ParserException& e) {
    throw ConfigError(markText(name, e.mark) + ": not valid YAML: " + e.msg);
  }
}

// ---- Checked readers of the core's own keys. `key` is the dotted path shown in
// messages (e.g. "horizon.intervals"); every error names file:line:column.

std::string formatLimit(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

double readFinite(const Config& c, const YAML::Node& n, const std::string& key, double min,
                  double max, bool min_exclusive = false) {
  double v = 0;
  if (!readNumber(n, v)) fail(c, n, key + ": expected a number, got " + describeNode(n));
  if (!std::isfinite(v)) fail(c, n, key + ": " + n.Scalar() + " is not a finite number");
  if (min_exclusive ? !(v > min) : !(v >= min))
    fail(c, n,
         key + ": " + n.Scalar() + " is out of range: must be " + (min_exclusive ? "> " : ">= ") +
             formatLimit(min));
  if (v > max)
    fail(c, n, key + ": " + n.Scalar() + " is out of range: must be <= " + formatLimit(max));
  return v;
}

int readInt(const Config& c, const YAML::Node& n, const std::string& key, int min, int max) {
  int v = 0;
  if (!readInteger(n, v))
    fail(c, n,
         key + ": expected an integer from " + std::to_string(min) + " to " + std::to_string(max) +
             ", got " + describeNode(n));
  if (v < min || v > max)
    fail(c, n,
         key + ": " + n.Scalar() + " is out of range: must be from " + std::to_string(min) +
             " to " + std::to_string(max));
  return v;
}

std::string readText(const Config& c, const YAML::Node& n, const std::string& key) {
  if (!n.IsScalar() || n.Scalar().empty())
    fail(c, n, key + ": expected a string, got " + (n.IsScalar() ? "''" : describeNode(n)));
  return n.Scalar();
}

// A name that ends up in output files (isOutputName).
std::string readName(const Config& c, const YAML::Node& n, const std::string& key) {
  const std::string name = readText(c, n, key);
  const std::string bad = outputNameProblem(name);
  if (!bad.empty())
    fail(c, n,
         key + ": " + describeNode(n) + " is not a usable name: " + bad +
             " (names appear in the output files: ASCII letters, digits, '_', '-' and '.', "
             "starting with a letter or '_')");
  return name;
}

bool readFlag(const Config& c, const YAML::Node& n, const std::string& key) {
  bool b = false;
  if (!readBool(n, b)) fail(c, n, key + " must be true or false, got " + describeNode(n));
  return b;
}

void checkKeys(const Config& c, const YAML::Node& node, const std::vector<std::string>& valid,
               const std::string& section) {
  if (!node.IsMap()) fail(c, node, section + " must be a map");
  for (auto it = node.begin(); it != node.end(); ++it) {
    const std::string key = it->first.Scalar();
    if (std::find(valid.begin(), valid.end(), key) != valid.end()) continue;
    const std::string near = closestMatch(key, valid);
    fail(c, it->first,
         "unknown key '" + key + "' in " + section +
             (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
}

// A number or a list of numbers: never NaN; +-.inf only where `infinite_allowed` (bounds).
std::vector<double> readDoubles(const Config& c, const YAML::Node& n, const std::string& what,
                                bool infinite_allowed = false) {
  std::vector<double> out;
  auto one = [&](const YAML::Node& e) {
    double v = 0;
    if (!readNumber(e, v))
      fail(c, e, what + ": expected a number or a list of numbers, got " + describeNode(e));
    if (std::isnan(v)) fail(c, e, what + ": NaN is not allowed");
    if (std::isinf(v) && !infinite_allowed)
      fail(c, e, what + ": " + e.Scalar() + " is not allowed: expected a finite number");
    out.push_back(v);
  };
  if (n.IsSequence()) {
    for (const auto& e : n) one(e);
  } else {
    one(n);
  }
  return out;
}

struct PluginEntry {
  YAML::Node node;
  std::string plugin;
  std::string instance;
  const PluginClass* cls = nullptr;
  Params params;
};

// The entry's parameters with its settings blocks resolved. A key that names
// another plugin class of the same kind holds that plugin's settings, so a
// config can carry the settings of alternatives and switch with one `plugin:`
// (solver: {plugin: riccati_ipm, riccati_ipm: {...}, ipopt: {...}}). The
// selected plugin's block joins the entry's keys (a key given in both places
// is an error); every other block is checked against its own plugin's schema.
YAML::Node pluginSettings(const Config& c, const YAML::Node& node, PluginKind kind,
                          const std::string& slot, const PluginEntry& e, PluginRegistry& registry) {
  std::vector<std::pair<std::string, YAML::Node>> blocks;
  for (const auto& item : node) {
    if (!item.first.IsScalar()) continue;  // validateParams reports it
    const std::string key = item.first.Scalar();
    if (key != "plugin" && key != "name" && !e.cls->schema.find(key) && registry.has(kind, key))
      blocks.emplace_back(key, item.second);
  }
  if (blocks.empty()) return node;
  // Keys are moved with their nodes, so that errors keep their file:line:column.
  YAML::Node out(YAML::NodeType::Map);
  for (const auto& item : node) {
    bool is_block = false;
    for (const auto& b : blocks)
      is_block = is_block || (item.first.IsScalar() && item.first.Scalar() == b.first);
    if (!is_block) out.force_insert(item.first, item.second);
  }
  for (const auto& [name, block] : blocks) {
    const std::string where = slot + ": settings block '" + name + "'";
    if (!block.IsMap()) fail(c, block, where + " must be a map of that plugin's parameters");
    if (name == e.plugin) {
      for (const auto& item : block) {
        const std::string key = item.first.as<std::string>();
        bool given = false;
        for (const auto& o : out) given = given || o.first.Scalar() == key;
        if (given)
          fail(c, item.first,
               slot + ": '" + key + "' is given both in the entry and in its block '" + name + "'");
        out.force_insert(item.first, item.second);
      }
    } else {
      const PluginClass& other = registry.get(kind, name, loc(c, block) + ": " + slot);
      validateParams(other.schema, block, c.file,
                     pluginKindName(kind) + std::string(" plugin '") + name + "' (" + where + ")",
                     {});
    }
  }
  return out;
}

PluginEntry resolveEntry(const Config& c, const YAML::Node& node, PluginKind kind,
                         const std::string& slot, PluginRegistry& registry,
                         const std::vector<std::string>& reserved, std::set<std::string>& names,
                         const std::string& default_name = "") {
  if (!node.IsMap()) fail(c, node, slot + ": expected a map with a 'plugin' key");
  if (!node["plugin"]) fail(c, node, slot + ": missing key 'plugin'");
  PluginEntry e;
  e.node = node;
  e.plugin = readText(c, node["plugin"], slot + ".plugin");
  try {
    e.cls = &registry.get(kind, e.plugin, loc(c, node["plugin"]) + ": " + slot);
  } catch (const PluginError& err) {
    throw ConfigError(err.what());
  }
  e.instance = node["name"] ? readName(c, node["name"], slot + ".name")
                            : (default_name.empty() ? e.plugin : default_name);
  if (names.count(e.instance))
    fail(c, node,
         slot + ": two plugin instances are named '" + e.instance +
             "'; give them distinct 'name' keys");
  names.insert(e.instance);
  std::vector<std::string> all_reserved = reserved;
  all_reserved.push_back("plugin");
  all_reserved.push_back("name");
  const std::string context = pluginKindName(kind) + std::string(" plugin '") + e.plugin + "'" +
                              (e.instance != e.plugin ? " (instance '" + e.instance + "')" : "");
  e.params = validateParams(e.cls->schema, pluginSettings(c, node, kind, slot, e, registry), c.file,
                            context, all_reserved);
  return e;
}

BuildContext buildContext(const Config& c, const std::string& instance, ResourceRegistry* r) {
  BuildContext b;
  b.instance_name = instance;
  b.config_file = c.file;
  b.config_dir = c.dir;
  b.resources = r;
  return b;
}

// Runs a plugin factory; any error other than a ConfigError gets the entry's location.
template <class F>
auto construct(const Config& c, const PluginEntry& e, F&& f) -> decltype(f()) {
  try {
    auto obj = f();
    if (!obj) fail(c, e.node, "plugin '" + e.plugin + "' returned nothing");
    return obj;
  } catch (const ConfigError&) {
    throw;
  } catch (const std::exception& ex) {
    fail(c, e.node, "plugin '" + e.plugin + "' (instance '" + e.instance + "'): " + ex.what());
  }
}

// A variable's bounds: never NaN, lower <= upper, lower < +inf and upper > -inf;
// an initial guess finite, and within the bounds when the config gave it.
// `bounds` and `guess` are the config entries that set them (null: the plugin's own).
void checkBounds(const Config& c, const VariableSpec& v, const YAML::Node& bounds,
                 const YAML::Node& guess) {
  auto complain = [&](const YAML::Node& n, const std::string& message) {
    if (n) fail(c, n, "variable '" + v.name + "': " + message);
    throw ConfigError("variable '" + v.name + "' of plugin '" + v.owner + "': " + message);
  };
  const std::vector<std::string> names = columnNames(v);
  for (int i = 0; i < v.size; ++i) {
    const double lo = v.lower.empty() ? -kInf : v.lower[i];
    const double hi = v.upper.empty() ? kInf : v.upper[i];
    const std::string range = "[" + formatLimit(lo) + ", " + formatLimit(hi) + "]";
    if (std::isnan(lo) || std::isnan(hi)) complain(bounds, names[i] + ": a bound is NaN");
    if (lo > hi) complain(bounds, names[i] + ": the lower bound exceeds the upper one " + range);
    if (lo == kInf || hi == -kInf)
      complain(bounds, names[i] + ": the bounds " + range + " leave no value");
    if (v.initial_guess.empty()) continue;
    const double g = v.initial_guess[i];
    if (!std::isfinite(g))
      complain(guess, names[i] + ": the initial guess " + formatLimit(g) + " is not finite");
    if (guess && (g < lo || g > hi))
      complain(guess, names[i] + ": the initial guess " + formatLimit(g) +
                          " is outside the bounds " + range);
  }
}

// The initial guess of every knot must be finite; a value outside its variable's
// bounds (a plugin's guess under bounds the config narrowed, say) is clipped into
// them, with one warning per variable on stderr.
void clipGuess(const VariableLayout& layout, std::vector<std::vector<double>>& guess) {
  for (const auto& v : layout.variables()) {
    const std::vector<std::string> names = columnNames(v.spec);
    int clipped = 0;
    std::string first;
    for (size_t k = 0; k < guess.size(); ++k)
      for (int i = 0; i < v.spec.size; ++i) {
        double& z = guess[k][v.offset + i];
        if (!std::isfinite(z))
          throw ConfigError("the initial guess of '" + names[i] + "' (variable '" + v.spec.name +
                            "' of plugin '" + v.spec.owner + "') at knot " + std::to_string(k) +
                            " is " + formatLimit(z) + ": a plugin computed a non-finite guess");
        const double lo = v.spec.lower.empty() ? -kInf : v.spec.lower[i];
        const double hi = v.spec.upper.empty() ? kInf : v.spec.upper[i];
        if (z >= lo && z <= hi) continue;
        if (clipped++ == 0)
          first = names[i] + " = " + formatLimit(z) + " at knot " + std::to_string(k) +
                  ", bounds [" + formatLimit(lo) + ", " + formatLimit(hi) + "]";
        z = std::clamp(z, lo, hi);
      }
    if (clipped > 0)
      std::cerr << "ocelot: warning: the initial guess of variable '" << v.spec.name
                << "' is outside its bounds at " << clipped << " knot value"
                << (clipped > 1 ? "s" : "") << " (first: " << first
                << "); clipped into the bounds\n";
  }
}

YAML::Node seq(const Config& c, const YAML::Node& root, const std::string& key) {
  YAML::Node n = root[key];
  if (!n) return YAML::Node(YAML::NodeType::Sequence);
  if (!n.IsSequence()) fail(c, n, "'" + key + "' must be a list of plugin entries");
  return n;
}

}  // namespace

Config loadConfig(const std::string& path) {
  std::string text;
  try {
    text = readInputFile(path, "config file");
  } catch (const Error& e) {
    throw ConfigError(e.what());
  }
  return parseConfig(text, path, fs::absolute(fs::path(path)).parent_path().string());
}

Config parseConfig(const std::string& text, const std::string& name, const std::string& dir) {
  Config c;
  c.file = name;
  c.dir = dir;
  c.root = loadChecked(text, name);
  if (!c.root || !c.root.IsMap())
    throw ConfigError(name + ": not a YAML mapping of config sections");
  // config_dir: where relative paths resolve instead of the file's directory (the DIR/config.yaml
  // that `ocelot run` writes names the original config's directory).
  if (const YAML::Node d = c.root["config_dir"]) {
    if (!d.IsScalar() || d.Scalar().empty())
      throw ConfigError(nodeLocation(d, name) + ": config_dir must be a directory");
    fs::path p(d.Scalar());
    if (p.is_relative()) p = fs::path(dir) / p;
    c.dir = p.lexically_normal().string();
  }
  return c;
}

namespace {

// A copy of `n` without positions (the tags kept: a quoted value stays a string), so that
// an error about a --set value names the file and key but no line of it.
YAML::Node withoutMarks(const YAML::Node& n) {
  YAML::Node out;
  switch (n.Type()) {
    case YAML::NodeType::Scalar:
      out = n.Scalar();
      break;
    case YAML::NodeType::Sequence:
      out = YAML::Node(YAML::NodeType::Sequence);
      for (const auto& e : n) out.push_back(withoutMarks(e));
      break;
    case YAML::NodeType::Map:
      out = YAML::Node(YAML::NodeType::Map);
      for (auto it = n.begin(); it != n.end(); ++it)
        out[it->first.Scalar()] = withoutMarks(it->second);
      break;
    default:
      out = YAML::Node(YAML::NodeType::Null);
  }
  if (n.IsScalar() && n.Tag() != "?") out.SetTag(n.Tag());
  return out;
}

// A list index of --set: decimal digits only.
size_t overrideIndex(const std::string& assignment, const std::string& prefix,
                     const std::string& part, size_t size) {
  const bool digits =
      !part.empty() && part.size() <= 9 &&
      std::all_of(part.begin(), part.end(), [](char ch) { return ch >= '0' && ch <= '9'; });
  if (!digits)
    throw ConfigError("--set '" + assignment + "': '" + prefix + "' is a list, so '" + part +
                      "' must be an index from 0 to " + std::to_string(size) + " - 1");
  const size_t index = std::stoul(part);
  if (index >= size)
    throw ConfigError("--set '" + assignment + "': index " + part + " out of range: '" + prefix +
                      "' has " + std::to_string(size) + " entries");
  return index;
}

}  // namespace

void applyOverride(Config& config, const std::string& assignment) {
  const auto eq = assignment.find('=');
  if (eq == std::string::npos || eq == 0)
    throw ConfigError("--set '" + assignment + "': expected KEY.PATH=VALUE");
  const std::string path = assignment.substr(0, eq);
  std::vector<std::string> parts;
  for (size_t start = 0;;) {
    const size_t dot = path.find('.', start);
    parts.push_back(path.substr(start, dot == std::string::npos ? std::string::npos : dot - start));
    if (dot == std::string::npos) break;
    start = dot + 1;
  }
  for (const auto& part : parts)
    if (part.empty())
      throw ConfigError("--set '" + assignment + "': the path '" + path +
                        "' has an empty key (expected keys separated by single dots)");
  const YAML::Node parsed =
      withoutMarks(loadChecked(assignment.substr(eq + 1), "--set '" + assignment + "'"));
  // Walk with explicit node copies: yaml-cpp nodes are handles into the tree.
  std::vector<YAML::Node> chain{config.root};
  std::string prefix;
  for (size_t i = 0; i < parts.size(); ++i) {
    YAML::Node cur = chain.back();
    const std::string& k = parts[i];
    const bool last = i + 1 == parts.size();
    if (cur.IsSequence()) {
      const size_t index = overrideIndex(assignment, prefix, k, cur.size());
      if (last)
        cur[index] = parsed;
      else
        chain.push_back(cur[index]);
    } else if (cur.IsMap() || cur.IsNull()) {
      if (last)
        cur[k] = parsed;
      else if (!cur[k])
        cur[k] = YAML::Node(YAML::NodeType::Map);
      if (!last) chain.push_back(cur[k]);
    } else {
      throw ConfigError("--set '" + assignment + "': '" + prefix + "' is the value " +
                        describeNode(cur) + ", not a section with keys");
    }
    prefix += (prefix.empty() ? "" : ".") + k;
  }
}

std::vector<std::string> configPluginDirs(const Config& config) {
  std::vector<std::string> dirs;
  const YAML::Node n = config.root["plugin_path"];
  if (!n) return dirs;
  auto add = [&](const YAML::Node& e) {
    fs::path p(readText(config, e, "plugin_path"));
    if (p.is_relative()) p = fs::path(config.dir) / p;
    const std::string dir = p.lexically_normal().string();
    std::error_code ec;
    if (!fs::is_directory(p, ec))
      fail(config, e,
           "plugin_path: '" + dir + "' is not a directory" +
               (fs::exists(p, ec) ? "" : " (it does not exist)"));
    dirs.push_back(dir);
  };
  if (n.IsScalar())
    add(n);
  else if (n.IsSequence())
    for (const auto& e : n) add(e);
  else
    fail(config, n, "plugin_path must be a directory or a list of directories");
  return dirs;
}

Setup buildSetup(const Config& c, PluginRegistry& registry) {
  const YAML::Node& root = c.root;
  checkKeys(c, root, kTopLevelKeys, "the config");
  // Validate every plugin entry of every section against its schema before
  // anything is built (loading a URDF, say), so a typo anywhere fails first.
  {
    std::set<std::string> seen;
    if (root["robot"])
      resolveEntry(c, root["robot"], PluginKind::Robot, "robot", registry, {}, seen, "robot");
    for (const auto& n : seq(c, root, "resources"))
      resolveEntry(c, n, PluginKind::Resource, "resources", registry, {}, seen);
    for (const auto& n : seq(c, root, "dynamics"))
      resolveEntry(c, n, PluginKind::Dynamics, "dynamics", registry, {}, seen);
    for (const auto& n : seq(c, root, "constraints"))
      resolveEntry(c, n, PluginKind::Constraint, "constraints", registry, {"knots"}, seen);
    for (const auto& n : seq(c, root, "costs"))
      resolveEntry(c, n, PluginKind::Cost, "costs", registry,
                   {"weight", "weight_growth", "weight_power"}, seen);
    const std::pair<const char*, PluginKind> slots[] = {
        {"integrator", PluginKind::Integrator},
        {"transcription", PluginKind::Transcription},
        {"solver", PluginKind::Solver}};
    for (const auto& [key, kind] : slots) {
      if (!root[key]) fail(c, root, std::string("missing section '") + key + "'");
      resolveEntry(c, root[key], kind, key, registry, {}, seen, key);
    }
    for (const auto& n : seq(c, root, "hooks"))
      resolveEntry(c, n, PluginKind::Hook, "hooks", registry, {}, seen);
  }
  Setup s;
  auto problem = std::make_shared<OcpProblem>();
  std::set<std::string> names;

  // Resources first: components look them up while they are built.
  if (root["robot"]) {
    PluginEntry e =
        resolveEntry(c, root["robot"], PluginKind::Robot, "robot", registry, {}, names, "robot");
    auto r = construct(
        c, e, [&] { return e.cls->resource(buildContext(c, e.instance, &s.resources), e.params); });
    s.resources.add("robot", r);
    s.instances.emplace_back(e.plugin, e.instance);
  }
  for (const auto& n : seq(c, root, "resources")) {
    PluginEntry e = resolveEntry(c, n, PluginKind::Resource, "resources", registry, {}, names);
    auto r = construct(
        c, e, [&] { return e.cls->resource(buildContext(c, e.instance, &s.resources), e.params); });
    s.resources.add(e.instance, r);
    s.instances.emplace_back(e.plugin, e.instance);
  }

  // Components of the three kinds, each with its own reserved keys.
  struct ComponentEntry {
    PluginEntry entry;
    PluginKind kind;
  };
  std::vector<ComponentEntry> entries;
  const std::pair<const char*, PluginKind> sections[] = {{"dynamics", PluginKind::Dynamics},
                                                         {"constraints", PluginKind::Constraint},
                                                         {"costs", PluginKind::Cost}};
  for (const auto& [section, kind] : sections) {
    std::vector<std::string> reserved;
    if (kind == PluginKind::Cost) reserved = {"weight", "weight_growth", "weight_power"};
    if (kind == PluginKind::Constraint) reserved = {"knots"};
    for (const auto& n : seq(c, root, section)) {
      PluginEntry e = resolveEntry(c, n, kind, section, registry, reserved, names);
      auto comp = construct(c, e, [&] {
        return e.cls->component(buildContext(c, e.instance, &s.resources), e.params);
      });
      problem->components.push_back(comp);
      problem->component_names.push_back(e.instance);
      entries.push_back({e, kind});
      s.instances.emplace_back(e.plugin, e.instance);
    }
  }

  // Variables declared in the config itself, then by the plugins. The nodes that
  // gave bounds and guesses, for the checks once all are known.
  std::map<std::string, YAML::Node> bounds_given, guess_given;
  for (const auto& n : seq(c, root, "variables")) {
    checkKeys(c, n, {"name", "kind", "size", "lower", "upper", "initial_guess", "columns", "doc"},
              "a variable");
    if (!n["name"]) fail(c, n, "a variable needs a 'name'");
    VariableSpec v;
    v.name = readName(c, n["name"], "variables.name");
    v.owner = "config";
    const std::string kind = n["kind"] && n["kind"].IsScalar() ? n["kind"].Scalar() : "";
    if (kind == "state")
      v.kind = VariableKind::State;
    else if (kind == "control")
      v.kind = VariableKind::Control;
    else if (kind == "parameter")
      v.kind = VariableKind::Parameter;
    else
      fail(c, n["kind"] ? n["kind"] : n,
           "variable '" + v.name + "': 'kind' must be state, control or parameter");
    const std::string what = "variable '" + v.name + "'";
    v.size = n["size"] ? readInt(c, n["size"], what + ": size", 1, kMaxVariableSize) : 1;
    if (n["lower"]) v.lower = readDoubles(c, n["lower"], what + ": lower", true);
    if (n["upper"]) v.upper = readDoubles(c, n["upper"], what + ": upper", true);
    if (n["initial_guess"]) {
      v.initial_guess = readDoubles(c, n["initial_guess"], what + ": initial_guess");
      guess_given[v.name] = n["initial_guess"];
    }
    bounds_given[v.name] = static_cast<const YAML::Node&>(n);
    if (const YAML::Node cols = n["columns"]) {
      if (!cols.IsSequence()) fail(c, cols, what + ": columns must be a list of names");
      for (const auto& col : cols) v.columns.push_back(readName(c, col, what + ": columns"));
    }
    if (n["doc"]) v.doc = readText(c, n["doc"], what + ": doc");
    try {
      problem->layout.declare(v);
    } catch (const ConfigError& err) {
      fail(c, n, err.what());
    }
  }
  for (size_t i = 0; i < problem->components.size(); ++i) {
    const PluginEntry& e = entries[i].entry;
    try {
      const size_t before = problem->layout.variables().size();
      problem->components[i]->declareVariables(problem->layout);
      // Names of the plugin's variables end up in the output files.
      for (size_t k = before; k < problem->layout.variables().size(); ++k)
        checkOutputNames(problem->layout.variables()[k].spec);
    } catch (const ConfigError& err) {
      fail(c, e.node, err.what());
    }
  }
  // Ownership defaults to the declaring instance.
  problem->layout.finalize();

  // Bounds and guesses overridden by the config.
  std::vector<VariableInfo>& vars =
      const_cast<std::vector<VariableInfo>&>(problem->layout.variables());
  if (const YAML::Node b = root["bounds"]) {
    if (!b.IsMap()) fail(c, b, "'bounds' must map variable names to {lower, upper, initial_guess}");
    for (auto it = b.begin(); it != b.end(); ++it) {
      const std::string name = it->first.Scalar();
      if (!problem->layout.has(name)) {
        try {
          problem->layout.get(name, "bounds");
        } catch (const ConfigError& err) {
          fail(c, it->first, err.what());
        }
      }
      checkKeys(c, it->second, {"lower", "upper", "initial_guess"}, "bounds of '" + name + "'");
      bounds_given[name] = it->second;
      if (it->second["initial_guess"]) guess_given[name] = it->second["initial_guess"];
      for (auto& v : vars) {
        if (v.spec.name != name) continue;
        auto set = [&](const char* key, std::vector<double>& dst) {
          if (!it->second[key]) return;
          std::vector<double> val =
              readDoubles(c, it->second[key], "bounds of '" + name + "': " + key,
                          std::string(key) != "initial_guess");
          if (val.size() == 1 && v.spec.size > 1) val.assign(v.spec.size, val[0]);
          if (static_cast<int>(val.size()) != v.spec.size)
            fail(c, it->second[key],
                 "bounds of '" + name + "': " + key + " needs " + std::to_string(v.spec.size) +
                     " values");
          dst = val;
        };
        set("lower", v.spec.lower);
        set("upper", v.spec.upper);
        set("initial_guess", v.spec.initial_guess);
      }
    }
  }
  for (const auto& v : vars) {
    const auto given = bounds_given.find(v.spec.name);
    checkBounds(c, v.spec, given == bounds_given.end() ? YAML::Node() : given->second,
                guess_given.count(v.spec.name) ? guess_given[v.spec.name] : YAML::Node());
  }

  // Terms.
  for (size_t i = 0; i < problem->components.size(); ++i) {
    const PluginEntry& e = entries[i].entry;
    auto& comp = *problem->components[i];
    try {
      comp.bind(problem->layout);
      for (auto& t : comp.dynamics()) problem->dynamics_terms.push_back({e.instance, e.plugin, t});
      for (auto& t : comp.constraints()) {
        if (const YAML::Node knots = e.node["knots"]) {
          const std::string selection = readText(c, knots, "knots");
          try {
            t.knots = KnotSelection::parse(selection);
          } catch (const ConfigError& err) {
            fail(c, knots, err.what());
          }
        }
        if (t.lower.size() != static_cast<size_t>(t.function->outputSize()) ||
            t.upper.size() != static_cast<size_t>(t.function->outputSize()))
          throw Error("constraint '" + t.function->name() + "' has bounds of the wrong size");
        problem->constraints.push_back({e.instance, e.plugin, t});
      }
      for (auto& t : comp.costs()) {
        if (t.function->outputSize() != 1)
          throw Error("cost '" + t.function->name() + "' must have one output");
        // Weights: finite, and >= 0 so that a cost stays one; growth >= 0 keeps the base
        // of (1 + growth t)^power positive.
        if (e.node["weight"]) t.weight.weight *= readFinite(c, e.node["weight"], "weight", 0, kInf);
        if (e.node["weight_growth"])
          t.weight.growth = readFinite(c, e.node["weight_growth"], "weight_growth", 0, kInf);
        if (e.node["weight_power"])
          t.weight.power = readFinite(c, e.node["weight_power"], "weight_power", -kInf, kInf);
        problem->costs.push_back({e.instance, e.plugin, t});
      }
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& ex) {
      fail(c, e.node, "plugin '" + e.plugin + "' (instance '" + e.instance + "'): " + ex.what());
    }
  }
  for (const auto& t : problem->dynamics_terms) (void)t;
  try {
    problem->dynamics =
        std::make_shared<CompositeDynamics>(problem->layout, problem->dynamics_terms);
  } catch (const ConfigError& err) {
    fail(c, root["dynamics"] ? root["dynamics"] : root, err.what());
  }

  // Horizon.
  const YAML::Node h = root["horizon"];
  if (!h)
    fail(c, root,
         "missing section 'horizon' (intervals and dt, final_time or final_time_variable)");
  checkKeys(c, h, {"intervals", "dt", "final_time", "final_time_variable", "start_time"},
            "horizon");
  if (!h["intervals"]) fail(c, h, "horizon: missing key 'intervals'");
  problem->horizon.intervals = readInt(c, h["intervals"], "horizon.intervals", 1, kMaxIntervals);
  const int given =
      (h["dt"] ? 1 : 0) + (h["final_time"] ? 1 : 0) + (h["final_time_variable"] ? 1 : 0);
  if (given != 1) fail(c, h, "horizon: give exactly one of dt, final_time, final_time_variable");
  if (h["dt"]) problem->horizon.dt = readFinite(c, h["dt"], "horizon.dt", 0, kMaxTime, true);
  if (h["final_time"])
    problem->horizon.dt = readFinite(c, h["final_time"], "horizon.final_time", 0, kMaxTime, true) /
                          problem->horizon.intervals;
  if (h["final_time_variable"]) {
    const std::string tf = readText(c, h["final_time_variable"], "horizon.final_time_variable");
    const VariableInfo* v = nullptr;
    try {
      v = &problem->layout.get(tf, "horizon");
    } catch (const ConfigError& err) {
      fail(c, h["final_time_variable"], err.what());
    }
    if (v->spec.kind != VariableKind::Parameter || v->spec.size != 1)
      fail(c, h["final_time_variable"],
           "horizon: '" + tf + "' must be a scalar parameter variable");
    problem->horizon.final_time_variable = tf;
    const double guess = v->spec.initial_guess.empty() ? 1.0 : v->spec.initial_guess[0];
    if (!(guess > 0 && guess <= kMaxTime))
      fail(c, h["final_time_variable"],
           "horizon: the initial guess of the final time '" + tf + "' is " + formatLimit(guess) +
               "; it must be > 0 and <= " + formatLimit(kMaxTime) + " s");
    problem->horizon.dt = guess / problem->horizon.intervals;
  }
  if (!(problem->horizon.dt > 0)) fail(c, h, "horizon: the step must be positive");
  if (h["start_time"])
    problem->horizon.start_time =
        readFinite(c, h["start_time"], "horizon.start_time", -kMaxTime, kMaxTime);
  const long long nlp_size =
      static_cast<long long>(problem->horizon.numKnots()) * problem->layout.knotSize();
  if (nlp_size > kMaxNlpVariables)
    fail(c, h["intervals"],
         "horizon: " + std::to_string(problem->horizon.numKnots()) + " knots of " +
             std::to_string(problem->layout.knotSize()) + " values are " +
             std::to_string(nlp_size) + " NLP variables, more than " +
             std::to_string(kMaxNlpVariables));
  const double horizon_length = problem->horizon.intervals * problem->horizon.dt;
  for (const auto& cost : problem->costs)
    if (!std::isfinite(cost.term.weight.at(horizon_length)))
      fail(c, h,
           "the weight schedule of cost '" + cost.term.function->name() + "' of plugin '" +
               cost.owner + "' overflows within the horizon (weight " +
               formatLimit(cost.term.weight.weight) + ", weight_growth " +
               formatLimit(cost.term.weight.growth) + ", weight_power " +
               formatLimit(cost.term.weight.power) + ")");

  // Initial guess: variable defaults, then components.
  const int N = problem->horizon.numKnots();
  const int nz = problem->layout.knotSize();
  problem->initial_guess.assign(N, std::vector<double>(nz, 0.0));
  for (int k = 0; k < N; ++k) {
    auto& z = problem->initial_guess[k];
    for (const auto& v : problem->layout.variables())
      for (int i = 0; i < v.spec.size; ++i)
        if (!v.spec.initial_guess.empty()) z[v.offset + i] = v.spec.initial_guess[i];
    KnotContext ctx;
    ctx.knot = k;
    ctx.num_knots = N;
    ctx.t_rel = k * problem->horizon.dt;
    ctx.t = problem->horizon.start_time + ctx.t_rel;
    ctx.horizon = problem->horizon.intervals * problem->horizon.dt;
    for (const auto& comp : problem->components) comp->initialGuess(problem->layout, ctx, z.data());
  }
  // Config-given initial guesses win over the components'.
  if (const YAML::Node b = root["bounds"])
    for (auto it = b.begin(); it != b.end(); ++it)
      if (it->second["initial_guess"]) {
        const VariableInfo& v = problem->layout.get(it->first.Scalar());
        for (auto& z : problem->initial_guess)
          for (int i = 0; i < v.spec.size; ++i) z[v.offset + i] = v.spec.initial_guess[i];
      }
  clipGuess(problem->layout, problem->initial_guess);

  // Initial state.
  const int nx = problem->layout.numStates();
  problem->initial_state.assign(problem->initial_guess[0].begin(),
                                problem->initial_guess[0].begin() + nx);
  problem->initial_state_fixed.assign(nx, false);
  for (const auto& comp : problem->components)
    comp->initialState(problem->layout, problem->initial_state.data(),
                       problem->initial_state_fixed);
  if (const YAML::Node is = root["initial_state"]) {
    if (!is.IsMap()) fail(c, is, "'initial_state' must map state names to values");
    for (auto it = is.begin(); it != is.end(); ++it) {
      const std::string name = it->first.Scalar();
      const VariableInfo* v = nullptr;
      try {
        v = &problem->layout.get(name, "initial_state");
      } catch (const ConfigError& err) {
        fail(c, it->first, err.what());
      }
      if (v->spec.kind != VariableKind::State)
        fail(c, it->first,
             "initial_state: '" + name + "' is a " + variableKindName(v->spec.kind) +
                 ", not a state");
      std::vector<double> val = readDoubles(c, it->second, "initial_state." + name);
      if (static_cast<int>(val.size()) != v->spec.size)
        fail(c, it->second,
             "initial_state." + name + ": expected " + std::to_string(v->spec.size) +
                 " values, got " + std::to_string(val.size()));
      for (int i = 0; i < v->spec.size; ++i) {
        const double lo = v->spec.lower.empty() ? -kInf : v->spec.lower[i];
        const double hi = v->spec.upper.empty() ? kInf : v->spec.upper[i];
        if (val[i] < lo || val[i] > hi)
          fail(c, it->second,
               "initial_state." + name + ": " + columnNames(v->spec)[i] + " = " +
                   formatLimit(val[i]) + " is outside its bounds [" + formatLimit(lo) + ", " +
                   formatLimit(hi) + "]");
      }
      for (int i = 0; i < v->spec.size; ++i) {
        problem->initial_state[v->offset + i] = val[i];
        problem->initial_state_fixed[v->offset + i] = true;
        problem->initial_guess[0][v->offset + i] = val[i];
      }
    }
  }

  // Integrator, transcription, solver.
  std::string integrator_plugin;
  auto single = [&](const char* key, PluginKind kind) -> PluginEntry {
    if (!root[key]) fail(c, root, std::string("missing section '") + key + "'");
    return resolveEntry(c, root[key], kind, key, registry, {}, names, key);
  };
  {
    PluginEntry e = single("integrator", PluginKind::Integrator);
    integrator_plugin = e.plugin;
    problem->integrator = construct(c, e, [&] {
      return e.cls->integrator(buildContext(c, e.instance, &s.resources), e.params);
    });
    try {
      problem->integrator->setup(*problem->dynamics);
    } catch (const ConfigError&) {
      throw;
    } catch (const std::exception& ex) {
      fail(c, e.node, "integrator '" + e.plugin + "': " + ex.what());
    }
    s.instances.emplace_back(e.plugin, e.instance);
  }
  {
    PluginEntry e = single("transcription", PluginKind::Transcription);
    s.transcription = construct(c, e, [&] {
      return e.cls->transcription(buildContext(c, e.instance, &s.resources), e.params);
    });
    s.instances.emplace_back(e.plugin, e.instance);
  }
  {
    PluginEntry e = single("solver", PluginKind::Solver);
    s.solver = construct(
        c, e, [&] { return e.cls->solver(buildContext(c, e.instance, &s.resources), e.params); });
    s.instances.emplace_back(e.plugin, e.instance);
    const SolverCapabilities cap = s.solver->capabilities();
    if (cap.uses_exact_hessian && !problem->integrator->providesExactHessian())
      fail(c, root["solver"],
           "solver '" + e.plugin + "' is set to use the exact Hessian, but integrator '" +
               integrator_plugin +
               "' provides no second derivatives; choose a limited-memory Hessian for the "
               "solver (e.g. hessian: limited-memory) or another integrator");
  }

  for (const auto& n : seq(c, root, "hooks")) {
    PluginEntry e = resolveEntry(c, n, PluginKind::Hook, "hooks", registry, {}, names);
    s.hooks.push_back(construct(
        c, e, [&] { return e.cls->hook(buildContext(c, e.instance, &s.resources), e.params); }));
    s.instances.emplace_back(e.plugin, e.instance);
  }
  if (const YAML::Node m = root["mpc"]) {
    checkKeys(c, m,
              {"duration", "apply_intervals", "max_iterations", "accept_unconverged_violation",
               "resume_unconverged", "first_plan_fallback", "feasible_iterate_after_failures"},
              "mpc");
    s.has_mpc = true;
    if (!m["duration"]) fail(c, m, "mpc: missing key 'duration' (seconds of motion)");
    s.mpc.duration = readFinite(c, m["duration"], "mpc.duration", 0, kMaxTime, true);
    if (m["apply_intervals"])
      s.mpc.apply_intervals =
          readInt(c, m["apply_intervals"], "mpc.apply_intervals", 1, problem->horizon.intervals);
    if (m["max_iterations"])
      s.mpc.max_iterations =
          readInt(c, m["max_iterations"], "mpc.max_iterations", 1, MpcSettings::kMaxRunIterations);
    // The driver checks the iteration count again; here the error gets the location.
    try {
      mpcIterationCount(s.mpc, problem->horizon.dt);
    } catch (const ConfigError& err) {
      fail(c, m["max_iterations"] ? m["max_iterations"] : m["duration"], err.what());
    }
    if (const YAML::Node a = m["accept_unconverged_violation"])
      s.mpc.accept_unconverged_violation =
          readFinite(c, a, "mpc.accept_unconverged_violation", 0, kInf);
    if (const YAML::Node r = m["resume_unconverged"])
      s.mpc.resume_unconverged = readFlag(c, r, "mpc: resume_unconverged");
    if (const YAML::Node f = m["feasible_iterate_after_failures"])
      s.mpc.feasible_iterate_after_failures =
          readInt(c, f, "mpc.feasible_iterate_after_failures (0: never)", 0,
                  MpcSettings::kMaxRunIterations);
    if (const YAML::Node r = m["first_plan_fallback"]) {
      const std::string value = r.IsScalar() ? r.Scalar() : "";
      using FirstPlan = MpcSettings::FirstPlanFallback;
      if (value == "none")
        s.mpc.first_plan_fallback = FirstPlan::None;
      else if (value == "rest")
        s.mpc.first_plan_fallback = FirstPlan::Rest;
      else if (value == "feasible_iterate")
        s.mpc.first_plan_fallback = FirstPlan::FeasibleIterate;
      else
        fail(c, r, "mpc: first_plan_fallback must be none, rest or feasible_iterate");
    }
  }
  s.problem = problem;
  return s;
}

ProblemComponent& OcpProblem::component(const std::string& instance_name) const {
  for (size_t i = 0; i < components.size(); ++i)
    if (component_names[i] == instance_name) return *components[i];
  const std::string near = closestMatch(instance_name, component_names);
  throw ConfigError("no plugin instance named '" + instance_name + "'" +
                    (near.empty() ? "" : " (did you mean '" + near + "'?)"));
}

}  // namespace ocelot
