// The generic plugin test: every plugin class found in the registry is built
// from the example config it registers and passes the derivative checker.
// Registering a plugin is enough to get it tested.
#include <regex>

#include "ocelot/config.hpp"
#include "ocelot/derivative_check.hpp"
#include "test_support.hpp"

using namespace ocelot;

namespace {

PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry;
    reg->loadAll();
    return reg;
  }();
  return *r;
}

std::vector<std::string> pluginNames() {
  std::vector<std::string> names;
  for (const PluginClass* c : registry().classes()) names.push_back(c->name);
  return names;
}

std::string expand(std::string text) {
  return std::regex_replace(text, std::regex("\\$DATA"), OCELOT_SOURCE_DIR);
}

class EveryPlugin : public ::testing::TestWithParam<std::string> {};

}  // namespace

TEST_P(EveryPlugin, BuildsFromItsExampleAndPassesTheDerivativeCheck) {
  const PluginClass* cls = nullptr;
  for (const PluginClass* c : registry().classes())
    if (c->name == GetParam()) cls = c;
  ASSERT_NE(cls, nullptr);
  ASSERT_FALSE(cls->example_config.empty())
      << "plugin '" << cls->name << "' (" << cls->library
      << ") registers no example config, so it cannot be tested generically";
  Config config =
      parseConfig(expand(cls->example_config), cls->name + " example", OCELOT_SOURCE_DIR);
  ocelot::Setup setup = buildSetup(config, registry());
  bool used = false;
  for (const auto& [plugin, instance] : setup.instances) used = used || plugin == cls->name;
  EXPECT_TRUE(used) << "the example config of '" << cls->name << "' does not use it";
  CheckOptions opt;
  opt.seed = 20261214;
  opt.sample_scale = 0.05;
  std::cout << "derivative check of '" << cls->name << "', seed " << opt.seed << "\n";
  CheckReport report = checkProblem(*setup.problem, opt);
  EXPECT_TRUE(report.passed) << report.summary();
  EXPECT_GT(report.functions_checked, 0);
  if (cls->kind == PluginKind::Solver || cls->kind == PluginKind::Transcription) {
    // These have no functions of their own: the example must also solve.
    auto nlp = setup.transcription->transcribe(setup.problem);
    SolveResult r = setup.solver->solve(*nlp, nullptr);
    EXPECT_TRUE(solveSucceeded(r.status)) << solveStatusName(r.status) << ": " << r.message;
  }
}

INSTANTIATE_TEST_SUITE_P(Registry, EveryPlugin, ::testing::ValuesIn(pluginNames()),
                         [](const ::testing::TestParamInfo<std::string>& info) {
                           return info.param;
                         });

TEST(EveryPluginFixture, FindsThePluginsOfEveryInTreeKind) {
  const auto names = pluginNames();
  for (const char* expected : {"multiple_shooting", "quadratic", "fix_value", "double_integrator"})
    EXPECT_NE(std::find(names.begin(), names.end(), expected), names.end()) << expected;
}
