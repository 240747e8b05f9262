// contact_points: the paper's contact parametrization (Sec. II-B, II-C).
//
// Per contact point i: states f_i (force, world), p_i (position, world); controls
// u_f (force rate, world) and u_p (velocity control, plane coordinates).
//   f' = u_f,   p' = tau(p) u_p,   tau(p) = R_plane(p) diag(g, g, 1), g = tanh(k_t h) + eps
// eps (planar_gate_floor, default 0 as in the paper) keeps the planar defects of a
// flat foot's points independent in stance: with g = 0 its 8 planar rows act on 3
// planar degrees of freedom and their multipliers diverge (docs/walking.md).
// and the constraints, with delta = sech(k_h h(p)), f_n = n^T f, u_n = n^T u_f:
//   u_n + K_f (1 - delta) f_n + delta M_fn >= 0     (eq. 7, lower)
//   u_n + K_f (1 - delta) f_n - delta M_fn <= 0     (eq. 7, upper)
//   mu^2 f_n^2 - (t1^T f)^2 - (t2^T f)^2 >= 0      (friction cone, squared form)
//   f_n >= 0,   h(p) >= 0
// The squared cone together with f_n >= 0 is exactly the cone |t^T f| <= mu f_n
// (not an approximation) and is smooth where the force vanishes.
// planar_velocity: bounded_velocity (not the paper's) writes the same velocity set
// without the gate in the defects: p' = R u_p and -g M_V <= u_p,t <= g M_V. Then a
// flat foot's planar defects have unit coefficients on u_p (independent rows), and
// the bound rows are inactive while the foot stands still.
#include <Eigen/Dense>
#include <cmath>
#include <memory>
#include <type_traits>
#include <utility>

#include "contacts.hpp"
#include "ocelot/autodiff.hpp"
#include "ocelot/error.hpp"
#include "ocelot/walking/variables.hpp"
#include "surfaces.hpp"

namespace ocelot::walking::contacts {

namespace {

constexpr double kPenetrationTolerance = 1e-6;  // [m]

// The surface geometry as the AD lambdas see it: a plane is written out as a
// linear function with constant frame (exact, minimal sparsity); any other
// surface goes through ad::external (surfaceHeight / surfaceFrame).
struct Geometry {
  std::shared_ptr<const WalkingSurface> surface;
  bool plane = false;       // h linear (PlaneSurface)
  double n[3] = {0, 0, 1};  // plane: h = n . p - c
  double c = 0.0;
  bool constant_frame = false;
  double R[9] = {1, 0, 0, 0, 1, 0, 0, 0, 1};  // constant frame, R[3 * row + col]

