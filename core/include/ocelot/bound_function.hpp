#pragma once
// A knot function bound to a variable layout: its local inputs resolved to
// knot-vector indices, and the scratch to call it without allocating.
#include <string>
#include <vector>

#include "ocelot/function.hpp"
#include "ocelot/variables.hpp"

namespace ocelot {

struct BoundFunction {
  KnotFunctionPtr function;
  std::string owner;                     // plugin instance, for messages
  std::vector<int> input_index;          // local input -> knot-vector index
  std::vector<std::string> input_names;  // per local input, "com_z"

  // Resolve inputs; throws ConfigError naming `owner` for unknown variables or
  // size mismatches.
  static BoundFunction bind(KnotFunctionPtr function, const VariableLayout& layout,
                            const std::string& owner);
  void gather(const double* z_knot, double* z_local) const {
    for (size_t i = 0; i < input_index.size(); ++i) z_local[i] = z_knot[input_index[i]];
  }
  int inputSize() const { return static_cast<int>(input_index.size()); }
};

// Per-call scratch of a bound function.
struct BoundFunctionData {
  std::unique_ptr<FunctionData> data;
  std::vector<double> z, out, jac, hes, weights;
  explicit BoundFunctionData(const BoundFunction& b)
      : data(b.function->createData()),
        z(b.inputSize()),
        out(b.function->outputSize()),
        jac(b.function->jacobianSparsity().nnz()),
        hes(b.function->hessianSparsity().nnz()),
        weights(b.function->outputSize()) {}
};

}  // namespace ocelot
