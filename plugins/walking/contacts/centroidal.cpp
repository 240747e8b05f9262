// centroidal_momentum: the momentum dynamics of the paper (Sec. II-E),
//   h' = m g_bar + sum_i [f_i; (p_i - com) x f_i],   com' = h_lin / m,
// over every contact point of every foot. The function reads 9 + 6 N inputs (57
// for 4 points per foot) and is evaluated at every knot, so its Jacobian and
// Hessian are written by hand: it is bilinear in (p_i - com, f_i).
#include <memory>
#include <utility>

#include "contacts.hpp"
#include "ocelot/error.hpp"
#include "ocelot/walking/variables.hpp"

namespace ocelot::walking::contacts {

namespace {

// Levi-Civita symbol for distinct indices a, b, c in {0, 1, 2}.
constexpr double eps(int a, int b, int c) {
  (void)c;
  return (b - a + 3) % 3 == 1 ? 1.0 : -1.0;
}
constexpr int other(int a, int b) {
  return 3 - a - b;
}

// Local inputs: momentum (6) at 0, com (3) at 6, then per point f (3), p (3).
constexpr int kMomentumInput = 0;
constexpr int kComInput = 6;
constexpr int kFirstPoint = 9;
inline int forceAt(int k) {
  return kFirstPoint + 6 * k;
}
inline int positionAt(int k) {
  return kFirstPoint + 6 * k + 3;
}

class CentroidalDynamics final : public KnotFunction {
 public:
  CentroidalDynamics(double mass, const std::vector<PointRef>& points)
      : mass_(mass), np_(static_cast<int>(points.size())) {
    inputs_ = {{kMomentum, 6}, {kCom, 3}};
    for (const PointRef& r : points) {
      inputs_.push_back({r.force, 3});
      inputs_.push_back({r.position, 3});
    }
    // Jacobian, in the order the values are written by jacobian().
    for (int k = 0; k < np_; ++k)
      for (int a = 0; a < 3; ++a) jac_.add(a, forceAt(k) + a);
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (b != a) jac_.add(3 + a, kComInput + b);
    for (int k = 0; k < np_; ++k)
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          if (b != a) {
            jac_.add(3 + a, forceAt(k) + b);
            jac_.add(3 + a, positionAt(k) + b);
          }
    for (int a = 0; a < 3; ++a) jac_.add(6 + a, kMomentumInput + a);
    // Hessian (lower triangle): only the cross terms p_k x f_k and com x f_k.
    for (int k = 0; k < np_; ++k)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c)
          if (c != b) {
            hes_.add(positionAt(k) + b, forceAt(k) + c);
            hes_.add(forceAt(k) + c, kComInput + b);
          }
  }

  std::string name() const override { return "centroidal_dynamics"; }
  std::vector<FunctionInput> inputs() const override { return inputs_; }
  int outputSize() const override { return 9; }
  std::string outputName(int row) const override {
    static const char* names[9] = {"momentum_lin_x'", "momentum_lin_y'", "momentum_lin_z'",
                                   "momentum_ang_x'", "momentum_ang_y'", "momentum_ang_z'",
                                   "com_x'",          "com_y'",          "com_z'"};
    return names[row];
  }
  const Sparsity& jacobianSparsity() const override { return jac_; }
  const Sparsity& hessianSparsity() const override { return hes_; }

  void evaluate(const double* z, const KnotContext&, FunctionData*, double* out) const override {
    const double* c = z + kComInput;
    double force[3] = {0, 0, -mass_ * kGravity}, torque[3] = {0, 0, 0};
    for (int k = 0; k < np_; ++k) {
      const double* f = z + forceAt(k);
      const double* p = z + positionAt(k);
      const double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
      for (int a = 0; a < 3; ++a) force[a] += f[a];
      torque[0] += r[1] * f[2] - r[2] * f[1];
      torque[1] += r[2] * f[0] - r[0] * f[2];
      torque[2] += r[0] * f[1] - r[1] * f[0];
    }
    for (int a = 0; a < 3; ++a) {
      out[a] = force[a];
      out[3 + a] = torque[a];
      out[6 + a] = z[kMomentumInput + a] / mass_;
    }
  }