  template <class T>
  T height(const T* p) const {
    if (!plane) return surfaceHeight(*surface, p);
    T h(-c);
    for (int i = 0; i < 3; ++i)
      if (n[i] != 0.0) h = h + n[i] * p[i];
    return h;
  }
  // Calls body(R) with R the frame, either as constants or as AD values of p.
  template <class T, class Body>
  void withFrame(const T* p, Body&& body) const {
    if (constant_frame) {
      body(R);
    } else {
      T Rt[9];
      surfaceFrame(*surface, p, Rt);
      body(static_cast<const T*>(Rt));
    }
  }
};

// sum_i R[start + stride i] v[i]; constant zero entries of R are skipped (sparsity).
template <class T, class S>
T strided(const S* R, int start, int stride, const T* v) {
  T s(0.0);
  for (int i = 0; i < 3; ++i) {
    if constexpr (std::is_same_v<S, double>)
      if (R[start + stride * i] == 0.0) continue;
    s = s + R[start + stride * i] * v[i];
  }
  return s;
}
// Column `col` of R dotted with v (R^T v)_col, and row `row` of R times v (R v)_row.
template <class T, class S>
T column(const S* R, int col, const T* v) {
  return strided(R, col, 3, v);
}
template <class T, class S>
T row(const S* R, int r, const T* v) {
  return strided(R, 3 * r, 1, v);
}

struct Settings {
  double friction, k_h, k_t, K_f, gate_floor;
  bool bounded_velocity = false;  // planar_velocity: bounded_velocity
  std::vector<double> M_f, M_V;
};

class ContactPoints final : public ProblemComponent {
 public:
  ContactPoints(const BuildContext& ctx, const Params& p)
      : instance_(ctx.instance_name), robot_(robotOf(ctx)) {
    s_.friction = p.getDouble("friction");
    s_.k_h = p.getDouble("k_h");
    s_.k_t = p.getDouble("k_t");
    s_.K_f = p.getDouble("K_f");
    s_.gate_floor = p.getDouble("planar_gate_floor");
    s_.bounded_velocity = p.getString("planar_velocity") == "bounded_velocity";
    if (s_.bounded_velocity && s_.gate_floor <= 0.0)
      p.fail("planar_velocity",
             "bounded_velocity needs planar_gate_floor > 0: with a zero floor the bounds "
             "-g M_V <= u_p,t <= g M_V close on a point in contact and leave no interior "
             "(planar_gate_floor: 1.0e-3 is a usual value)");
    s_.M_f = p.getDoubles("M_f");
    s_.M_V = p.getDoubles("M_V");
    resolveSurface(ctx, p);
    points_ = contactPoints(*robot_);
    const InitialKinematics ik = initialKinematics(*robot_, instance_);
    std::vector<Eigen::Vector3d> normals;
    for (size_t k = 0; k < points_.size(); ++k) {
      const Eigen::Vector3d& pos = ik.points[k];
      WalkingSurface::Scalar h;
      geometry_.surface->height(pos.data(), h);
      if (h.value < -kPenetrationTolerance)
        p.fail("surface",
               "contact point " + points_[k].label + " (foot '" + points_[k].foot + "') is " +
                   std::to_string(-h.value * 1e3) + " mm below the walking surface '" +
                   surface_name_ +
                   "' in the robot's initial configuration (at x = " + std::to_string(pos.x()) +
                   ", y = " + std::to_string(pos.y()) + ", z = " + std::to_string(pos.z()) +
                   "); move the surface or the robot so that no point penetrates it");
      WalkingSurface::Scalar R[9];
      geometry_.surface->frame(pos.data(), R);
      normals.emplace_back(R[2].value, R[5].value, R[8].value);
      p0_.push_back(pos);
    }
    if (p.getString("initial_forces") == "at_rest") {
      f0_ = restingForces(ik.com, normals);
    } else {
      const double share = robot_->weight() / static_cast<double>(points_.size());
      for (const Eigen::Vector3d& normal : normals) f0_.push_back(share * normal);
    }
  }

  void declareVariables(VariableLayout& layout) override {
    for (const PointRef& r : points_) {
      const std::string where = "point " + std::to_string(r.index) + " of foot " + r.foot;
      auto declare = [&](const std::string& name, VariableKind kind,
                         const std::vector<double>& bound, const std::string& doc) {
        VariableSpec v;
        v.name = name;
        v.kind = kind;
        v.size = 3;
        v.shape = VariableShape::Vector3;
        v.columns = xyzColumns(name);
        if (!bound.empty()) {
          v.upper = bound;
          for (double b : bound) v.lower.push_back(-b);
        }
        v.owner = instance_;
        v.doc = doc + ", " + where;
        layout.declare(v);
      };
      declare(r.force, VariableKind::State, {}, "contact force (world coordinates) [N]");
      declare(r.position, VariableKind::State, {}, "contact point position (world) [m]");
      declare(r.force_control, VariableKind::Control, s_.M_f,
              "force rate control u_f (world coordinates) [N/s]");
      declare(r.velocity_control, VariableKind::Control, s_.M_V,
              "velocity control u_p (plane coordinates t1, t2, n) [m/s]");
    }
  }

