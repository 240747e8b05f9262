// equalityConditioning: the smallest singular values of the equality rows'
// Jacobian over the free variables, and the rows that take part, on a linear NLP
// whose singular values are known in closed form.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <limits>
#include <set>

#include "ocelot/conditioning.hpp"
#include "ocelot/error.hpp"

namespace ocelot {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

// Linear constraints J x with named rows; a row is a list of (variable, coefficient).
class LinearNlp final : public SparseNlp {
 public:
  struct Row {
    std::string name;
    std::vector<std::pair<int, double>> terms;
    bool equality = true;
  };
  LinearNlp(int n, std::vector<Row> rows) : rows_(std::move(rows)) {
    s_.num_variables = n;
    s_.num_constraints = static_cast<int>(rows_.size());
    for (size_t j = 0; j < rows_.size(); ++j)
      for (const auto& [i, a] : rows_[j].terms) {
        s_.jac_rows.push_back(static_cast<int>(j));
        s_.jac_cols.push_back(i);
        coefficients_.push_back(a);
      }
    fixed.assign(n, false);
  }
  std::vector<bool> fixed;

  const NlpStructure& structure() const override { return s_; }
  void bounds(double* xl, double* xu, double* gl, double* gu) const override {
    for (int i = 0; i < s_.num_variables; ++i) {
      xl[i] = fixed[i] ? 0.0 : -kInf;
      xu[i] = fixed[i] ? 0.0 : kInf;
    }
    for (size_t j = 0; j < rows_.size(); ++j) {
      gl[j] = rows_[j].equality ? 1.0 : -1.0;
      gu[j] = 1.0;
    }
  }
  void initialGuess(double* x) const override { std::fill(x, x + s_.num_variables, 0.0); }
  bool hasExactHessian() const override { return true; }
  bool objective(const double*, double& f) override {
    f = 0.0;
    return true;
  }
  bool gradient(const double*, double* g) override {
    std::fill(g, g + s_.num_variables, 0.0);
    return true;
  }
  bool constraints(const double*, double*) override { return true; }
  bool jacobian(const double*, double* values) override {
    if (fail_jacobian) {
      error_ = "NaN in row 'b'";
      return false;
    }
    std::copy(coefficients_.begin(), coefficients_.end(), values);
    return true;
  }
  bool hessian(const double*, double, const double*, double*) override { return true; }
  std::string variableName(int i) const override { return "x" + std::to_string(i); }
  std::string constraintName(int j) const override { return rows_[j].name; }
  const std::string& lastError() const override { return error_; }
  bool fail_jacobian = false;

