#include "solver_fixture.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

#include "ocelot/params.hpp"

namespace ocelot::test {

namespace {
std::unique_ptr<PluginRegistry> loadDirectory(const std::string& dir,
                                              std::vector<std::string>& errors) {
  auto registry = std::make_unique<PluginRegistry>();
  registry->setSearchPath({dir});
  try {
    registry->loadAll();
    return registry;
  } catch (const std::exception& e) {
    errors.push_back(std::string("loadAll: ") + e.what());
  }
  // Fall back to loading file by file so one broken plugin does not hide the rest.
  registry = std::make_unique<PluginRegistry>();
  std::vector<std::string> files;
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    const std::string file = entry.path().filename().string();
    if (file.rfind("libocelot_", 0) == 0 && entry.path().extension() == ".so")
      files.push_back(entry.path().string());
  }
  if (ec) errors.push_back("cannot list " + dir + ": " + ec.message());
  std::sort(files.begin(), files.end());
  for (const auto& path : files) {
    try {
      registry->loadLibrary(path);
    } catch (const std::exception& e) {
      errors.push_back(path + ": " + e.what());
    }
  }
  return registry;
}
}  // namespace

const LoadedPlugins& plugins() {
  static const LoadedPlugins* loaded = [] {
    auto* p = new LoadedPlugins;
    p->registry = loadDirectory(OCELOT_BUILD_PLUGIN_DIR, p->errors);
    return p;
  }();
  return *loaded;
}

std::vector<std::string> solverNames() {
  std::vector<std::string> names;
  for (const PluginClass* cls : plugins().registry->classes(PluginKind::Solver))
    names.push_back(cls->name);
  return names;
}

bool hasSolver(const std::string& name) {
  return plugins().registry->has(PluginKind::Solver, name);
}

std::shared_ptr<NlpSolver> makeSolver(const std::string& name, const std::string& yaml) {
  const PluginClass& cls = plugins().registry->get(PluginKind::Solver, name);
  const Params params =
      validateParams(cls.schema, YAML::Load(yaml), "<test>", "solver '" + name + "'", {});
  BuildContext context;
  context.instance_name = "solver";
  return cls.solver(context, params);
}

std::string describe(const std::string& label, const SolveResult& r) {
  char line[256];
  std::snprintf(line, sizeof line, "%-28s %-14s f=%.8g iter=%d solve=%.2f ms eval=%.2f ms",
                label.c_str(), solveStatusName(r.status), r.objective, r.iterations,
                1e3 * r.solve_time_s, 1e3 * r.eval_time_s);
  return line;
}

void expectOptimum(const TestNlp& nlp, const SolveResult& r, double f_tol, double x_tol) {
  EXPECT_TRUE(solveSucceeded(r.status)) << solveStatusName(r.status) << ": " << r.message;
  EXPECT_NEAR(r.objective, nlp.f_star, f_tol * std::max(1.0, std::abs(nlp.f_star))) << r.message;
  ASSERT_EQ(r.solution.x.size(), static_cast<size_t>(nlp.n()));
  for (size_t i = 0; i < nlp.x_star.size(); ++i)
    EXPECT_NEAR(r.solution.x[i], nlp.x_star[i], x_tol) << "x[" << i << "]";
  EXPECT_GT(r.iterations, 0);
  // The times are reported (never compared: the host's load decides them).
  EXPECT_TRUE(std::isfinite(r.eval_time_s) && r.eval_time_s >= 0.0) << r.eval_time_s;
  EXPECT_TRUE(std::isfinite(r.solve_time_s) && r.solve_time_s >= 0.0) << r.solve_time_s;
  std::cout << describe(nlp.name(), r) << "\n";
}

}  // namespace ocelot::test
