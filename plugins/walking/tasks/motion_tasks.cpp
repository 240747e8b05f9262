// Tasks on the motion of the contact points and of the base: swing_height (paper
// Sec. III-F; AD per point) and base_angular_velocity (reference settings; by hand).
#include <memory>

#include "ocelot/error.hpp"
#include "ocelot/walking/variables.hpp"
#include "task_component.hpp"
#include "task_functions.hpp"
#include "tasks.hpp"

namespace ocelot::walking::tasks {
namespace {

// ---- swing_height -------------------------------------------------------------------

// sum_i 1/2 ((height(p_i) - h*) |[e1 e2]^T u_p,i|)^2, height = e3^T p (the paper's) or
// the height above a walking surface. The paper's term is the norm (not squared),
// which is not differentiable where the planar velocity vanishes, i.e. at every
// point in contact; squaring keeps its two minima (planar velocity zero, or height
// at h*) and makes it smooth.
class SwingHeight final : public TaskComponent {
 public:
  SwingHeight(const BuildContext& ctx, const Params& p)
      : TaskComponent(ctx, p, 1000.0 * kReferenceToOurWeight) {
    requirePoints();
    height_ = p.getDouble("height");
    if (p.has("surface")) {
      try {
        surface_ = ctx.resources->get<WalkingSurface>(p.getString("surface"), instance_);
      } catch (const ConfigError& e) {
        p.fail("surface", e.what());
      }
    }
  }

  void bind(const VariableLayout& layout) override {
    // One block per point: the entries the term reads (p_z or all of p above a
    // surface, and the two planar components of u_p).
    std::vector<FunctionInput> in;
    std::vector<std::vector<int>> blocks;
    for (const Foot& f : robot_->feet)
      for (int i = 0; i < static_cast<int>(f.points.size()); ++i) {
        const int p = 3 * static_cast<int>(in.size()), u = p + 3;
        in.push_back(input(layout, pointPosition(f.name, i), 3));
        in.push_back(input(layout, pointVelocityControl(f.name, i), 3));
        if (surface_)
          blocks.push_back({p, p + 1, p + 2, u, u + 1});
        else
          blocks.push_back({p + 2, u, u + 1});
      }
    const double h = height_;
    if (surface_) {
      std::shared_ptr<const WalkingSurface> s = surface_;
      function_ = makeBlockSum<5>("swing_height", in, blocks,
                                  [h, s](int, const auto* z, const KnotContext&) {
                                    const auto d = surfaceHeight(*s, z) - h;
                                    return 0.5 * d * d * (z[3] * z[3] + z[4] * z[4]);
                                  });
    } else {
      function_ =
          makeBlockSum<3>("swing_height", in, blocks, [h](int, const auto* z, const KnotContext&) {
            const auto d = z[0] - h;
            return 0.5 * d * d * (z[1] * z[1] + z[2] * z[2]);
          });
    }
  }

 private:
  double height_ = 0.0;
  std::shared_ptr<const WalkingSurface> surface_;
};

// ---- base_angular_velocity ----------------------------------------------------------

// c = 1/2 sum_a W_a omega_a^2 with omega = 2 G(rho) u over z = [rho (4), u (4)]. omega is
// bilinear, so the derivatives are written by hand (AD over the 8 inputs costs about ten
// times more): d omega / d u = 2 G(rho), d omega / d rho_i = 2 G(e_i) u, and the only
// second derivatives are d2 omega_a / (d rho_i d u_j) = 2 G(e_i)_aj.
class AngularVelocityCost final : public KnotFunction {
 public:
  explicit AngularVelocityCost(const Eigen::Vector3d& w) : w_{w[0], w[1], w[2]} {
    for (int k = 0; k < 8; ++k) jac_.add(0, k);
    hes_ = Sparsity::denseLowerTriangle(8);
    for (int i = 0; i < 4; ++i) {
      double e[4] = {0, 0, 0, 0};
      e[i] = 1.0;
      rateMatrix(e, basis_[i]);
    }
  }
  std::string name() const override { return "base_angular_velocity"; }
  std::vector<FunctionInput> inputs() const override {
    return {{kBaseQuaternion, 4}, {kBaseQuaternionRate, 4}};
  }
  int outputSize() const override { return 1; }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }

