#pragma once
// Plugin registration. A plugin is a shared library exporting one C entry point,
// `ocelot_plugin_v1`, that returns a descriptor with the ABI tag it was built
// with and a function registering its classes:
//
//   OCELOT_PLUGIN(registry) {
//     registry.addCost("my_task", "One-line description", schema, factory, example);
//   }
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/abi.hpp"
#include "ocelot/component.hpp"
#include "ocelot/integrator.hpp"
#include "ocelot/params.hpp"
#include "ocelot/problem.hpp"
#include "ocelot/solver.hpp"

namespace ocelot {

// Kinds are the slots a config fills. Components (dynamics, constraint, cost)
// contribute terms to the problem; the others fill single slots.
enum class PluginKind {
  Dynamics,
  Constraint,
  Cost,
  Integrator,
  Transcription,
  Solver,
  Robot,     // a resource named "robot"
  Resource,  // other shared resources (walking surface, ...)
  Hook,      // receding-horizon hooks
};
const char* pluginKindName(PluginKind kind);
std::vector<PluginKind> allPluginKinds();

class MpcHook;

using ComponentFactory =
    std::function<std::shared_ptr<ProblemComponent>(const BuildContext&, const Params&)>;
using IntegratorFactory =
    std::function<std::shared_ptr<Integrator>(const BuildContext&, const Params&)>;
using TranscriptionFactory =
    std::function<std::shared_ptr<Transcription>(const BuildContext&, const Params&)>;
using SolverFactory = std::function<std::shared_ptr<NlpSolver>(const BuildContext&, const Params&)>;
using ResourceFactory =
    std::function<std::shared_ptr<Resource>(const BuildContext&, const Params&)>;
using HookFactory = std::function<std::shared_ptr<MpcHook>(const BuildContext&, const Params&)>;

struct PluginClass {
  PluginKind kind = PluginKind::Cost;
  std::string name;
  std::string description;  // one line
  Schema schema;
  // A minimal YAML problem that uses this class, so the generic test fixture
  // can build and check it (see docs/plugin-guide.md). `$DATA` expands to the
  // source tree's root.
  std::string example_config;
  std::string library;  // file it was loaded from (filled by the loader)

  ComponentFactory component;
  IntegratorFactory integrator;
  TranscriptionFactory transcription;
  SolverFactory solver;
  ResourceFactory resource;
  HookFactory hook;
};

class PluginRegistrar {
 public:
  virtual ~PluginRegistrar() = default;
  virtual void add(PluginClass cls) = 0;

  void addComponent(PluginKind kind, std::string name, std::string description, Schema schema,
                    ComponentFactory factory, std::string example_config = "");
  void addIntegrator(std::string name, std::string description, Schema schema,
                     IntegratorFactory factory, std::string example_config = "");
  void addTranscription(std::string name, std::string description, Schema schema,
                        TranscriptionFactory factory, std::string example_config = "");
  void addSolver(std::string name, std::string description, Schema schema, SolverFactory factory,
                 std::string example_config = "");
  void addResource(PluginKind kind, std::string name, std::string description, Schema schema,
                   ResourceFactory factory, std::string example_config = "");
  void addHook(std::string name, std::string description, Schema schema, HookFactory factory,
               std::string example_config = "");
};

// The descriptor returned by the entry point. Plain C layout; abi_tag is read
// before anything else is touched.
struct PluginDescriptor {
  unsigned struct_version;  // 1
  const char* abi_tag;
  void (*register_classes)(PluginRegistrar* registrar);
};

}  // namespace ocelot

#define OCELOT_PLUGIN_ENTRY_SYMBOL "ocelot_plugin_v1"

#define OCELOT_PLUGIN(registrar_var)                                                  \
  static void ocelot_register_classes_impl(::ocelot::PluginRegistrar& registrar_var); \
  static void ocelot_register_classes_c(::ocelot::PluginRegistrar* r) {               \
    ocelot_register_classes_impl(*r);                                                 \
  }                                                                                   \
  extern "C" __attribute__((visibility("default"))) const ::ocelot::PluginDescriptor* \
  ocelot_plugin_v1() {                                                                \
    static const ::ocelot::PluginDescriptor descriptor{1, OCELOT_ABI_TAG,             \
                                                       &ocelot_register_classes_c};   \
    return &descriptor;                                                               \
  }                                                                                   \
  static void ocelot_register_classes_impl(::ocelot::PluginRegistrar& registrar_var)
