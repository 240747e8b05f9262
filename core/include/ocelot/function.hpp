#pragma once
// The unit every plugin's mathematics is made of: a vector function of the
// variables at one knot, with declared sparse first derivatives and the
// multiplier-weighted second derivative (for an exact Hessian of the Lagrangian).
//
// Inputs are named variables; the core gathers their values into the local
// vector z (in the order of inputs()) so a function never sees global indices.
#include <memory>
#include <string>
#include <vector>

namespace ocelot {

// Coordinate-format pattern. Jacobian: (output row, local input column).
// Hessian: lower triangle over local inputs, row >= col.
struct Sparsity {
  std::vector<int> rows;
  std::vector<int> cols;
  int nnz() const { return static_cast<int>(rows.size()); }
  void add(int r, int c) {
    rows.push_back(r);
    cols.push_back(c);
  }
  static Sparsity dense(int num_rows, int num_cols);
  static Sparsity denseLowerTriangle(int n);
};

// Where and when a function is evaluated.
struct KnotContext {
  int knot = 0;  // 0 .. num_knots-1
  int num_knots = 1;
  double t = 0.0;        // absolute time of the knot [s]
  double t_rel = 0.0;    // time since the start of the horizon [s]
  double horizon = 0.0;  // horizon length [s]
};

// Per-knot scratch and caches of one function; created once, reused every call.
class FunctionData {
 public:
  virtual ~FunctionData() = default;
};

struct FunctionInput {
  std::string variable;  // variable name
  int size = 0;          // filled when the function is bound to a layout
};

class KnotFunction {
 public:
  virtual ~KnotFunction() = default;

  // A short name unique within its plugin ("friction_cone").
  virtual std::string name() const = 0;
  // Variables read, in the order of the local input vector z.
  virtual std::vector<FunctionInput> inputs() const = 0;
  virtual int outputSize() const = 0;
  // Label of an output row, used in reports ("left_0 friction").
  virtual std::string outputName(int row) const;

  virtual const Sparsity& jacobianSparsity() const = 0;
  virtual const Sparsity& hessianSparsity() const = 0;

  virtual std::unique_ptr<FunctionData> createData() const { return nullptr; }

  // out[outputSize()]
  virtual void evaluate(const double* z, const KnotContext& ctx, FunctionData* data,
                        double* out) const = 0;
  // values[jacobianSparsity().nnz()], in pattern order.
  virtual void jacobian(const double* z, const KnotContext& ctx, FunctionData* data,
                        double* values) const = 0;
  // values[hessianSparsity().nnz()] of sum_i weights[i] * d^2 out_i / dz^2.
  virtual void hessian(const double* z, const KnotContext& ctx, FunctionData* data,
                       const double* weights, double* values) const = 0;

  int inputSize() const;
};

using KnotFunctionPtr = std::shared_ptr<const KnotFunction>;

}  // namespace ocelot