  void evaluate(const double* z, const KnotContext&, FunctionData*, double* out) const override {
    double omega[3];
    bodyAngularVelocity(z, z + 4, omega);
    out[0] = 0.5 * (w_[0] * omega[0] * omega[0] + w_[1] * omega[1] * omega[1] +
                    w_[2] * omega[2] * omega[2]);
  }
  void jacobian(const double* z, const KnotContext&, FunctionData*, double* values) const override {
    double omega[3], D[3][8];
    derivatives(z, omega, D);
    for (int k = 0; k < 8; ++k)
      values[k] =
          w_[0] * omega[0] * D[0][k] + w_[1] * omega[1] * D[1][k] + w_[2] * omega[2] * D[2][k];
  }
  void hessian(const double* z, const KnotContext&, FunctionData*, const double* weights,
               double* values) const override {
    double omega[3], D[3][8];
    derivatives(z, omega, D);
    for (int k = 0, n = 0; k < 8; ++k)
      for (int l = 0; l <= k; ++l, ++n) {
        double h = 0.0;
        for (int a = 0; a < 3; ++a) {
          double second = 0.0;  // d2 omega_a / dz_k dz_l: rows u (k >= 4), columns rho (l < 4)
          if (k >= 4 && l < 4) second = 2.0 * basis_[l][a][k - 4];
          h += w_[a] * (D[a][k] * D[a][l] + omega[a] * second);
        }
        values[n] = weights[0] * h;
      }
  }

 private:
  // G(rho) (3 x 4), the map of bodyAngularVelocity: omega = 2 G(rho) u.
  static void rateMatrix(const double* rho, double (&G)[3][4]) {
    for (int j = 0; j < 4; ++j) {
      double u[4] = {0, 0, 0, 0};
      u[j] = 1.0;
      double col[3];
      bodyAngularVelocity(rho, static_cast<const double*>(u), col);
      for (int a = 0; a < 3; ++a) G[a][j] = 0.5 * col[a];
    }
  }
  void derivatives(const double* z, double (&omega)[3], double (&D)[3][8]) const {
    bodyAngularVelocity(z, z + 4, omega);
    double G[3][4];
    rateMatrix(z, G);
    for (int a = 0; a < 3; ++a)
      for (int i = 0; i < 4; ++i) {
        double s = 0.0;
        for (int j = 0; j < 4; ++j) s += basis_[i][a][j] * z[4 + j];
        D[a][i] = 2.0 * s;
        D[a][4 + i] = 2.0 * G[a][i];
      }
  }

  double w_[3];
  double basis_[4][3][4];  // G(e_i)
  Sparsity jac_, hes_;
};

// 1/2 sum_a W_a omega_B,a^2 with omega_B = 2 G(rho) u_rho (body coordinates), the map
// the momentum-consistency constraint uses (paper eq. 10c).
class BaseAngularVelocity final : public TaskComponent {
 public:
  BaseAngularVelocity(const BuildContext& ctx, const Params& p)
      : TaskComponent(ctx, p, 0.1 * kReferenceToOurWeight) {
    weights_ = vector3(p, "weights");
  }

  void bind(const VariableLayout& layout) override {
    input(layout, kBaseQuaternion, 4);
    input(layout, kBaseQuaternionRate, 4);
    function_ = std::make_shared<AngularVelocityCost>(weights_);
  }

 private:
  Eigen::Vector3d weights_;
};

}  // namespace

void registerMotionTasks(PluginRegistrar& r) {
  const ExampleVariables points = examplePointVariables("p", "up", "[0.05, 0.1, 0.06]");
  r.addComponent(
      PluginKind::Cost, "swing_height",
      "Moving contact points at a swing height, sum 1/2 ((z_i - h*) |u_p,i planar|)^2 (paper "
      "III-F, squared); default weight 10000 (reference 1000 x 10, our quadrature weights knots "
      "by dt)",
      Schema()
          .withDefault("height", ParamType::Double, "0.02", "desired swing height h* [m]")
          .nonNegative()
          .optional("surface", ParamType::String,
                    "name of a walking-surface resource: measure the height above it, h(p), "
                    "instead of the world z of the paper (default: world z)"),
      factory<SwingHeight>(),
      exampleConfig("variables:\n" + points.variables + "dynamics:\n" + points.dynamics +
                    "costs:\n  - {plugin: swing_height}\n"));
  r.addComponent(
      PluginKind::Cost, "base_angular_velocity",
      "Regularises the base angular velocity, 1/2 |2 G(rho) u_rho|^2_W (reference settings); "
      "default weight 1 (reference 0.1 x 10, our quadrature weights knots by dt)",
      Schema()
          .withDefault("weights", ParamType::DoubleList, "[1, 1, 1]",
                       "per-axis weights W (base body frame)")
          .size(3)
          .nonNegative(),
      factory<BaseAngularVelocity>(),
      exampleConfig(
          "variables:\n"
          "  - {name: base_q, kind: state, size: 4, initial_guess: [0.99, 0.05, -0.1, 0.02]}\n"
          "  - {name: base_qdot, kind: control, size: 4, initial_guess: [0.01, 0.2, -0.1, "
          "0.3]}\n"
          "dynamics:\n  - {plugin: single_integrator, state: base_q, control: base_qdot}\n"
          "costs:\n  - {plugin: base_angular_velocity}\n"));
}

}  // namespace ocelot::walking::tasks