  void jacobian(const double* z, const KnotContext&, FunctionData*, double* values) const override {
    const double* c = z + kComInput;
    double* v = values;
    double total[3] = {0, 0, 0};
    for (int k = 0; k < np_; ++k)
      for (int a = 0; a < 3; ++a) {
        *v++ = 1.0;
        total[a] += z[forceAt(k) + a];
      }
    // d torque_a / d com_b = -sum_c eps(a, b, c) F_c
    for (int a = 0; a < 3; ++a)
      for (int b = 0; b < 3; ++b)
        if (b != a) *v++ = -eps(a, b, other(a, b)) * total[other(a, b)];
    for (int k = 0; k < np_; ++k) {
      const double* f = z + forceAt(k);
      const double* p = z + positionAt(k);
      const double r[3] = {p[0] - c[0], p[1] - c[1], p[2] - c[2]};
      for (int a = 0; a < 3; ++a)
        for (int b = 0; b < 3; ++b)
          if (b != a) {
            const int j = other(a, b);
            *v++ = eps(a, j, b) * r[j];  // d torque_a / d f_b
            *v++ = eps(a, b, j) * f[j];  // d torque_a / d p_b
          }
    }
    for (int a = 0; a < 3; ++a) *v++ = 1.0 / mass_;
  }

  void hessian(const double*, const KnotContext&, FunctionData*, const double* w,
               double* values) const override {
    // d^2 (w_ang . torque) / d r_b d f_c = eps(a, b, c) w_a, a the third index; r = p - com.
    const double* wa = w + 3;
    double cross[3][3] = {};
    for (int b = 0; b < 3; ++b)
      for (int c = 0; c < 3; ++c)
        if (c != b) cross[b][c] = eps(other(b, c), b, c) * wa[other(b, c)];
    double* v = values;
    for (int k = 0; k < np_; ++k)
      for (int b = 0; b < 3; ++b)
        for (int c = 0; c < 3; ++c)
          if (c != b) {
            *v++ = cross[b][c];
            *v++ = -cross[b][c];
          }
  }

 private:
  double mass_;
  int np_;
  std::vector<FunctionInput> inputs_;
  Sparsity jac_, hes_;
};

class CentroidalMomentum final : public ProblemComponent {
 public:
  explicit CentroidalMomentum(const BuildContext& ctx)
      : instance_(ctx.instance_name), robot_(robotOf(ctx)) {
    points_ = contactPoints(*robot_);
    com0_ = initialKinematics(*robot_, instance_).com;
  }

  void declareVariables(VariableLayout& layout) override {
    VariableSpec h;
    h.name = kMomentum;
    h.kind = VariableKind::State;
    h.size = 6;
    h.columns = {"momentum_lin_x", "momentum_lin_y", "momentum_lin_z",
                 "momentum_ang_x", "momentum_ang_y", "momentum_ang_z"};
    h.owner = instance_;
    h.doc = "centroidal momentum [linear (kg m/s); angular about the CoM (kg m^2/s)], world axes";
    layout.declare(h);
    VariableSpec c;
    c.name = kCom;
    c.kind = VariableKind::State;
    c.size = 3;
    c.shape = VariableShape::Vector3;
    c.columns = {"com_x", "com_y", "com_z"};
    c.owner = instance_;
    c.doc = "centre of mass position (world) [m]";
    layout.declare(c);
  }

  void bind(const VariableLayout& layout) override {
    for (const PointRef& r : points_)
      for (const std::string& v : {r.force, r.position})
        if (!layout.has(v))
          throw ConfigError("plugin '" + instance_ + "' reads the contact variable '" + v +
                            "', which nothing declares: add the contact_points plugin (or "
                            "declare the force and position of every contact point)");
    function_ = std::make_shared<CentroidalDynamics>(robot_->mass(), points_);
  }

  std::vector<DynamicsTerm> dynamics() const override { return {{function_, {kMomentum, kCom}}}; }

  void initialGuess(const VariableLayout& L, const KnotContext& ctx, double* z) const override {
    const Eigen::Vector3d c =
        com0_ + (ctx.knot >= 1 ? robot_->guess_translation : Eigen::Vector3d::Zero().eval());
    const int h = L.get(kMomentum).offset, ci = L.get(kCom).offset;
    for (int i = 0; i < 6; ++i) z[h + i] = 0.0;
    for (int i = 0; i < 3; ++i) z[ci + i] = c[i];
  }

  void initialState(const VariableLayout& L, double* x0, std::vector<bool>& fixed) const override {
    const int h = L.get(kMomentum).offset, ci = L.get(kCom).offset;
    for (int i = 0; i < 6; ++i) {
      x0[h + i] = 0.0;
      fixed[h + i] = true;
    }
    for (int i = 0; i < 3; ++i) {
      x0[ci + i] = com0_[i];
      fixed[ci + i] = true;
    }
  }

 private:
  std::string instance_;
  std::shared_ptr<const RobotResource> robot_;
  std::vector<PointRef> points_;
  Eigen::Vector3d com0_ = Eigen::Vector3d::Zero();
  KnotFunctionPtr function_;
};

}  // namespace

std::shared_ptr<ProblemComponent> makeCentroidalMomentum(const BuildContext& ctx, const Params&) {
  return std::make_shared<CentroidalMomentum>(ctx);
}

}  // namespace ocelot::walking::contacts
