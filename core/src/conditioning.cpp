#include "ocelot/conditioning.hpp"

#include <Eigen/Dense>
#include <Eigen/Sparse>
#include <Eigen/SparseQR>
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <sstream>

#include "ocelot/error.hpp"

namespace ocelot {

namespace {

using SparseMatrix = Eigen::SparseMatrix<double>;

// Singular values below this fraction of the largest are reported as "at most":
// the QR's backward error is a modest multiple of eps ||J||.
constexpr double kResolution = 1e-13;

// Power iteration on J J^T through products with J and J^T.
double largestSingularValue(const SparseMatrix& J, const SparseMatrix& Jt, std::mt19937_64& rng) {
  std::normal_distribution<double> normal;
  Eigen::VectorXd v(J.rows());
  for (Eigen::Index i = 0; i < v.size(); ++i) v[i] = normal(rng);
  v.normalize();
  double sigma = 0.0;
  for (int it = 0; it < 1000; ++it) {
    const Eigen::VectorXd w = Jt * v;
    const double next = w.norm();
    if (next == 0.0) return 0.0;
    v = J * w;
    v.normalize();
    if (it > 10 && std::abs(next - sigma) <= 1e-9 * next) return next;
    sigma = next;
  }
  return sigma;
}

NearDependency combination(const Eigen::VectorXd& u, double sigma, bool at_resolution,
                           const std::vector<int>& constraint_of_row) {
  NearDependency d;
  d.sigma = sigma;
  d.at_resolution = at_resolution;
  const double largest = u.cwiseAbs().maxCoeff();
  for (Eigen::Index r = 0; r < u.size(); ++r)
    if (std::abs(u[r]) >= 0.05 * largest) d.rows.push_back({constraint_of_row[r], u[r]});
  std::sort(d.rows.begin(), d.rows.end(), [](const WeightedRow& a, const WeightedRow& b) {
    return std::abs(a.weight) > std::abs(b.weight);
  });
  return d;
}

}  // namespace

ConditioningReport equalityConditioning(SparseNlp& nlp, const std::vector<double>& x,
                                        const ConditioningOptions& options) {
  const NlpStructure& st = nlp.structure();
  const int n = st.num_variables, m = st.num_constraints;
  if (static_cast<int>(x.size()) != n)
    throw Error("equalityConditioning: the point has " + std::to_string(x.size()) +
                " entries, the NLP " + std::to_string(n) + " variables");
  std::vector<double> xl(n), xu(n), gl(m), gu(m), values(st.jac_rows.size());
  nlp.bounds(xl.data(), xu.data(), gl.data(), gu.data());
  if (!nlp.jacobian(x.data(), values.data()))
    throw Error("equalityConditioning: the Jacobian could not be evaluated: " + nlp.lastError());

  ConditioningReport report;
  std::vector<int> column(n, -1), row(m, -1), constraint_of_row;
  for (int i = 0; i < n; ++i)
    if (xl[i] < xu[i]) column[i] = report.free_variables++;
  for (int j = 0; j < m; ++j)
    if (gl[j] == gu[j] && std::isfinite(gl[j])) {
      row[j] = report.equality_rows++;
      constraint_of_row.push_back(j);
    }
  if (report.equality_rows == 0) return report;

  std::vector<Eigen::Triplet<double>> entries;
  for (size_t e = 0; e < values.size(); ++e) {
    const int r = row[st.jac_rows[e]], c = column[st.jac_cols[e]];
    if (r >= 0 && c >= 0 && values[e] != 0.0) entries.emplace_back(r, c, values[e]);
  }
  const int m_eq = report.equality_rows, n_free = report.free_variables;
  SparseMatrix J(m_eq, n_free);
  J.setFromTriplets(entries.begin(), entries.end());
  const SparseMatrix Jt = J.transpose();

  std::mt19937_64 rng(options.seed);
  report.sigma_max = largestSingularValue(J, Jt, rng);
  if (report.sigma_max == 0.0) {  // every equality row is constant in the free variables
    for (int r = 0; r < std::min(m_eq, options.count); ++r)
      report.weakest.push_back({0.0, false, {{constraint_of_row[r], 1.0}}});
    return report;
  }

  // Inverse subspace iteration with (J J^T + delta^2 I)^-1 from the sparse QR of
  // [J^T; delta I] = Q R P^T: R^T R = P^T (J J^T + delta^2 I) P without forming J J^T,
  // so the backward error stays eps ||J||. delta keeps R regular for dependent rows.
  const double delta = kResolution * report.sigma_max;
  std::vector<Eigen::Triplet<double>> augmented;
  augmented.reserve(entries.size() + static_cast<size_t>(m_eq));
  for (const auto& e : entries) augmented.emplace_back(e.col(), e.row(), e.value());
  for (int r = 0; r < m_eq; ++r) augmented.emplace_back(n_free + r, r, delta);
  SparseMatrix Aug(n_free + m_eq, m_eq);
  Aug.setFromTriplets(augmented.begin(), augmented.end());
  Aug.makeCompressed();
  Eigen::SparseQR<SparseMatrix, Eigen::COLAMDOrdering<int>> qr;
  qr.setPivotThreshold(0.0);
  qr.compute(Aug);
  if (qr.info() != Eigen::Success || qr.rank() < m_eq)
    throw Error("equalityConditioning: the sparse QR of the equality Jacobian failed");
  const SparseMatrix R = SparseMatrix(qr.matrixR()).topLeftCorner(m_eq, m_eq);
  const SparseMatrix Rt = R.transpose();
  const auto P = qr.colsPermutation();
  auto applyInverse = [&](const Eigen::MatrixXd& X) {
    Eigen::MatrixXd Y = P.transpose() * X;
    Rt.triangularView<Eigen::Lower>().solveInPlace(Y);
    R.triangularView<Eigen::Upper>().solveInPlace(Y);
    return Eigen::MatrixXd(P * Y);
  };

  const int want = std::min(options.count, m_eq);
  const int block = std::min(want + 4, m_eq);
  std::normal_distribution<double> normal;
  Eigen::MatrixXd X(m_eq, block);
  for (Eigen::Index i = 0; i < X.size(); ++i) X.data()[i] = normal(rng);
  Eigen::VectorXd sigma = Eigen::VectorXd::Constant(block, std::numeric_limits<double>::max());
  for (int it = 0; it < options.max_iterations; ++it) {
    const Eigen::MatrixXd Q =
        Eigen::HouseholderQR<Eigen::MatrixXd>(applyInverse(X)).householderQ() *
        Eigen::MatrixXd::Identity(m_eq, block);
    // Ritz values from the SVD of J^T Q, not from Q^T J J^T Q (no squaring).
    const Eigen::MatrixXd W = Jt * Q;
    const Eigen::BDCSVD<Eigen::MatrixXd> svd(W, Eigen::ComputeThinV);
    const Eigen::Index p = svd.singularValues().size();
    // Ascending order: the SVD sorts its values descending.
    Eigen::VectorXd next(p);
    Eigen::MatrixXd V(block, p);
    for (Eigen::Index i = 0; i < p; ++i) {
      next[i] = svd.singularValues()[p - 1 - i];
      V.col(i) = svd.matrixV().col(p - 1 - i);
    }
    X = Q * V;
    bool converged = true;
    for (int i = 0; i < want; ++i)
      converged = converged && std::abs(next[i] - sigma[i]) <= 1e-6 * next[i] + delta;
    sigma = next;  // the first pass never converges: sigma starts at the largest double
    if (converged) break;
  }
  for (int i = 0; i < want; ++i) {
    const bool unresolved = sigma[i] <= 10.0 * delta;
    report.weakest.push_back(
        combination(X.col(i), unresolved ? 10.0 * delta : sigma[i], unresolved, constraint_of_row));
  }
  return report;
}

std::string ConditioningReport::summary(const SparseNlp& nlp, int rows_shown) const {
  std::ostringstream out;
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3g", sigma_max);
  out << "equality Jacobian: " << equality_rows << " rows over " << free_variables
      << " free variables, largest singular value " << buf << "\n";
  if (weakest.empty()) return out.str();
  out << "weakest row combinations (singular value, its ratio to the largest; rows by weight):\n";
  for (size_t i = 0; i < weakest.size(); ++i) {
    const NearDependency& d = weakest[i];
    std::snprintf(buf, sizeof buf, "%s%.3g (%s%.2g)", d.at_resolution ? "<= " : "", d.sigma,
                  d.at_resolution ? "<= " : "", sigma_max > 0 ? d.sigma / sigma_max : 0.0);
    out << "  " << i + 1 << ". " << buf << "\n";
    const int shown = std::min<int>(rows_shown, static_cast<int>(d.rows.size()));
    for (int r = 0; r < shown; ++r) {
      std::snprintf(buf, sizeof buf, "%+.3f", d.rows[r].weight);
      out << "       " << buf << "  " << nlp.constraintName(d.rows[r].constraint) << "\n";
    }
    if (shown < static_cast<int>(d.rows.size()))
      out << "       (" << d.rows.size() - shown << " more rows of smaller weight)\n";
  }
  return out.str();
}

}  // namespace ocelot
