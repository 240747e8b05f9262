#include "ocelot/plugin.hpp"

namespace ocelot {

const char* pluginKindName(PluginKind kind) {
  switch (kind) {
    case PluginKind::Dynamics:
      return "dynamics";
    case PluginKind::Constraint:
      return "constraint";
    case PluginKind::Cost:
      return "cost";
    case PluginKind::Integrator:
      return "integrator";
    case PluginKind::Transcription:
      return "transcription";
    case PluginKind::Solver:
      return "solver";
    case PluginKind::Robot:
      return "robot";
    case PluginKind::Resource:
      return "resource";
    case PluginKind::Hook:
      return "hook";
  }
  return "?";
}

std::vector<PluginKind> allPluginKinds() {
  return {PluginKind::Dynamics,   PluginKind::Constraint,    PluginKind::Cost,
          PluginKind::Integrator, PluginKind::Transcription, PluginKind::Solver,
          PluginKind::Robot,      PluginKind::Resource,      PluginKind::Hook};
}

namespace {
PluginClass makeClass(PluginKind kind, std::string name, std::string description, Schema schema,
                      std::string example) {
  PluginClass c;
  c.kind = kind;
  c.name = std::move(name);
  c.description = std::move(description);
  c.schema = std::move(schema);
  c.example_config = std::move(example);
  return c;
}
}  // namespace

void PluginRegistrar::addComponent(PluginKind kind, std::string name, std::string description,
                                   Schema schema, ComponentFactory factory, std::string example) {
  PluginClass c = makeClass(kind, std::move(name), std::move(description), std::move(schema),
                            std::move(example));
  c.component = std::move(factory);
  add(std::move(c));
}
void PluginRegistrar::addIntegrator(std::string name, std::string description, Schema schema,
                                    IntegratorFactory factory, std::string example) {
  PluginClass c = makeClass(PluginKind::Integrator, std::move(name), std::move(description),
                            std::move(schema), std::move(example));
  c.integrator = std::move(factory);
  add(std::move(c));
}
void PluginRegistrar::addTranscription(std::string name, std::string description, Schema schema,
                                       TranscriptionFactory factory, std::string example) {
  PluginClass c = makeClass(PluginKind::Transcription, std::move(name), std::move(description),
                            std::move(schema), std::move(example));
  c.transcription = std::move(factory);
  add(std::move(c));
}
void PluginRegistrar::addSolver(std::string name, std::string description, Schema schema,
                                SolverFactory factory, std::string example) {
  PluginClass c = makeClass(PluginKind::Solver, std::move(name), std::move(description),
                            std::move(schema), std::move(example));
  c.solver = std::move(factory);
  add(std::move(c));
}
void PluginRegistrar::addResource(PluginKind kind, std::string name, std::string description,
                                  Schema schema, ResourceFactory factory, std::string example) {
  PluginClass c = makeClass(kind, std::move(name), std::move(description), std::move(schema),
                            std::move(example));
  c.resource = std::move(factory);
  add(std::move(c));
}
void PluginRegistrar::addHook(std::string name, std::string description, Schema schema,
                              HookFactory factory, std::string example) {
  PluginClass c = makeClass(PluginKind::Hook, std::move(name), std::move(description),
                            std::move(schema), std::move(example));
  c.hook = std::move(factory);
  add(std::move(c));
}

}  // namespace ocelot
