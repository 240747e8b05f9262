#pragma once
// NLP solver backends see only a SparseNlp.
#include <functional>
#include <string>
#include <vector>

#include "ocelot/nlp.hpp"

namespace ocelot {

struct SolverCapabilities {
  bool equality_constraints = true;
  bool inequality_constraints = true;
  bool variable_bounds = true;
  bool uses_exact_hessian = true;  // with the current options
  bool warm_start_multipliers = true;
  int max_variables = -1;  // -1: no limit
  // The solver needs the NLP's stage structure (SparseNlp::stageStructure()).
  bool needs_stage_structure = false;
};

// A constraint row that a solver softened (an elastic path row) and that is
// still violated at the returned point, by `violation` (in the row's units).
struct SoftenedRow {
  int row = 0;
  double violation = 0.0;
};

// A primal-dual point, for warm starts and results.
struct PrimalDual {
  std::vector<double> x;
  std::vector<double> lambda;   // constraint multipliers
  std::vector<double> z_lower;  // bound multipliers
  std::vector<double> z_upper;
  bool hasMultipliers() const { return !lambda.empty(); }
};

enum class SolveStatus {
  Success,
  Acceptable,
  // A real-time iteration: a budget of iterations on a linearisation, not
  // converged; the plan meets the dynamics and the initial state, and the
  // path rows it violates are in SolveResult::softened_rows.
  RealTimeIteration,
  Infeasible,
  MaxIterations,
  RestorationFailed,
  EvaluationError,
  Interrupted,
  Failed,
};
const char* solveStatusName(SolveStatus status);
// Whether a status, by its name (as summary.json writes it), is a solve whose plan applies.
bool solveStatusNameSucceeded(const std::string& name);
inline bool solveSucceeded(SolveStatus s) {
  return s == SolveStatus::Success || s == SolveStatus::Acceptable ||
         s == SolveStatus::RealTimeIteration;
}

struct SolveResult {
  SolveStatus status = SolveStatus::Failed;
  std::string message;
  PrimalDual solution;
  double objective = 0.0;
  int iterations = 0;
  double solve_time_s = 0.0;
  double eval_time_s = 0.0;  // time spent in function evaluations
  // Time in factorisations and solves of the linear (KKT) systems; negative when
  // the solver does not report it.
  double linear_solver_time_s = -1.0;
  // Of linear_solver_time_s: the factorisations alone, their count and their
  // floating-point operations; negative when the solver does not report them.
  double factorization_time_s = -1.0;
  int factorizations = -1;
  double linear_solver_flops = -1.0;
  // Linearisations of the NLP (derivative evaluations) and iterations on the
  // subproblems they define (for an interior-point method, both its iterations;
  // for a real-time iteration, one or two linearisations and a budget of QP
  // iterations); negative when not reported.
  int linearizations = -1;
  int qp_iterations = -1;
  // Rows the solver softened that are violated at the solution, largest first.
  std::vector<SoftenedRow> softened_rows;
  // The last iterate whose constraint violation was within the solver's
  // feasibility tolerance (empty when none was, or the solver does not track
  // it). A solve stopped by its limit may still offer a feasible plan.
  std::vector<double> last_feasible_x;
};

// Stationarity residual r = grad f + J^T lambda - z_lower + z_upper of a
// primal-dual point (Ipopt's sign convention), written into `residual` (size n,
// may be null); returns the index of its largest entry in absolute value (-1
// when n = 0 or an evaluation failed). Diagnoses warm starts.
class SparseNlp;
int stationarityResidual(SparseNlp& nlp, const PrimalDual& point, std::vector<double>* residual);

class NlpSolver {
 public:
  virtual ~NlpSolver() = default;
  virtual SolverCapabilities capabilities() const = 0;
  // `start` may be null (cold start from nlp.initialGuess) or carry a primal
  // (and possibly dual) warm start.
  virtual SolveResult solve(SparseNlp& nlp, const PrimalDual* start) = 0;
  // Asks a running solve to stop at the next iteration (from a signal handler).
  virtual void requestStop() = 0;
};

}  // namespace ocelot
