#pragma once
// The stage structure of an optimal-control NLP, beside its flat SparseNlp:
// which variables and constraint rows belong to which knot, and how each
// integrator defect couples two neighbouring knots. Structure-exploiting
// solvers (a Riccati recursion) need it; general NLP solvers ignore it.
//
// Variables of knot k are its state block x_k and control block u_k; global
// parameters p (static parameters, a free final time) are shared by all knots.
// Row kinds:
//  - initial-state rows: g = x[variable], fixed by the bounds to the initial state;
//  - defect rows of interval k: depend on (x_k, u_k, x_{k+1}, u_{k+1}, p) only,
//    one row per state, equal to zero;
//  - path rows of knot k: depend on (x_k, u_k, p) only, with any bounds.
// Every row is of exactly one kind. The Jacobian and the Hessian of the
// Lagrangian must respect this coupling: a solver checks their patterns
// against it and names the first entry that does not.
#include <vector>

namespace ocelot {

struct IndexRange {
  int begin = 0;
  int size = 0;
  int end() const { return begin + size; }
  bool contains(int i) const { return i >= begin && i < begin + size; }
};

struct StageStructure {
  struct Knot {
    IndexRange state;      // NLP variable indices of x_k
    IndexRange control;    // NLP variable indices of u_k
    IndexRange path_rows;  // constraint rows of knot k
  };
  struct Interval {
    IndexRange defect_rows;  // as many rows as states: the defect of knots k -> k+1
  };
  struct InitialStateRow {
    int row = 0;       // constraint row, g_row = x[variable]
    int variable = 0;  // an NLP index inside knot 0's state block
  };

  std::vector<Knot> knots;          // N + 1 knots
  std::vector<Interval> intervals;  // N intervals, interval k joins knots k and k + 1
  std::vector<int> parameters;      // NLP indices of the global parameters
  std::vector<InitialStateRow> initial_state_rows;

  int numKnots() const { return static_cast<int>(knots.size()); }
};

}  // namespace ocelot