 private:
  NlpStructure s_;
  std::vector<Row> rows_;
  std::vector<double> coefficients_;
  std::string error_;
};

// A difference chain x_k - x_k+1 (k = 1..40, well conditioned), then
//   a: x50 + x51,  b: x50 + x51 + eps x52   (sigma_min = eps / sqrt(2) to O(eps^3))
//   fixed_only: x0                          (x0 fixed by its bounds: a zero row)
//   c: x0 + x55                             (only x55 is free)
//   dependent inequality: x50 + x51          (not an equality: ignored)
LinearNlp example(double eps, bool with_degenerate_rows) {
  std::vector<LinearNlp::Row> rows;
  for (int k = 1; k <= 40; ++k)
    rows.push_back({"chain " + std::to_string(k), {{k, 1.0}, {k + 1, -1.0}}});
  if (with_degenerate_rows) {
    rows.push_back({"a", {{50, 1.0}, {51, 1.0}}});
    rows.push_back({"b", {{50, 1.0}, {51, 1.0}, {52, eps}}});
    rows.push_back({"fixed_only", {{0, 1.0}}});
  }
  rows.push_back({"c", {{0, 1.0}, {55, 1.0}}});
  rows.push_back({"dependent inequality", {{50, 1.0}, {51, 1.0}}, false});
  LinearNlp nlp(60, rows);
  nlp.fixed[0] = true;
  return nlp;
}

TEST(Conditioning, FindsTheNearlyDependentRowsAndNamesThem) {
  const double eps = 1e-4;
  LinearNlp nlp = example(eps, true);
  const ConditioningReport r = equalityConditioning(nlp, std::vector<double>(60, 0.0));
  std::cout << r.summary(nlp);
  EXPECT_EQ(r.equality_rows, 44);
  EXPECT_EQ(r.free_variables, 59);
  // a and b's block of J J^T, [2 2; 2 2 + eps^2], has the largest eigenvalue, 4 + O(eps^2)
  // (power iteration: a scale, to 0.1%).
  EXPECT_NEAR(r.sigma_max, 2.0, 2e-3);
  ASSERT_GE(r.weakest.size(), 3u);
  // The row on the fixed variable only: exactly dependent (zero).
  EXPECT_TRUE(r.weakest[0].at_resolution);
  EXPECT_LT(r.weakest[0].sigma, 1e-6);
  ASSERT_EQ(r.weakest[0].rows.size(), 1u);
  EXPECT_EQ(nlp.constraintName(r.weakest[0].rows[0].constraint), "fixed_only");
  EXPECT_NEAR(std::abs(r.weakest[0].rows[0].weight), 1.0, 1e-9);
  // a and b, with opposite weights 1/sqrt(2).
  const NearDependency& ab = r.weakest[1];
  EXPECT_FALSE(ab.at_resolution);
  EXPECT_NEAR(ab.sigma, eps / std::sqrt(2.0), 1e-3 * eps);
  ASSERT_EQ(ab.rows.size(), 2u);
  EXPECT_NEAR(ab.rows[0].weight, -ab.rows[1].weight, 1e-6);
  EXPECT_NEAR(std::abs(ab.rows[0].weight), 1.0 / std::sqrt(2.0), 1e-6);
  std::set<std::string> names = {nlp.constraintName(ab.rows[0].constraint),
                                 nlp.constraintName(ab.rows[1].constraint)};
  EXPECT_EQ(names, (std::set<std::string>{"a", "b"}));
  // The third is the chain's smallest, 2 sin(pi / 82), far above.
  EXPECT_NEAR(r.weakest[2].sigma, 2.0 * std::sin(M_PI / 82.0), 1e-6);
  const std::string text = r.summary(nlp);
  EXPECT_NE(text.find("fixed_only"), std::string::npos) << text;
  EXPECT_NE(text.find("0.707  a\n"), std::string::npos) << text;
  EXPECT_EQ(text.find("dependent inequality"), std::string::npos) << text;
}

// Without squaring J: a combination at 3.5e-10 of the largest is resolved to 1e-6
// relative (J J^T would have lost it below ~1e-8).
TEST(Conditioning, ResolvesCombinationsFarBelowTheSquareRootOfEps) {
  for (double eps : {1e-9, 1e-11}) {
    LinearNlp nlp = example(eps, true);
    const ConditioningReport r = equalityConditioning(nlp, std::vector<double>(60, 0.0));
    ASSERT_GE(r.weakest.size(), 2u);
    EXPECT_FALSE(r.weakest[1].at_resolution) << eps;
    EXPECT_NEAR(r.weakest[1].sigma, eps / std::sqrt(2.0), 1e-6 * eps) << eps;
  }
}

TEST(Conditioning, WellPosedRowsReportTheirTrueSmallestSingularValue) {
  LinearNlp nlp = example(0.0, false);
  ConditioningOptions opt;
  opt.count = 2;
  const ConditioningReport r = equalityConditioning(nlp, std::vector<double>(60, 0.0), opt);
  ASSERT_EQ(r.weakest.size(), 2u);
  // The chain's two smallest, 2 sin(k pi / 82) (row c alone has 1).
  EXPECT_NEAR(r.weakest[0].sigma, 2.0 * std::sin(M_PI / 82.0), 1e-6);
  EXPECT_NEAR(r.weakest[1].sigma, 2.0 * std::sin(2.0 * M_PI / 82.0), 1e-6);
  for (const NearDependency& d : r.weakest) EXPECT_FALSE(d.at_resolution);
}

TEST(Conditioning, BadInputIsAClearError) {
  LinearNlp nlp = example(1e-3, true);
  try {
    equalityConditioning(nlp, std::vector<double>(3, 0.0));
    FAIL() << "a point of the wrong size was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("60 variables"), std::string::npos) << e.what();
  }
  nlp.fail_jacobian = true;
  try {
    equalityConditioning(nlp, std::vector<double>(60, 0.0));
    FAIL() << "a failed Jacobian was accepted";
  } catch (const Error& e) {
    EXPECT_NE(std::string(e.what()).find("NaN in row 'b'"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace ocelot
