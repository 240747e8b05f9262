#pragma once
// A problem component is what the dynamics, constraint and cost plugins build:
// it declares the variables it owns and contributes dynamics, constraint and
// cost terms, each a KnotFunction over named variables.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/function.hpp"
#include "ocelot/params.hpp"
#include "ocelot/variables.hpp"

namespace ocelot {

class ResourceRegistry;

// Which knots a term applies to.
struct KnotSelection {
  enum class Which { All, Initial, Final, Interior, AllButInitial, List };
  Which which = Which::All;
  std::vector<int> list;  // for List; negative indices count from the end
  bool contains(int knot, int num_knots) const;
  static KnotSelection parse(
      const std::string& text);  // all|initial|final|interior|all_but_initial
};

struct DynamicsTerm {
  KnotFunctionPtr function;         // outputs the time derivative of `states`
  std::vector<std::string> states;  // owned states, concatenated in output order
};

struct ConstraintTerm {
  KnotFunctionPtr function;
  std::vector<double> lower;  // per output row (-kInf allowed)
  std::vector<double> upper;  // per output row (kInf allowed); lower == upper: equality
  KnotSelection knots;
};

// Time-varying weight w(t_rel) = weight * (1 + growth * t_rel)^power, the paper's fix
// for procrastination over a receding horizon.
struct WeightSchedule {
  double weight = 1.0;
  double growth = 0.0;
  double power = 1.0;
  double at(double t_rel) const;
};

struct CostTerm {
  enum class Type { Lagrange, Mayer };
  KnotFunctionPtr function;  // scalar output
  Type type = Type::Lagrange;
  WeightSchedule weight;
};

// What a component sees while it is built.
struct BuildContext {
  std::string instance_name;  // unique name of this plugin instance in the config
  std::string config_file;
  std::string config_dir;  // relative paths in parameters resolve against this
  ResourceRegistry* resources = nullptr;
};

class ProblemComponent {
 public:
  virtual ~ProblemComponent() = default;

  // Phase 1: declare owned variables.
  virtual void declareVariables(VariableLayout& layout) { (void)layout; }
  // Phase 2: all variables are known; build the terms.
  virtual void bind(const VariableLayout& layout) { (void)layout; }

  virtual std::vector<DynamicsTerm> dynamics() const { return {}; }
  virtual std::vector<ConstraintTerm> constraints() const { return {}; }
  virtual std::vector<CostTerm> costs() const { return {}; }

  // Initial guess of the owned variables at one knot (z is the whole knot
  // vector; write only your own entries). Called after the layout is fixed.
  virtual void initialGuess(const VariableLayout& layout, const KnotContext& ctx, double* z) const {
    (void)layout, (void)ctx, (void)z;
  }
  // Initial state of owned states for the initial-state constraint; mark the
  // entries you fix in `fixed`. Called after initialGuess.
  virtual void initialState(const VariableLayout& layout, double* x0,
                            std::vector<bool>& fixed) const {
    (void)layout, (void)x0, (void)fixed;
  }

  // Runtime parameters (references, weights) that MPC hooks may change between
  // solves without rebuilding the problem.
  virtual std::vector<std::string> runtimeParameterNames() const { return {}; }
  virtual std::vector<double> runtimeParameter(const std::string& name) const;
  virtual void setRuntimeParameter(const std::string& name, const std::vector<double>& value);
};

// Shared objects built by resource plugins (e.g. a robot model, a walking
// surface) and looked up by other plugins by name.
class Resource {
 public:
  virtual ~Resource() = default;
};

class ResourceRegistry {
 public:
  void add(const std::string& name, std::shared_ptr<Resource> resource);
  bool has(const std::string& name) const;
  std::vector<std::string> names() const;
  // Typed lookup; throws ConfigError naming `requester` if absent or of another type.
  template <class T>
  std::shared_ptr<T> get(const std::string& name, const std::string& requester) const {
    auto r = std::dynamic_pointer_cast<T>(getRaw(name, requester));
    if (!r) failType(name, requester);
    return r;
  }

 private:
  std::shared_ptr<Resource> getRaw(const std::string& name, const std::string& requester) const;
  [[noreturn]] void failType(const std::string& name, const std::string& requester) const;
  std::map<std::string, std::shared_ptr<Resource>> resources_;
};

}  // namespace ocelot
