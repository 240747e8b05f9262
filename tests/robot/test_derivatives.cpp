// Every function's Jacobian and weighted Hessian against central finite differences (in R^4
// for the quaternion, and on the manifold through rho * exp(delta/2)), plus the structural
// sparsity. One generic fixture runs every function of a registry built from the model, on
// several models (including re-rooted bases) so no function can be silently skipped.
#include <memory>

#include "test_support.hpp"

namespace ocelot::robot::test {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

/// One function of the library with inputs x = q or x = [q; nu].
struct Function {
  std::string name;
  bool uses_nu = false;
  std::function<VectorXd(Data&, const VectorXd&)> value;
  std::function<MatrixXd(Data&, const VectorXd&)> jacobian;
  std::function<MatrixXd(Data&, const VectorXd&, const VectorXd&)> hessian;
  Dependencies deps;
};

struct ModelCase {
  std::string name;
  std::function<ModelOptions()> options;
  std::vector<std::string> frames;                            // world functions
  std::vector<std::pair<std::string, std::string>> relative;  // (a, b) pairs
};

/// Runs the stages needed for x.
void evaluate(const Model& m, Data& d, const VectorXd& x, bool uses_nu) {
  computeKinematics(m, d, x.head(m.nq()));
  computeCentroidal(m, d);
  if (uses_nu) computeMomentum(m, d, x.tail(m.nv()));
}

std::vector<Function> registry(const std::shared_ptr<const Model>& model, const ModelCase& c) {
  const Model& m = *model;
  const int nq = m.nq();
  std::vector<Function> fs;
  auto add = [&](std::string name, bool uses_nu, int rows, int cols, Dependencies deps, auto value,
                 auto jac, auto hess) {
    Function f;
    f.name = std::move(name);
    f.uses_nu = uses_nu;
    f.deps = std::move(deps);
    f.value = [=, &m](Data& d, const VectorXd& x) {
      evaluate(m, d, x, uses_nu);
      return VectorXd(value(d));
    };
    f.jacobian = [=, &m](Data& d, const VectorXd& x) {
      evaluate(m, d, x, uses_nu);
      MatrixXd J = MatrixXd::Constant(rows, cols, 1e300);  // garbage: must be overwritten
      jac(d, J);
      return J;
    };
    f.hessian = [=, &m](Data& d, const VectorXd& x, const VectorXd& lambda) {
      evaluate(m, d, x, uses_nu);
      MatrixXd H = MatrixXd::Constant(cols, cols, 1e300);
      hess(d, lambda, H);
      return H;
    };
    fs.push_back(std::move(f));
  };
  const Vector3d point(0.03, -0.02, 0.05);
  for (const auto& name : c.frames) {
    const FrameIndex f = m.frameIndex(name);
    add(
        "framePosition(" + name + ")", false, 3, nq, framePositionDependencies(m, f),
        [&m, f, point](const Data& d) { return framePosition(m, d, f, point); },
        [&m, f, point](const Data& d, MatrixXd& J) { framePositionJacobian(m, d, f, point, J); },
        [&m, f, point](const Data& d, const VectorXd& l, MatrixXd& H) {
          framePositionHessian(m, d, f, point, l, H);
        });
    add(
        "frameRotation(" + name + ")", false, 9, nq, frameRotationDependencies(m, f),
        [&m, f](const Data& d) { return VectorXd(frameRotation(m, d, f).reshaped()); },
        [&m, f](const Data& d, MatrixXd& J) { frameRotationJacobian(m, d, f, J); },
        [&m, f](const Data& d, const VectorXd& l, MatrixXd& H) {
          frameRotationHessian(m, d, f, l, H);
        });
  }
  for (const auto& [na, nb] : c.relative) {
    const FrameIndex a = m.frameIndex(na), b = m.frameIndex(nb);
    add(
        "relativePosition(" + na + " in " + nb + ")", false, 3, nq,
        relativePositionDependencies(m, a, b),
        [&m, a, b, point](const Data& d) { return relativePosition(m, d, a, point, b); },
        [&m, a, b, point](const Data& d, MatrixXd& J) {
          relativePositionJacobian(m, d, a, point, b, J);
        },
        [&m, a, b, point](const Data& d, const VectorXd& l, MatrixXd& H) {
          relativePositionHessian(m, d, a, point, b, l, H);
        });
    add(
        "relativeRotation(" + na + " in " + nb + ")", false, 9, nq,
        relativeRotationDependencies(m, a, b),
        [&m, a, b](const Data& d) { return VectorXd(relativeRotation(m, d, a, b).reshaped()); },
        [&m, a, b](const Data& d, MatrixXd& J) { relativeRotationJacobian(m, d, a, b, J); },
        [&m, a, b](const Data& d, const VectorXd& l, MatrixXd& H) {
          relativeRotationHessian(m, d, a, b, l, H);
        });
  }
  add(
      "centerOfMass", false, 3, nq, centerOfMassDependencies(m),
      [&m](const Data& d) { return centerOfMass(m, d); },
      [&m](const Data& d, MatrixXd& J) { centerOfMassJacobian(m, d, J); },
      [&m](const Data& d, const VectorXd& l, MatrixXd& H) { centerOfMassHessian(m, d, l, H); });
  add(
      "centroidalMomentum", true, 6, nq + m.nv(), centroidalMomentumDependencies(m),
      [&m](const Data& d) {
        VectorXd h(6);
        centroidalMomentum(m, d, h);
        return h;
      },
      [&m](const Data& d, MatrixXd& J) { centroidalMomentumJacobian(m, d, J); },
      [&m](const Data& d, const VectorXd& l, MatrixXd& H) {
        centroidalMomentumHessian(m, d, l, H);
      });
  return fs;
}

std::vector<ModelCase> modelCases() {
  std::vector<ModelCase> cases;
  const std::vector<std::string> branchy_frames = {"sole",   "arm_tip", "arm_wheel", "sensor",
                                                   "slider", "trunk",   "leg_c"};
  const std::vector<std::pair<std::string, std::string>> branchy_pairs = {
      {"sole", "arm_tip"}, {"arm_tip", "sole"}, {"arm_wheel", "arm_tip"},
      {"trunk", "sole"},   {"sole", "leg_a"},   {"slider", "arm_c"}};
  cases.push_back({"branchy_base_trunk", [] { return branchyOptions("trunk"); }, branchy_frames,
                   branchy_pairs});
  cases.push_back(
      {"branchy_base_sole", [] { return branchyOptions("sole"); }, branchy_frames, branchy_pairs});
  cases.push_back({"branchy_base_arm_b", [] { return branchyOptions("arm_b"); }, branchy_frames,
                   branchy_pairs});
  cases.push_back({"icub",
                   icubOptions,
                   {"l_sole", "r_sole", "neck_2", "l_hand", "root_link", "chest"},
                   {{"l_sole", "r_sole"}, {"r_sole", "l_sole"}, {"l_hand", "l_sole"}}});
  return cases;
}

class Derivatives : public ::testing::TestWithParam<ModelCase> {
 protected:
  void SetUp() override {
    const ModelCase& c = GetParam();
    const ModelOptions o = c.options();
    if (!fileExists(o.urdf_path)) GTEST_SKIP() << "model file not found: " << o.urdf_path;
    model_ = loadModel(o);
    data_ = std::make_unique<Data>(*model_);
    functions_ = registry(model_, c);
  }
  /// x = [q; nu] with random entries; rho has the given norm.
  VectorXd randomInput(SeededRng& rng, double rho_norm) {
    VectorXd x(model_->nq() + model_->nv());
    x.head(model_->nq()) = rng.configuration(*model_, rho_norm);
    x.tail(model_->nv()) = rng.uniformVector(model_->nv(), -1.0, 1.0);
    return x;
  }
  VectorXd inputsOf(const Function& f, const VectorXd& x) const {
    return f.uses_nu ? x : VectorXd(x.head(model_->nq()));
  }
  /// Runs check(function, inputs, description, rng) for every function at 3 seeded random
  /// inputs with |rho| = 1 and 3 with |rho| = 1.3 (derivatives are in R^4).
  template <class Check>
  void forEachTrial(Check&& check) {
    SeededRng rng;
    for (double rho_norm : {1.0, 1.3}) {
      for (int trial = 0; trial < 3; ++trial) {
        const VectorXd xall = randomInput(rng, rho_norm);
        for (const Function& f : functions_) {
          const std::string where = f.name + " |rho|=" + std::to_string(rho_norm) + " trial " +
                                    std::to_string(trial) + " seed " + std::to_string(rng.seed());
          check(f, inputsOf(f, xall), where, rng);
        }
      }
    }
  }

