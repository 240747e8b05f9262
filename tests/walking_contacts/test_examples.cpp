// The registered classes of walking_contacts: documented, bounded schemas, and
// example configs that build and pass the derivative checker (the generic
// fixture does the same with the project's robot plugin; here the test robot
// stands in when that plugin is not built).
#include <iostream>
#include <regex>

#include "support.hpp"

namespace ocelot::test {
namespace {

const std::vector<std::string> kClasses = {"contact_points", "centroidal_momentum", "flat_ground",
                                           "slope", "smooth_step"};

std::string exampleOf(const PluginClass& c) {
  std::string text = c.example_config;
  if (!registry().has(PluginKind::Robot, "urdf_robot"))
    text = std::regex_replace(text, std::regex("robot:\n(  .*\n)+"),
                              "robot: {plugin: test_robot, guess_translation: [0.02, 0, 0]}\n");
  return std::regex_replace(text, std::regex("\\$DATA"), OCELOT_SOURCE_DIR);
}

TEST(Registration, EveryClassHasADocumentedBoundedSchemaAndAnExample) {
  for (const std::string& name : kClasses) {
    SCOPED_TRACE(name);
    const PluginClass* cls = nullptr;
    for (const PluginClass* c : registry().classes())
      if (c->name == name) cls = c;
    ASSERT_NE(cls, nullptr);
    EXPECT_NE(cls->library.find("libocelot_walking_contacts"), std::string::npos);
    EXPECT_FALSE(cls->description.empty());
    EXPECT_EQ(cls->description.find('\n'), std::string::npos);
    EXPECT_FALSE(cls->example_config.empty());
    for (const ParamSpec& p : cls->schema.params()) {
      EXPECT_FALSE(p.doc.empty()) << p.name;
      if (p.type == ParamType::Double || p.type == ParamType::DoubleList) {
        EXPECT_TRUE(p.min || p.max) << p.name << " has no bounds";
      }
      EXPECT_FALSE(p.default_value.empty()) << p.name << " has no default";
    }
  }
}

TEST(Registration, ExampleConfigsBuildAndPassTheDerivativeCheck) {
  for (const std::string& name : kClasses) {
    SCOPED_TRACE(name);
    const PluginClass& cls = *[&] {
      for (const PluginClass* c : registry().classes())
        if (c->name == name) return c;
      throw Error("missing " + name);
    }();
    Config config = parseConfig(exampleOf(cls), name + " example", OCELOT_SOURCE_DIR);
    ocelot::Setup setup = buildSetup(config, registry());
    bool used = false;
    for (const auto& [plugin, instance] : setup.instances) used = used || plugin == name;
    EXPECT_TRUE(used);
    CheckOptions opt;
    opt.seed = testSeed();
    opt.sample_scale = 0.05;
    std::cout << "derivative check of the example of '" << name << "', seed " << opt.seed << "\n";
    const CheckReport r = checkProblem(*setup.problem, opt);
    EXPECT_TRUE(r.passed) << r.summary();
    EXPECT_GT(r.functions_checked, 8);
  }
}

TEST(Registration, TheCentroidalExampleSolves) {
  const PluginClass& cls = registry().get(PluginKind::Dynamics, "centroidal_momentum");
  Config config = parseConfig(exampleOf(cls), "example", OCELOT_SOURCE_DIR);
  ocelot::Setup setup = buildSetup(config, registry());
  auto nlp = setup.transcription->transcribe(setup.problem);
  OCELOT_SKIP_UNLESS_JACOBIAN_CONSISTENT(*nlp);
  const SolveResult r = setup.solver->solve(*nlp, nullptr);
  EXPECT_TRUE(solveSucceeded(r.status)) << solveStatusName(r.status) << ": " << r.message;
  std::cout << "example solved in " << r.iterations << " iterations, " << r.solve_time_s << " s\n";
}

}  // namespace
}  // namespace ocelot::test
