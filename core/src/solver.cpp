#include "ocelot/solver.hpp"

namespace ocelot {

const char* solveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::Success:
      return "success";
    case SolveStatus::Acceptable:
      return "acceptable";
    case SolveStatus::Infeasible:
      return "infeasible";
    case SolveStatus::MaxIterations:
      return "max_iterations";
    case SolveStatus::RestorationFailed:
      return "restoration_failed";
    case SolveStatus::EvaluationError:
      return "evaluation_error";
    case SolveStatus::Interrupted:
      return "interrupted";
    case SolveStatus::Failed:
      return "failed";
  }
  return "?";
}

}  // namespace ocelot
