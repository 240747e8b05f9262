#pragma once
// Loading the build's plugins and building solvers from them, for the solver tests.
#include <gtest/gtest.h>
#include <yaml-cpp/yaml.h>

#include <iostream>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/registry.hpp"
#include "ocelot/solver.hpp"
#include "test_nlps.hpp"

namespace ocelot::test {

// The registry loaded from the build's plugin directory, once per process.
// Load failures are collected (and reported by a test) instead of hiding every
// solver behind one broken plugin.
struct LoadedPlugins {
  std::unique_ptr<PluginRegistry> registry;
  std::vector<std::string> errors;
};
const LoadedPlugins& plugins();

// Every solver class the registry knows: the suite never lists them by hand.
std::vector<std::string> solverNames();
bool hasSolver(const std::string& name);

// Builds a solver from its class with `yaml` (a mapping) as parameters.
std::shared_ptr<NlpSolver> makeSolver(const std::string& name, const std::string& yaml = "{}");

// One line with status, objective, iterations and timings, for the test log.
std::string describe(const std::string& label, const SolveResult& r);

// Expects a successful solve at the problem's known optimum.
void expectOptimum(const TestNlp& nlp, const SolveResult& r, double f_tol = 1e-5,
                   double x_tol = 2e-3);

}  // namespace ocelot::test
