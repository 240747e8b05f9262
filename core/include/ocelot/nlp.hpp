#pragma once
// The generic sparse NLP a transcription emits and a solver consumes:
//   min f(x)  s.t.  g_l <= g(x) <= g_u,  x_l <= x <= x_u.
// Jacobian and Hessian in coordinate format with patterns fixed up front.
#include <string>
#include <vector>

#include "ocelot/stage_structure.hpp"

namespace ocelot {

struct NlpStructure {
  int num_variables = 0;
  int num_constraints = 0;
  std::vector<int> jac_rows, jac_cols;    // Jacobian of g
  std::vector<int> hess_rows, hess_cols;  // lower triangle of the Lagrangian Hessian
};

class SparseNlp {
 public:
  virtual ~SparseNlp() = default;

  virtual const NlpStructure& structure() const = 0;
  virtual void bounds(double* x_lower, double* x_upper, double* g_lower, double* g_upper) const = 0;
  virtual void initialGuess(double* x) const = 0;
  virtual bool hasExactHessian() const = 0;

  // Each returns false when the evaluation produced NaN/Inf; lastError() then
  // names the plugin, knot and row.
  virtual bool objective(const double* x, double& f) = 0;
  virtual bool gradient(const double* x, double* grad) = 0;
  virtual bool constraints(const double* x, double* g) = 0;
  virtual bool jacobian(const double* x, double* values) = 0;
  // sum obj_factor * d2f + sum lambda_j d2g_j
  virtual bool hessian(const double* x, double obj_factor, const double* lambda,
                       double* values) = 0;

  // "knot 4, com[z]" and "plugin 'friction' (friction_cone), knot 7, row 'left_0'".
  virtual std::string variableName(int i) const = 0;
  virtual std::string constraintName(int j) const = 0;
  virtual const std::string& lastError() const = 0;

  // The stage structure of an optimal-control NLP, or null when it has none
  // (structure-exploiting solvers refuse such an NLP).
  virtual const StageStructure* stageStructure() const { return nullptr; }
  // Evaluations may use up to `threads` threads (knots in parallel). The values
  // do not depend on the count: the NLP sums in a fixed order.
  virtual void setEvaluationThreads(int threads) { (void)threads; }
};

}  // namespace ocelot