  void bind(const VariableLayout&) override {
    dynamics_.clear();
    constraints_.clear();
    const Geometry g = geometry_;
    const double k_t = s_.k_t, k_h = s_.k_h, K_f = s_.K_f, M_n = s_.M_f[2];
    const double gate_floor = s_.gate_floor;
    const bool bounded = s_.bounded_velocity;
    const double M_t1 = s_.M_V[0], M_t2 = s_.M_V[1];
    const double mu2 = s_.friction * s_.friction;
    for (size_t k = 0; k < points_.size(); ++k) {
      const PointRef& r = points_[k];
      // Nominal point for createData's warm-up: the initial state, zero controls.
      std::vector<double> z_dyn(9, 0.0), z_con(9, 0.0);
      for (int i = 0; i < 3; ++i) {
        z_dyn[i] = z_con[3 + i] = p0_[k][i];
        z_con[i] = f0_[k][i];
      }
      // Inputs: p (3), u_f (3), u_p (3). Outputs: f' (3), p' (3).
      auto dyn = makeAutoDiffFunction(
          "point_dynamics " + r.label,
          {{r.position, 3}, {r.force_control, 3}, {r.velocity_control, 3}}, 6,
          [g, k_t, gate_floor, bounded](const auto* z, const KnotContext&, auto* out) {
            using T = std::decay_t<decltype(*z)>;
            const T* p = z;
            const T* uf = z + 3;
            const T* up = z + 6;
            T v[3] = {up[0], up[1], up[2]};
            if (!bounded) {
              const T gate = ad::tanh(k_t * g.height(p)) + gate_floor;
              v[0] = gate * up[0];
              v[1] = gate * up[1];
            }
            for (int i = 0; i < 3; ++i) out[i] = uf[i];
            g.withFrame(p, [&](const auto* R) {
              for (int i = 0; i < 3; ++i) out[3 + i] = row(R, i, v);
            });
          },
          {r.label + "_fx'", r.label + "_fy'", r.label + "_fz'", r.label + "_px'", r.label + "_py'",
           r.label + "_pz'"});
      dynamics_.push_back({prewarmed(dyn, z_dyn), {r.force, r.position}});

      // Inputs: f (3), p (3), u_f (3).
      auto con = makeAutoDiffFunction(
          "contact " + r.label, {{r.force, 3}, {r.position, 3}, {r.force_control, 3}}, 5,
          [g, k_h, K_f, M_n, mu2](const auto* z, const KnotContext&, auto* out) {
            using T = std::decay_t<decltype(*z)>;
            const T* f = z;
            const T* p = z + 3;
            const T* uf = z + 6;
            const T h = g.height(p);
            g.withFrame(p, [&](const auto* R) {
              const T fn = column(R, 2, f);
              const T un = column(R, 2, uf);
              const T ft1 = column(R, 0, f);
              const T ft2 = column(R, 1, f);
              const T delta = ad::sech(k_h * h);
              const T rate = un + K_f * (1.0 - delta) * fn;
              out[0] = rate + M_n * delta;
              out[1] = rate - M_n * delta;
              out[2] = mu2 * fn * fn - ft1 * ft1 - ft2 * ft2;
              out[3] = fn;
            });
            out[4] = h;
          },
          {r.label + " force_rate_lower", r.label + " force_rate_upper", r.label + " friction_cone",
           r.label + " normal_force", r.label + " height"});
      ConstraintTerm t;
      t.function = prewarmed(con, z_con);
      t.lower = {0.0, -kInf, 0.0, 0.0, 0.0};
      t.upper = {kInf, 0.0, kInf, kInf, kInf};
      constraints_.push_back(t);
      if (!bounded) continue;

      // Inputs: p (3), u_p (3). g M_t -+ u_p,t >= 0 for both tangents.
      std::vector<double> z_bound(6, 0.0);
      for (int i = 0; i < 3; ++i) z_bound[i] = p0_[k][i];
      auto bound = makeAutoDiffFunction(
          "planar_velocity_bound " + r.label, {{r.position, 3}, {r.velocity_control, 3}}, 4,
          [g, k_t, gate_floor, M_t1, M_t2](const auto* z, const KnotContext&, auto* out) {
            using T = std::decay_t<decltype(*z)>;
            const T gate = ad::tanh(k_t * g.height(z)) + gate_floor;
            const T* up = z + 3;
            const T bound_t1 = M_t1 * gate, bound_t2 = M_t2 * gate;
            out[0] = bound_t1 - up[0];
            out[1] = bound_t1 + up[0];
            out[2] = bound_t2 - up[1];
            out[3] = bound_t2 + up[1];
          },
          {r.label + " planar_velocity_t1_upper", r.label + " planar_velocity_t1_lower",
           r.label + " planar_velocity_t2_upper", r.label + " planar_velocity_t2_lower"});
      ConstraintTerm b;
      b.function = prewarmed(bound, z_bound);
      b.lower = {0.0, 0.0, 0.0, 0.0};
      b.upper = {kInf, kInf, kInf, kInf};
      constraints_.push_back(b);
    }
  }

