// Near-dependent equality constraints of a sparse NLP at a point.
//
// Nearly dependent equality rows make an interior-point solver's multipliers
// huge and its Hessian regularization large (the first walking horizon is the
// worked example in docs/walking.md). equalityConditioning() finds the
// weakest combinations of the equality rows' Jacobian J, over the variables
// that bounds do not fix, as the smallest singular values of J and their left
// singular vectors, and names the rows that take part.
//
// It works on the sparse matrices only: a sparse QR of [J^T; delta I] (delta =
// 1e-13 sigma_max) for inverse subspace iteration, an SVD of J^T times the
// subspace for the values, and power iteration for the largest. Values below
// 1e-12 sigma_max are reported as "at most" that.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "ocelot/nlp.hpp"

namespace ocelot {

struct WeightedRow {
  int constraint = 0;   // index into the NLP's constraints
  double weight = 0.0;  // entry of the unit left singular vector
};

struct NearDependency {
  double sigma = 0.0;             // singular value of J
  bool at_resolution = false;     // below what squaring J resolves: sigma is an upper bound
  std::vector<WeightedRow> rows;  // largest |weight| first, those >= 5% of the largest
};

struct ConditioningReport {
  int equality_rows = 0;
  int free_variables = 0;
  double sigma_max = 0.0;               // power iteration: a scale for the ratios, to about 0.1%
  std::vector<NearDependency> weakest;  // smallest sigma first
  // A table naming the rows (nlp.constraintName), at most rows_shown per combination.
  std::string summary(const SparseNlp& nlp, int rows_shown = 8) const;
};

struct ConditioningOptions {
  int count = 5;             // how many of the smallest singular values
  uint64_t seed = 42;        // start vectors of the iterations
  int max_iterations = 200;  // subspace iterations
};

// Throws ocelot::Error when the NLP cannot evaluate its Jacobian at x.
ConditioningReport equalityConditioning(SparseNlp& nlp, const std::vector<double>& x,
                                        const ConditioningOptions& options = {});

}  // namespace ocelot
