#pragma once
// Errors raised by ocelot. Every message names what is wrong and where
// (file:line:column, key, plugin, knot or variable).
#include <stdexcept>
#include <string>

namespace ocelot {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad configuration: unknown key, wrong type, out of range, missing parameter.
class ConfigError : public Error {
 public:
  using Error::Error;
};

// Plugin discovery and loading failures.
class PluginError : public Error {
 public:
  using Error::Error;
};

// Numerical faults during evaluation (NaN/Inf) with plugin and knot.
class EvaluationError : public Error {
 public:
  using Error::Error;
};

}  // namespace ocelot