  std::vector<DynamicsTerm> dynamics() const override { return dynamics_; }
  std::vector<ConstraintTerm> constraints() const override { return constraints_; }

  void initialGuess(const VariableLayout& L, const KnotContext& ctx, double* z) const override {
    const Eigen::Vector3d shift =
        ctx.knot >= 1 ? robot_->guess_translation : Eigen::Vector3d::Zero();
    for (size_t k = 0; k < points_.size(); ++k) {
      const PointRef& r = points_[k];
      const int f = L.get(r.force).offset, p = L.get(r.position).offset;
      const int uf = L.get(r.force_control).offset, up = L.get(r.velocity_control).offset;
      for (int i = 0; i < 3; ++i) {
        z[f + i] = f0_[k][i];
        z[p + i] = p0_[k][i] + shift[i];
        z[uf + i] = 0.0;
        z[up + i] = 0.0;
      }
    }
  }

  void initialState(const VariableLayout& L, double* x0, std::vector<bool>& fixed) const override {
    for (size_t k = 0; k < points_.size(); ++k) {
      const int f = L.get(points_[k].force).offset, p = L.get(points_[k].position).offset;
      for (int i = 0; i < 3; ++i) {
        x0[f + i] = f0_[k][i];
        x0[p + i] = p0_[k][i];
        fixed[f + i] = fixed[p + i] = true;
      }
    }
  }

 private:
  // Forces that hold the robot at rest in its initial configuration: they carry
  // its weight and have no moment about the CoM (the centre of pressure under
  // the CoM), the least change from an equal vertical share. An equal share alone
  // turns a robot whose CoM is not above the points' centroid, and pushes it
  // sideways on a slope, so neither its initial state nor a standing plan would
  // be at rest.
  std::vector<Eigen::Vector3d> restingForces(const Eigen::Vector3d& com,
                                             const std::vector<Eigen::Vector3d>& normals) const {
    const Eigen::Index n = static_cast<Eigen::Index>(points_.size());
    Eigen::MatrixXd A(6, 3 * n);
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Vector3d r = p0_[size_t(k)] - com;
      A.block<3, 3>(0, 3 * k).setIdentity();
      A.block<3, 3>(3, 3 * k) << 0, -r.z(), r.y(), r.z(), 0, -r.x(), -r.y(), r.x(), 0;
    }
    Eigen::VectorXd wrench = Eigen::VectorXd::Zero(6), equal = Eigen::VectorXd::Zero(3 * n);
    wrench[2] = robot_->weight();
    for (Eigen::Index k = 0; k < n; ++k) equal[3 * k + 2] = robot_->weight() / double(n);
    const Eigen::VectorXd f =
        equal +
        Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd>(A).solve(wrench - A * equal);
    std::vector<Eigen::Vector3d> forces;
    for (Eigen::Index k = 0; k < n; ++k) {
      const Eigen::Vector3d fk = f.segment<3>(3 * k);
      const double normal = normals[size_t(k)].dot(fk);
      const double tangential = (fk - normal * normals[size_t(k)]).norm();
      const std::string where = "plugin '" + instance_ + "': point " + points_[size_t(k)].label;
      if (normal <= 0.0)
        throw ConfigError(where + " would have to pull (normal force " + std::to_string(normal) +
                          " N) to hold the robot at rest in its initial configuration: its CoM "
                          "(x = " +
                          std::to_string(com.x()) + ", y = " + std::to_string(com.y()) +
                          ") is not above the contact points' support; change the robot's "
                          "initial_posture or its feet");
      if (tangential > s_.friction * normal)
        throw ConfigError(where + " would need a friction force " + std::to_string(tangential) +
                          " N against a normal force " + std::to_string(normal) +
                          " N to hold the robot at rest (more than friction " +
                          std::to_string(s_.friction) + " allows): the surface is too steep");
      forces.push_back(fk);
    }
    return forces;
  }

