#pragma once
// The example problem registered with every integrator plugin, for the generic
// all-plugins test fixture: the Goddard rocket with a free final time, so the
// derivatives w.r.t. the step h are exercised too.
#include <string>

namespace ocelot::integrators {

inline std::string exampleConfig(const std::string& integrator, bool exact_hessian) {
  return "horizon: {intervals: 5, final_time_variable: final_time}\n"
         "variables:\n"
         "  - {name: final_time, kind: parameter, lower: [0.05], upper: [1.0], "
         "initial_guess: [0.2]}\n"
         "dynamics: [{plugin: goddard_rocket}]\n"
         "constraints: [{plugin: fix_value, variable: mass, value: [0.6]}]\n"
         "costs: [{plugin: linear, variable: altitude, coefficients: [-1], type: mayer}]\n"
         "integrator: {plugin: " +
         integrator +
         "}\n"
         "transcription: {plugin: multiple_shooting}\n"
         "solver: {plugin: ipopt" +
         (exact_hessian ? std::string() : std::string(", hessian: limited-memory")) + "}\n";
}

}  // namespace ocelot::integrators
