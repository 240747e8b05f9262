#include "ocelot/function.hpp"

namespace ocelot {

Sparsity Sparsity::dense(int num_rows, int num_cols) {
  Sparsity s;
  for (int r = 0; r < num_rows; ++r)
    for (int c = 0; c < num_cols; ++c) s.add(r, c);
  return s;
}

Sparsity Sparsity::denseLowerTriangle(int n) {
  Sparsity s;
  for (int r = 0; r < n; ++r)
    for (int c = 0; c <= r; ++c) s.add(r, c);
  return s;
}

std::string KnotFunction::outputName(int row) const {
  return "row " + std::to_string(row);
}

int KnotFunction::inputSize() const {
  int n = 0;
  for (const auto& in : inputs()) n += in.size;
  return n;
}

}  // namespace ocelot