  std::shared_ptr<const Model> model_;
  std::unique_ptr<Data> data_;
  std::vector<Function> functions_;
};

TEST_P(Derivatives, JacobianMatchesCentralDifferences) {
  const double h = 1e-5;
  forEachTrial([&](const Function& f, const VectorXd& x, const std::string& where, SeededRng&) {
    const MatrixXd J = f.jacobian(*data_, x);
    const MatrixXd Jfd =
        centralDifference([&](const VectorXd& y) { return f.value(*data_, y); }, x, h);
    const double tol =
        fdTolerance(h, f.value(*data_, x).cwiseAbs().maxCoeff() + J.cwiseAbs().maxCoeff());
    EXPECT_LT((J - Jfd).cwiseAbs().maxCoeff(), tol) << where << "\nanalytic\n"
                                                    << J << "\nfinite differences\n"
                                                    << Jfd;
  });
}

TEST_P(Derivatives, WeightedHessianMatchesCentralDifferencesOfJacobian) {
  const double h = 1e-5;
  forEachTrial([&](const Function& f, const VectorXd& x, const std::string& where, SeededRng& rng) {
    const MatrixXd J = f.jacobian(*data_, x);
    const VectorXd lambda = rng.uniformVector(static_cast<int>(J.rows()), -1.0, 1.0);
    const MatrixXd H = f.hessian(*data_, x, lambda);
    const MatrixXd Hfd = centralDifference(
        [&](const VectorXd& y) { return VectorXd(f.jacobian(*data_, y).transpose() * lambda); }, x,
        h);
    const double tol = fdTolerance(h, J.cwiseAbs().maxCoeff() + H.cwiseAbs().maxCoeff());
    EXPECT_LT((H - Hfd).cwiseAbs().maxCoeff(), tol) << where << "\nanalytic\n"
                                                    << H << "\nfinite differences\n"
                                                    << Hfd;
    EXPECT_EQ((H - H.transpose()).cwiseAbs().maxCoeff(), 0.0) << where << ": not symmetric";
  });
}

TEST_P(Derivatives, QuaternionJacobianMatchesManifoldPerturbation) {
  SeededRng rng;
  const double h = 1e-5;
  for (int trial = 0; trial < 3; ++trial) {
    const VectorXd xall = randomInput(rng, 1.0);
    for (const Function& f : functions_) {
      const VectorXd x = inputsOf(f, xall);
      const Eigen::Vector4d rho = x.segment<4>(3);
      auto perturbed = [&](const VectorXd& delta) {
        VectorXd y = x;
        y.segment<4>(3) = quatRightExp(rho, delta);
        return f.value(*data_, y);
      };
      const MatrixXd fd = centralDifference(perturbed, Eigen::Vector3d::Zero(), h);
      const MatrixXd J = f.jacobian(*data_, x);
      const MatrixXd analytic = J.middleCols<4>(3) * quatRightExpJacobian(rho);
      EXPECT_LT((analytic - fd).cwiseAbs().maxCoeff(), fdTolerance(h, J.cwiseAbs().maxCoeff()))
          << f.name << " trial " << trial << " seed " << rng.seed();
    }
  }
}

TEST_P(Derivatives, NonzerosLieInsideDeclaredPattern) {
  SeededRng rng;
  const VectorXd xall = randomInput(rng, 1.1);
  for (const Function& f : functions_) {
    const VectorXd x = inputsOf(f, xall);
    const MatrixXd J = f.jacobian(*data_, x);
    const MatrixXd H = f.hessian(*data_, x, rng.uniformVector(static_cast<int>(J.rows()), -1, 1));
    std::vector<bool> in_jac(x.size(), false), in_hess(x.size(), false);
    for (int c : f.deps.jacobian) in_jac.at(c) = true;
    for (int c : f.deps.hessian) {
      in_hess.at(c) = true;
      EXPECT_TRUE(in_jac[c]) << f.name << ": hessian dependency " << c << " not in jacobian";
    }
    for (int c = 0; c < x.size(); ++c) {
      if (!in_jac[c]) {
        EXPECT_EQ(J.col(c).cwiseAbs().maxCoeff(), 0.0) << f.name << " column " << c;
      }
      for (int r = 0; r < x.size(); ++r) {
        if (!in_hess[c] || !in_hess[r]) {
          EXPECT_EQ(H(r, c), 0.0) << f.name << " entry " << r << "," << c;
        }
      }
    }
    // The declared pattern of a geometric function is tight: every dependency is exercised.
    // (Not so for mass properties: a joint may move only a body symmetric about its axis.)
    if (f.name.rfind("frame", 0) == 0 || f.name.rfind("relative", 0) == 0) {
      for (int c : f.deps.jacobian)
        EXPECT_GT(J.col(c).cwiseAbs().maxCoeff(), 0.0)
            << f.name << ": declared column " << c << " is zero";
    }
  }
}

INSTANTIATE_TEST_SUITE_P(Models, Derivatives, ::testing::ValuesIn(modelCases()),
                         [](const auto& info) { return info.param.name; });

}  // namespace
}  // namespace ocelot::robot::test
