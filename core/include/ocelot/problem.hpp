#pragma once
// The optimal control problem: everything the config composed, before
// transcription. Owned by the core; plugins only contribute terms.
#include <memory>
#include <string>
#include <vector>

#include "ocelot/component.hpp"
#include "ocelot/dynamics.hpp"
#include "ocelot/integrator.hpp"
#include "ocelot/nlp.hpp"
#include "ocelot/solver.hpp"

namespace ocelot {

struct Horizon {
  int intervals = 20;
  double dt = 0.1;                  // fixed step (when final_time_variable is empty)
  std::string final_time_variable;  // a static parameter holding the free final time
  double start_time = 0.0;
  int numKnots() const { return intervals + 1; }
};

// A term together with the plugin instance that contributed it.
template <class Term>
struct Owned {
  std::string owner;   // plugin instance name
  std::string plugin;  // plugin class name
  Term term;
};

struct OcpProblem {
  VariableLayout layout;
  std::vector<std::string> component_names;
  std::vector<std::shared_ptr<ProblemComponent>> components;
  std::vector<Owned<DynamicsTerm>> dynamics_terms;
  std::vector<Owned<ConstraintTerm>> constraints;
  std::vector<Owned<CostTerm>> costs;
  std::shared_ptr<const ContinuousDynamics> dynamics;
  std::shared_ptr<Integrator> integrator;
  Horizon horizon;
  std::vector<double> initial_state;      // nx values
  std::vector<bool> initial_state_fixed;  // which states the initial constraint fixes
  // Initial guess for every knot vector, from components and config.
  std::vector<std::vector<double>> initial_guess;

  // The component that owns a runtime parameter; throws naming the instance.
  ProblemComponent& component(const std::string& instance_name) const;
};

// The sparse NLP of a transcribed problem, with access to the trajectory.
class TranscribedNlp : public SparseNlp {
 public:
  virtual const OcpProblem& problem() const = 0;
  virtual int numKnots() const = 0;
  // The knot vector z_k = [x, u, p] at knot k of the NLP point x.
  virtual void knotVector(const double* x, int k, double* z) const = 0;
  virtual double knotTime(const double* x, int k) const = 0;
  // Offsets and step for the MPC driver.
  virtual void setStartTime(double t0) = 0;
  virtual double startTime() const = 0;
  virtual void setInitialState(const double* x0) = 0;
  // Replace the initial guess (the cold-start point).
  virtual void setInitialGuess(const std::vector<double>& x) = 0;
  // Shift a primal-dual point by `knots` knots, extrapolating the last ones.
  virtual PrimalDual shift(const PrimalDual& point, int knots) const = 0;
  // The rows that fix the initial state, each g_row = x[variable]. After a
  // shift the driver re-solves their multipliers for stationarity at the new
  // first knot (the old ones belong to the old first knot).
  struct InitialStateRow {
    int row = 0;
    int variable = 0;
  };
  virtual std::vector<InitialStateRow> initialStateRows() const { return {}; }
  // Largest bound or constraint violation at x and where it is.
  struct Violation {
    double value = 0.0;
    std::string where;
  };
  virtual Violation maxViolation(const double* x) = 0;
};

class Transcription {
 public:
  virtual ~Transcription() = default;
  virtual std::unique_ptr<TranscribedNlp> transcribe(std::shared_ptr<const OcpProblem> problem) = 0;
};

}  // namespace ocelot
