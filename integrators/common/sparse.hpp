#pragma once
// Fixed-pattern sparse kernels shared by the integrator plugins.
//
// Patterns are Eigen row-major sparse matrices whose stored values are
// meaningless (structural entries only); numerical values live in plain arrays
// in the IntegratorData, in the pattern's storage order. Patterns are built once
// in setup() (allocating); the numerical kernels below never allocate.
#include <Eigen/SparseCore>
#include <vector>

#include "ocelot/function.hpp"

namespace ocelot::integrators {

using SparsePattern = Eigen::SparseMatrix<double, Eigen::RowMajor, int>;
using Entry = Eigen::Triplet<double, int>;

// Pattern with the given structural entries (duplicates merged).
SparsePattern patternFromEntries(int rows, int cols, const std::vector<Entry>& entries);
// Structural product and union (no cancellation: every value is treated as nonzero).
SparsePattern structuralProduct(const SparsePattern& a, const SparsePattern& b);
SparsePattern structuralUnion(const SparsePattern& a, const SparsePattern& b);
// Entries with row >= col.
SparsePattern lowerTriangle(const SparsePattern& a);
// Transpose pattern and, for each of its entries, the storage index of the same
// entry in `a`.
SparsePattern transposeWithSource(const SparsePattern& a, std::vector<int>& source);

// Storage index of (row, col) in `p`, or -1.
int findEntry(const SparsePattern& p, int row, int col);
// Storage index in `to` of every entry of `from`, whose columns are shifted by
// `col_offset` (every shifted entry must exist in `to`).
std::vector<int> entryPositions(const SparsePattern& from, const SparsePattern& to,
                                int col_offset = 0);
// Coordinate pattern in storage (row-major) order.
Sparsity toSparsity(const SparsePattern& p);

// c = a * b on fixed patterns (c must contain the structural product).
// `acc` is a dense accumulator of size c.cols() that is zero on entry and on exit.
void multiplyFixed(const SparsePattern& a, const double* av, const SparsePattern& b,
                   const double* bv, const SparsePattern& c, double* cv, double* acc);

}  // namespace ocelot::integrators
