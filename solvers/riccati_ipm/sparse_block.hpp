#pragma once
// A dense block's nonzeros in compressed-column form, found anew at each
// factorisation (exact zeros), and the products the Riccati recursion needs.
// Robot dynamics give very sparse stage maps (lynx: 206 of 7,569 entries of
// d y_{k+1} / d y_k), so P A and A' (P A) cost O(nnz n) instead of O(n^3);
// a block denser than kDenseFraction falls back to dense BLAS-3 products.
// Storage is sized once; nothing allocates after construction.
#include <Eigen/Core>
#include <vector>

namespace ocelot::riccati {

class SparseBlock {
 public:
  static constexpr double kDenseFraction = 0.25;

  void reserve(int rows, int cols) {
    rows_ = rows;
    cols_ = cols;
    start_.assign(static_cast<size_t>(cols) + 1, 0);
    index_.assign(static_cast<size_t>(rows) * cols, 0);
    value_.assign(static_cast<size_t>(rows) * cols, 0.0);
  }

  // The nonzeros of `m` (rows x cols as reserved).
  template <class Derived>
  void compress(const Eigen::MatrixBase<Derived>& m) {
    int nnz = 0;
    for (int j = 0; j < cols_; ++j) {
      start_[j] = nnz;
      for (int i = 0; i < rows_; ++i) {
        const double v = m(i, j);
        if (v != 0.0) {
          index_[nnz] = i;
          value_[nnz] = v;
          ++nnz;
        }
      }
    }
    start_[cols_] = nnz;
    dense_ = nnz > kDenseFraction * rows_ * cols_;
  }

  // The strict lower (or upper) triangle's nonzeros of square `m`.
  template <class Derived>
  void compressTriangle(const Eigen::MatrixBase<Derived>& m, bool lower) {
    int nnz = 0;
    for (int j = 0; j < cols_; ++j) {
      start_[j] = nnz;
      const int i0 = lower ? j + 1 : 0, i1 = lower ? rows_ : j;
      for (int i = i0; i < i1; ++i) {
        const double v = m(i, j);
        if (v != 0.0) {
          index_[nnz] = i;
          value_[nnz] = v;
          ++nnz;
        }
      }
    }
    start_[cols_] = nnz;
    dense_ = nnz > kDenseFraction * rows_ * cols_;
  }

  bool dense() const { return dense_; }
  // Column j's nonzeros: rows index(e), values value(e) for e in [begin(j), end(j)).
  int begin(int j) const { return start_[j]; }
  int end(int j) const { return start_[j + 1]; }
  int index(int e) const { return index_[e]; }
  double value(int e) const { return value_[e]; }
  int nonzeros() const { return start_[cols_]; }

  // out (r x cols) = X (r x rows) * S, or out += when `add`.
  template <class X, class Out>
  void leftMultiply(const X& x, Out&& out, bool add) const {
    if (!add) out.setZero();
    for (int j = 0; j < cols_; ++j)
      for (int e = start_[j]; e < start_[j + 1]; ++e) out.col(j) += value_[e] * x.col(index_[e]);
  }
  // out (cols x c) = S' * X (rows x c), or out += when `add`. `xt` and `tmp`
  // are work of at least c x rows and c x cols: (S' X)' = X' S is built from
  // contiguous columns of X', then added transposed.
  template <class X, class Out>
  void transposeMultiply(const X& x, Out&& out, bool add, Eigen::MatrixXd& xt,
                         Eigen::MatrixXd& tmp) const {
    const Eigen::Index c = x.cols();
    auto xT = xt.topLeftCorner(c, rows_);
    auto t = tmp.topLeftCorner(c, cols_);
    xT = x.transpose();
    leftMultiply(xT, t, false);
    if (add)
      out += t.transpose();
    else
      out = t.transpose();
  }
  // y += S x (vectors).
  template <class V, class Y>
  void multiplyAdd(const V& x, Y&& y) const {
    for (int j = 0; j < cols_; ++j) {
      const double xj = x(j);
      if (xj == 0.0) continue;
      for (int e = start_[j]; e < start_[j + 1]; ++e) y(index_[e]) += value_[e] * xj;
    }
  }
  // y += S' x (vectors).
  template <class V, class Y>
  void transposeMultiplyAdd(const V& x, Y&& y) const {
    for (int j = 0; j < cols_; ++j) {
      double s = 0.0;
      for (int e = start_[j]; e < start_[j + 1]; ++e) s += value_[e] * x(index_[e]);
      y(j) += s;
    }
  }

 private:
  int rows_ = 0, cols_ = 0;
  bool dense_ = true;
  std::vector<int> start_, index_;
  std::vector<double> value_;
};

}  // namespace ocelot::riccati