  // The surface named by `surface`; flat ground at z = 0 when the default name is
  // not a resource and no other walking surface is configured.
  void resolveSurface(const BuildContext& ctx, const Params& p) {
    surface_name_ = p.getString("surface");
    std::shared_ptr<const WalkingSurface> surface;
    if (ctx.resources->has(surface_name_)) {
      try {
        surface = ctx.resources->get<WalkingSurface>(surface_name_, instance_);
      } catch (const ConfigError& e) {
        p.fail("surface", std::string(e.what()) + " (expected a walking surface)");
      }
    } else {
      std::vector<std::string> surfaces;
      for (const std::string& n : ctx.resources->names()) {
        try {
          ctx.resources->get<WalkingSurface>(n, instance_);
          surfaces.push_back(n);
        } catch (const ConfigError&) {
        }
      }
      std::string list;
      for (const auto& n : surfaces) list += (list.empty() ? "'" : ", '") + n + "'";
      if (surface_name_ != kDefaultSurface)
        p.fail("surface", "no resource named '" + surface_name_ + "'" +
                              (surfaces.empty() ? std::string(" (no walking surface is configured)")
                                                : "; walking surfaces: " + list));
      if (!surfaces.empty())
        p.fail("surface", "no resource named '" + surface_name_ +
                              "', but the config defines walking surface(s) " + list +
                              ": name one with `surface: <name>` (flat ground is used only when "
                              "no walking surface is configured)");
      surface = std::make_shared<PlaneSurface>(0.0, 0.0, 0.0);
      surface_name_ = "flat ground at z = 0 (default)";
    }
    geometry_.surface = surface;
    if (auto plane = std::dynamic_pointer_cast<const PlaneSurface>(surface)) {
      geometry_.plane = true;
      for (int i = 0; i < 3; ++i) geometry_.n[i] = plane->normal()[i];
      geometry_.c = plane->offset();
    }
    geometry_.constant_frame = surface->constantFrame();
    if (geometry_.constant_frame) {
      const double origin[3] = {0, 0, 0};
      WalkingSurface::Scalar R[9];
      surface->frame(origin, R);
      for (int i = 0; i < 9; ++i) geometry_.R[i] = R[i].value;
    }
  }

  static constexpr const char* kDefaultSurface = "surface";
  std::string instance_;
  std::shared_ptr<const RobotResource> robot_;
  Settings s_;
  Geometry geometry_;
  std::string surface_name_;
  std::vector<PointRef> points_;
  std::vector<Eigen::Vector3d> p0_, f0_;
  std::vector<DynamicsTerm> dynamics_;
  std::vector<ConstraintTerm> constraints_;
};

}  // namespace

std::shared_ptr<ProblemComponent> makeContactPoints(const BuildContext& ctx, const Params& p) {
  return std::make_shared<ContactPoints>(ctx, p);
}

}  // namespace ocelot::walking::contacts
