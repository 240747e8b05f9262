#pragma once
// Building blocks of the hand-differentiated walking functions.
//
// A BlockFunction fills a dense local Jacobian (outputs x local inputs) and a
// dense symmetric weighted Hessian (local inputs x local inputs) from blocks of
// the robot library's derivatives (chain rule written once per function), and
// gathers the entries of the sparsity pattern it declared up front. Dense
// buffers live in the FunctionData, so nothing allocates after createData().
#include <Eigen/Core>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/function.hpp"
#include "ocelot/robot/model.hpp"

namespace ocelot::walking {

// Dense local derivatives of one BlockFunction (the base of every function's data).
struct BlockData : FunctionData {
  BlockData(int outputs, int inputs) : J(outputs, inputs), H(inputs, inputs) {
    J.setZero();
    H.setZero();
  }
  Eigen::MatrixXd J;  // d out / d z
  Eigen::MatrixXd H;  // sum_i w_i d^2 out_i / dz^2 (only the declared entries are read)
};

class BlockFunction : public KnotFunction {
 public:
  BlockFunction(std::string name, std::vector<FunctionInput> inputs,
                std::vector<std::string> output_names);

  std::string name() const override { return name_; }
  std::vector<FunctionInput> inputs() const override { return inputs_; }
  int outputSize() const override { return static_cast<int>(output_names_.size()); }
  std::string outputName(int row) const override { return output_names_[row]; }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }

  void jacobian(const double* z, const KnotContext& ctx, FunctionData* data,
                double* values) const final;
  void hessian(const double* z, const KnotContext& ctx, FunctionData* data, const double* weights,
               double* values) const final;

 protected:
  // Fill data.J (at least the declared entries).
  virtual void fillJacobian(const double* z, const KnotContext& ctx, BlockData& data) const = 0;
  // Fill data.H with sum_i w_i d^2 out_i / dz^2 (at least the declared lower entries).
  virtual void fillHessian(const double* z, const KnotContext& ctx, const double* w,
                           BlockData& data) const = 0;

  // Pattern construction (constructor only): entries are deduplicated and sorted.
  void addJacobian(int row, const std::vector<int>& cols);
  void addJacobian(int row, int col) { addJacobian(row, std::vector<int>{col}); }
  // Every pair (r >= c) of a set of local inputs.
  void addHessianLower(const std::vector<int>& set);
  // Every pair of two disjoint sets (stored in the lower triangle).
  void addHessianCross(const std::vector<int>& a, const std::vector<int>& b);
  void finalizePattern();

 private:
  std::string name_;
  std::vector<FunctionInput> inputs_;
  std::vector<std::string> output_names_;
  Sparsity jac_, hes_;
};

// Local column indices begin, begin + 1, ..., begin + n - 1.
std::vector<int> range(int begin, int n);
// `cols` (robot input indices) that fall in [lo, hi), shifted by offset - lo.
std::vector<int> mapColumns(const std::vector<int>& cols, int lo, int hi, int offset);
// "<prefix>x", "<prefix>y", "<prefix>z".
std::vector<std::string> xyzNames(const std::string& prefix);

// The robot evaluation of one function at one knot: the configuration (and
// velocity) it was last computed at, so that evaluate, jacobian and hessian at
// the same point run the kinematics once.
class RobotStages {
 public:
  enum Stage { Kinematics = 1, Centroidal = 2, Momentum = 3 };
  RobotStages(std::shared_ptr<const robot::Model> model, Stage stage);

  Eigen::VectorXd q;   // fill, then update()
  Eigen::VectorXd nu;  // used by the Momentum stage
  void update();

  const robot::Model& model() const { return *model_; }
  robot::Data& data() { return data_; }

 private:
  std::shared_ptr<const robot::Model> model_;
  Stage stage_;
  robot::Data data_;
  Eigen::VectorXd q_done_, nu_done_;
  bool done_ = false;
};

}  // namespace ocelot::walking
