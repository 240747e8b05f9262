#include "ocelot/solver.hpp"

#include <cmath>

#include "ocelot/nlp.hpp"

namespace ocelot {

bool solveStatusNameSucceeded(const std::string& name) {
  return name == solveStatusName(SolveStatus::Success) ||
         name == solveStatusName(SolveStatus::Acceptable) ||
         name == solveStatusName(SolveStatus::RealTimeIteration);
}

const char* solveStatusName(SolveStatus status) {
  switch (status) {
    case SolveStatus::Success:
      return "success";
    case SolveStatus::Acceptable:
      return "acceptable";
    case SolveStatus::RealTimeIteration:
      return "real_time_iteration";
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

int stationarityResidual(SparseNlp& nlp, const PrimalDual& point, std::vector<double>* residual) {
  const NlpStructure& s = nlp.structure();
  const size_t n = static_cast<size_t>(s.num_variables);
  std::vector<double> local;
  std::vector<double>& r = residual ? *residual : local;
  r.assign(n, 0.0);
  if (n == 0 || point.x.size() != n) return -1;
  if (!nlp.gradient(point.x.data(), r.data())) return -1;
  if (point.lambda.size() == static_cast<size_t>(s.num_constraints) && !s.jac_rows.empty()) {
    std::vector<double> values(s.jac_rows.size());
    if (!nlp.jacobian(point.x.data(), values.data())) return -1;
    for (size_t e = 0; e < values.size(); ++e)
      r[static_cast<size_t>(s.jac_cols[e])] +=
          values[e] * point.lambda[static_cast<size_t>(s.jac_rows[e])];
  }
  if (point.z_lower.size() == n)
    for (size_t i = 0; i < n; ++i) r[i] -= point.z_lower[i];
  if (point.z_upper.size() == n)
    for (size_t i = 0; i < n; ++i) r[i] += point.z_upper[i];
  int worst = 0;
  for (size_t i = 1; i < n; ++i)
    if (std::abs(r[i]) > std::abs(r[static_cast<size_t>(worst)])) worst = static_cast<int>(i);
  return worst;
}

}  // namespace ocelot
