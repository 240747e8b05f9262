#pragma once
// The derivative checker: compares Jacobians and Lagrangian Hessian blocks with
// central finite differences at seeded random points, and verifies that no
// nonzero falls outside the declared sparsity.
#include <cstdint>
#include <string>
#include <vector>

#include "ocelot/function.hpp"
#include "ocelot/integrator.hpp"
#include "ocelot/nlp.hpp"
#include "ocelot/problem.hpp"

namespace ocelot {

struct CheckOptions {
  uint64_t seed = 42;
  int points = 3;             // random points per function
  double step = 1e-6;         // central-difference step (Jacobian); Hessian uses sqrt-scaled
  double tolerance = 1e-4;    // relative to max(1, |value|)
  double sample_scale = 1.0;  // random points are x_guess + scale * N(0,1)
};

struct CheckEntry {
  std::string owner;     // plugin instance
  std::string function;  // function name
  std::string what;      // "jacobian" | "hessian" | "sparsity-jacobian" | "sparsity-hessian"
  std::string location;  // "row 'left_0 cone', variable com[z]"
  double analytic = 0.0;
  double numeric = 0.0;
  double error = 0.0;  // relative error
};

struct CheckReport {
  bool passed = true;
  int functions_checked = 0;
  std::vector<CheckEntry> failures;  // worst first
  CheckEntry worst;                  // worst entry overall
  std::string summary() const;
};

// Check one function. `z0` is the centre of the random points (size inputSize()).
CheckReport checkFunction(const KnotFunction& f, const std::vector<std::string>& input_names,
                          const std::string& owner, const std::vector<double>& z0,
                          const KnotContext& ctx, const CheckOptions& options);

// Check an integrator's defect over an interval around w0.
CheckReport checkIntegrator(const Integrator& integrator, const std::string& owner,
                            const std::vector<double>& w0, const IntervalContext& ctx,
                            const CheckOptions& options);

// Every function of every component in the problem, and the integrator.
CheckReport checkProblem(const OcpProblem& problem, const CheckOptions& options);

// The assembled NLP: gradient, constraint Jacobian and Lagrangian Hessian
// against finite differences of the NLP's own functions at `x` (plus seeded
// perturbations), so that assembly errors (misplaced blocks) are caught too.
CheckReport checkNlp(SparseNlp& nlp, const std::vector<double>& x, const CheckOptions& options);

}  // namespace ocelot
