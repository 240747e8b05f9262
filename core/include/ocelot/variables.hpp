#pragma once
// Named, typed variable groups. Plugins declare the variables they own and look
// up the ones they read by name; the layout assigns each a range of the knot
// vector z = [x (states), u (controls), p (static parameters)].
#include <limits>
#include <map>
#include <string>
#include <vector>

namespace ocelot {

enum class VariableKind { State, Control, Parameter };
const char* variableKindName(VariableKind kind);

// How components are named in outputs when no explicit column names are given.
enum class VariableShape {
  Generic,     // <name>_0, <name>_1, ...  (a scalar is just <name>)
  Vector3,     // <name>_x, <name>_y, <name>_z
  Quaternion,  // <name>_w, <name>_x, <name>_y, <name>_z
};

constexpr double kInf = std::numeric_limits<double>::infinity();

// Largest variable and knot vector a layout accepts (a declaration beyond them
// is a ConfigError naming the variable and its plugin).
constexpr int kMaxVariableSize = 1000;
constexpr int kMaxKnotSize = 10000;

// Names that end up in output files (variable, column and plugin instance names):
// ASCII letters, digits, '_', '-' and '.', starting with a letter or '_', at most
// kMaxNameLength characters, so that they need no quoting in CSV or JSON.
constexpr size_t kMaxNameLength = 100;
bool isOutputName(const std::string& name);
// Why `name` is not an output name, e.g. "'z,y' has the character ','"; empty if it is one.
std::string outputNameProblem(const std::string& name);

struct VariableSpec;
// Throws ConfigError naming the variable's plugin unless its name and explicit
// column names are output names (buildSetup checks every declared variable).
void checkOutputNames(const VariableSpec& spec);

struct VariableSpec {
  std::string name;
  VariableKind kind = VariableKind::State;
  int size = 1;
  VariableShape shape = VariableShape::Generic;
  std::vector<std::string> columns;  // explicit output column names (optional)
  std::vector<double> lower;         // bounds per component (empty: unbounded)
  std::vector<double> upper;
  std::vector<double> initial_guess;  // per component (empty: zeros)
  std::string owner;                  // filled by the declarer: the owning plugin instance
  std::string doc;
};

// Output column names of a variable.
std::vector<std::string> columnNames(const VariableSpec& spec);

struct VariableInfo {
  VariableSpec spec;
  int offset = 0;  // offset in the knot vector z = [x, u, p]
};

class VariableLayout {
 public:
  // Throws ConfigError if a name is declared twice (naming both owners) or the
  // sizes pass kMaxVariableSize / kMaxKnotSize.
  void declare(VariableSpec spec);
  // Assigns offsets; after this no more declarations.
  void finalize();
  bool finalized() const { return finalized_; }

  bool has(const std::string& name) const;
  // Throws ConfigError naming `requester` and listing close names when absent.
  const VariableInfo& get(const std::string& name, const std::string& requester = "") const;
  const std::vector<VariableInfo>& variables() const { return variables_; }

  int numStates() const { return nx_; }
  int numControls() const { return nu_; }
  int numParameters() const { return np_; }
  int knotSize() const { return nx_ + nu_ + np_; }
  int stateOffset() const { return 0; }
  int controlOffset() const { return nx_; }
  int parameterOffset() const { return nx_ + nu_; }

  // "com[z]" for knot-vector index i.
  std::string componentName(int z_index) const;
  // The variable owning knot-vector index i.
  const VariableInfo& variableAt(int z_index) const;

 private:
  std::vector<VariableInfo> variables_;
  std::map<std::string, size_t> index_;
  int nx_ = 0, nu_ = 0, np_ = 0;
  bool finalized_ = false;
};

}  // namespace ocelot
