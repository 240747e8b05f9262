#include "sparse.hpp"

#include <algorithm>

namespace ocelot::integrators {

namespace {
// Every stored value set to one, so that products have no cancellation.
SparsePattern ones(const SparsePattern& p) {
  SparsePattern r = p;
  std::fill(r.valuePtr(), r.valuePtr() + r.nonZeros(), 1.0);
  return r;
}
}  // namespace

SparsePattern patternFromEntries(int rows, int cols, const std::vector<Entry>& entries) {
  std::vector<Entry> unit;
  unit.reserve(entries.size());
  for (const Entry& e : entries) unit.emplace_back(e.row(), e.col(), 1.0);
  SparsePattern p(rows, cols);
  p.setFromTriplets(unit.begin(), unit.end());
  p.makeCompressed();
  return ones(p);
}

SparsePattern structuralProduct(const SparsePattern& a, const SparsePattern& b) {
  SparsePattern p = ones(a) * ones(b);
  std::vector<Entry> entries;
  entries.reserve(p.nonZeros());
  for (int r = 0; r < p.outerSize(); ++r)
    for (SparsePattern::InnerIterator it(p, r); it; ++it) entries.emplace_back(r, it.col(), 1.0);
  return patternFromEntries(static_cast<int>(p.rows()), static_cast<int>(p.cols()), entries);
}

SparsePattern structuralUnion(const SparsePattern& a, const SparsePattern& b) {
  std::vector<Entry> entries;
  entries.reserve(a.nonZeros() + b.nonZeros());
  for (const SparsePattern* m : {&a, &b})
    for (int r = 0; r < m->outerSize(); ++r)
      for (SparsePattern::InnerIterator it(*m, r); it; ++it) entries.emplace_back(r, it.col(), 1.0);
  return patternFromEntries(static_cast<int>(a.rows()), static_cast<int>(a.cols()), entries);
}

SparsePattern lowerTriangle(const SparsePattern& a) {
  std::vector<Entry> entries;
  for (int r = 0; r < a.outerSize(); ++r)
    for (SparsePattern::InnerIterator it(a, r); it; ++it)
      if (it.col() <= r) entries.emplace_back(r, it.col(), 1.0);
  return patternFromEntries(static_cast<int>(a.rows()), static_cast<int>(a.cols()), entries);
}

SparsePattern transposeWithSource(const SparsePattern& a, std::vector<int>& source) {
  std::vector<Entry> entries;
  entries.reserve(a.nonZeros());
  for (int r = 0; r < a.outerSize(); ++r)
    for (SparsePattern::InnerIterator it(a, r); it; ++it) entries.emplace_back(it.col(), r, 1.0);
  SparsePattern t =
      patternFromEntries(static_cast<int>(a.cols()), static_cast<int>(a.rows()), entries);
  source.assign(t.nonZeros(), -1);
  for (int r = 0; r < t.outerSize(); ++r)
    for (int k = t.outerIndexPtr()[r]; k < t.outerIndexPtr()[r + 1]; ++k)
      source[k] = findEntry(a, t.innerIndexPtr()[k], r);
  return t;
}

int findEntry(const SparsePattern& p, int row, int col) {
  if (row < 0 || row >= p.outerSize()) return -1;
  const int* begin = p.innerIndexPtr() + p.outerIndexPtr()[row];
  const int* end = p.innerIndexPtr() + p.outerIndexPtr()[row + 1];
  const int* it = std::lower_bound(begin, end, col);
  return (it != end && *it == col) ? static_cast<int>(it - p.innerIndexPtr()) : -1;
}

std::vector<int> entryPositions(const SparsePattern& from, const SparsePattern& to,
                                int col_offset) {
  std::vector<int> pos(from.nonZeros(), -1);
  for (int r = 0; r < from.outerSize(); ++r)
    for (int k = from.outerIndexPtr()[r]; k < from.outerIndexPtr()[r + 1]; ++k)
      pos[k] = findEntry(to, r, from.innerIndexPtr()[k] + col_offset);
  return pos;
}

Sparsity toSparsity(const SparsePattern& p) {
  Sparsity s;
  s.rows.reserve(p.nonZeros());
  s.cols.reserve(p.nonZeros());
  for (int r = 0; r < p.outerSize(); ++r)
    for (SparsePattern::InnerIterator it(p, r); it; ++it) s.add(r, it.col());
  return s;
}

void multiplyFixed(const SparsePattern& a, const double* av, const SparsePattern& b,
                   const double* bv, const SparsePattern& c, double* cv, double* acc) {
  const int* ap = a.outerIndexPtr();
  const int* ai = a.innerIndexPtr();
  const int* bp = b.outerIndexPtr();
  const int* bi = b.innerIndexPtr();
  const int* cp = c.outerIndexPtr();
  const int* ci = c.innerIndexPtr();
  for (int r = 0; r < a.outerSize(); ++r) {
    for (int ka = ap[r]; ka < ap[r + 1]; ++ka) {
      const double x = av[ka];
      const int m = ai[ka];
      for (int kb = bp[m]; kb < bp[m + 1]; ++kb) acc[bi[kb]] += x * bv[kb];
    }
    for (int kc = cp[r]; kc < cp[r + 1]; ++kc) {
      cv[kc] = acc[ci[kc]];
      acc[ci[kc]] = 0.0;
    }
  }
}

}  // namespace ocelot::integrators
