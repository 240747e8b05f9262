#pragma once
// The example problem registered with each solver plugin, for the generic
// all-plugins test fixture: a 10-interval double-integrator minimum-energy
// transfer (x'' = u from rest at 0 to rest at 1 in 1 s; optimum 12 in the
// continuous limit), small enough for the dense NLopt backend.
#include <string>

namespace ocelot::solvers {

// `solver` is the YAML flow mapping of the solver section, e.g. "{plugin: ipopt}".
inline std::string exampleConfig(const std::string& solver) {
  return "description: double-integrator minimum-energy transfer\n"
         "horizon: {intervals: 10, final_time: 1.0}\n"
         "dynamics: [{plugin: double_integrator}]\n"
         "initial_state: {position: [0], velocity: [0]}\n"
         "constraints:\n"
         "  - {plugin: fix_value, name: final_position, variable: position, value: [1], "
         "knots: final}\n"
         "  - {plugin: fix_value, name: final_velocity, variable: velocity, value: [0], "
         "knots: final}\n"
         "costs: [{plugin: quadratic, name: effort, variable: acceleration, weights: [2]}]\n"
         "integrator: {plugin: trapezoidal}\n"
         "transcription: {plugin: multiple_shooting}\n"
         "solver: " +
         solver + "\n";
}

}  // namespace ocelot::solvers
