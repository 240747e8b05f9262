#include "task_test_support.hpp"

#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <map>
#include <sstream>

#include "ocelot/robot/model.hpp"

namespace ocelot::walking::test {

std::string lynxPath() {
  return std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/model.urdf";
}
std::string icubPath() {
  if (const char* env = std::getenv("OCELOT_ICUB_URDF")) return env;
  return std::string(OCELOT_SOURCE_DIR) + "/../shared/robots/iCubGazeboV2_5/model.urdf";
}
bool haveIcub() {
  return std::ifstream(icubPath()).good();
}

namespace {

const std::vector<std::string>& plannerJoints() {
  static const std::vector<std::string> j = {
      "torso_pitch",    "torso_roll",    "torso_yaw",        "l_shoulder_pitch", "l_shoulder_roll",
      "l_shoulder_yaw", "l_elbow",       "r_shoulder_pitch", "r_shoulder_roll",  "r_shoulder_yaw",
      "r_elbow",        "l_hip_pitch",   "l_hip_roll",       "l_hip_yaw",        "l_knee",
      "l_ankle_pitch",  "l_ankle_roll",  "r_hip_pitch",      "r_hip_roll",       "r_hip_yaw",
      "r_knee",         "r_ankle_pitch", "r_ankle_roll"};
  return j;
}

std::vector<Eigen::Vector3d> rectangle(double x_front, double x_back, double y_left, double y_right,
                                       double z) {
  return {{x_front, y_left, z}, {x_front, y_right, z}, {x_back, y_left, z}, {x_back, y_right, z}};
}

// The standing configuration: posture, base oriented so that the first sole is flat
// and points along world x (the authors' convention), translated so that the lowest contact point
// is at z = 0 and the sole frames are centred at x = y = 0 (what the robot resource promises).
std::shared_ptr<RobotResource> makeRobot(const std::string& urdf,
                                         const std::vector<std::string>& joints,
                                         const std::map<std::string, double>& posture,
                                         const std::vector<Eigen::Vector3d>& corners) {
  robot::ModelOptions o;
  o.urdf_path = urdf;
  o.base_link = "root_link";
  o.joints = joints;
  auto r = std::make_shared<RobotResource>();
  r->model = robot::loadModel(o);
  r->urdf_path = urdf;
  const robot::Model& m = *r->model;
  if (!corners.empty())
    for (const auto& [name, frame] :
         {std::pair<std::string, std::string>{"left", "l_sole"}, {"right", "r_sole"}}) {
      Foot f;
      f.name = name;
      f.frame = frame;
      f.frame_index = m.frameIndex(frame);
      f.points = corners;
      r->feet.push_back(f);
    }
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  q[3] = 1.0;
  for (const auto& [joint, value] : posture) q[7 + m.jointIndex(joint)] = value;
  robot::Data d(m);
  if (!r->feet.empty()) {
    // Orient the base so that the first sole is flat and points along world x.
    robot::computeKinematics(m, d, q);
    const Eigen::Matrix3d sole = robot::frameRotation(m, d, r->feet[0].frame_index);
    const Eigen::Quaterniond base(Eigen::Matrix3d(sole.transpose()));
    q[3] = base.w();
    q[4] = base.x();
    q[5] = base.y();
    q[6] = base.z();
    robot::computeKinematics(m, d, q);
    double zmin = 1e9;
    Eigen::Vector3d centre = Eigen::Vector3d::Zero();
    for (const Foot& f : r->feet) {
      centre += robot::framePosition(m, d, f.frame_index) / static_cast<double>(r->feet.size());
      for (const auto& c : f.points)
        zmin = std::min(zmin, robot::framePosition(m, d, f.frame_index, c).z());
    }
    q[0] = -centre.x();
    q[1] = -centre.y();
    q[2] = -zmin;
  }
  r->initial_q = q;
  return r;
}

// A test surface with curvature: h(p) = p_z - height - amplitude sin(p_x) cos(p_y). Only
// h is exact; the frame is the identity (no task uses it).
class TestSurface final : public WalkingSurface {
 public:
  TestSurface(double height, double amplitude) : height_(height), a_(amplitude) {}
  void height(const double* p, Scalar& h) const override {
    const double sx = std::sin(p[0]), cx = std::cos(p[0]), sy = std::sin(p[1]), cy = std::cos(p[1]);
    h.value = p[2] - height_ - a_ * sx * cy;
    h.grad[0] = -a_ * cx * cy;
    h.grad[1] = a_ * sx * sy;
    h.grad[2] = 1.0;
    const double hxx = a_ * sx * cy, hxy = a_ * cx * sy, hyy = a_ * sx * cy;
    const double H[9] = {hxx, hxy, 0, hxy, hyy, 0, 0, 0, 0};
    std::copy(H, H + 9, h.hess);
  }
  void frame(const double*, Scalar* R) const override {
    for (int i = 0; i < 9; ++i) R[i] = Scalar{};
    R[0].value = R[4].value = R[8].value = 1.0;
  }
  bool constantFrame() const override { return true; }

 private:
  double height_, a_;
};

std::string list(const double* v, int n) {
  std::ostringstream s;
  s.precision(17);
  s << "[";
  for (int i = 0; i < n; ++i) s << (i ? ", " : "") << v[i];
  s << "]";
  return s.str();
}

std::shared_ptr<RobotResource> robotNamed(const std::string& model) {
  if (model == "lynx") return lynxRobot();
  if (model == "icub") return icubRobot();
  if (model == "neck") return neckRobot();
  throw ConfigError("unknown test robot '" + model + "'");
}

}  // namespace

std::shared_ptr<RobotResource> lynxRobot() {
  static std::shared_ptr<RobotResource> r = [] {
    std::map<std::string, double> posture = {{"torso_pitch", 0.1}};
    for (const char* side : {"l_", "r_"}) {
      const std::string s = side;
      posture[s + "shoulder_roll"] = 0.2;
      posture[s + "elbow"] = 0.5;
      posture[s + "hip_pitch"] = 0.3;
      posture[s + "knee"] = -0.6;
      posture[s + "ankle_pitch"] = 0.3;
    }
    return makeRobot(lynxPath(), plannerJoints(), posture,
                     rectangle(0.08, -0.08, 0.04, -0.04, 0.0));
  }();
  return r;
}

std::shared_ptr<RobotResource> icubRobot() {
  static std::shared_ptr<RobotResource> r = [] {
    const double deg = M_PI / 180.0;
    std::map<std::string, double> posture = {{"torso_pitch", 15 * deg}};
    const double arm[4] = {-7, 22, 11, 30};
    const double leg[6] = {5.082, 0.406, -0.131, -45.249, -26.454, -0.351};
    const char* arm_j[4] = {"shoulder_pitch", "shoulder_roll", "shoulder_yaw", "elbow"};
    const char* leg_j[6] = {"hip_pitch", "hip_roll",    "hip_yaw",
                            "knee",      "ankle_pitch", "ankle_roll"};
    for (const char* side : {"l_", "r_"}) {
      for (int i = 0; i < 4; ++i) posture[std::string(side) + arm_j[i]] = arm[i] * deg;
      for (int i = 0; i < 6; ++i) posture[std::string(side) + leg_j[i]] = leg[i] * deg;
    }
    return makeRobot(icubPath(), plannerJoints(), posture,
                     rectangle(0.1265, -0.0635, 0.041, -0.049, -0.01));
  }();
  return r;
}

std::shared_ptr<RobotResource> neckRobot() {
  static std::shared_ptr<RobotResource> r =
      makeRobot(std::string(OCELOT_TEST_DATA) + "/neck.urdf", {"torso_pitch", "neck_pitch"},
                {{"torso_pitch", 0.2}, {"neck_pitch", -0.1}}, {});
  return r;
}

PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry;
    reg->loadAll();
    PluginClass robot;
    robot.kind = PluginKind::Robot;
    robot.name = "test_robot";
    robot.description = "robot resources built by the walking-task tests";
    robot.schema = Schema()
                       .withDefault("model", ParamType::String, "lynx", "which test robot")
                       .choices({"lynx", "icub", "neck"});
    robot.resource = [](const BuildContext&, const Params& p) -> std::shared_ptr<Resource> {
      return robotNamed(p.getString("model"));
    };
    reg->add(robot);
    PluginClass surface;
    surface.kind = PluginKind::Resource;
    surface.name = "test_surface";
    surface.description = "a curved test surface";
    surface.schema = Schema()
                         .withDefault("height", ParamType::Double, "0", "offset [m]")
                         .withDefault("amplitude", ParamType::Double, "0", "curvature [m]");
    surface.resource = [](const BuildContext&, const Params& p) -> std::shared_ptr<Resource> {
      return std::make_shared<TestSurface>(p.getDouble("height"), p.getDouble("amplitude"));
    };
    reg->add(surface);
    return reg;
  }();
  return *r;
}

std::string problemYaml(const std::string& model, const std::string& costs,
                        const std::string& extra, int intervals) {
  const auto r = robotNamed(model);
  const robot::Model& m = *r->model;
  const int n = m.numJoints();
  robot::Data d(m);
  robot::computeKinematics(m, d, r->initial_q);
  std::string vars, dyn;
  auto add = [&](const std::string& state, const std::string& control, int size,
                 const std::string& guess) {
    vars += "  - {name: " + state + ", kind: state, size: " + std::to_string(size) +
            ", initial_guess: " + guess + "}\n";
    vars += "  - {name: " + control + ", kind: control, size: " + std::to_string(size) + "}\n";
    dyn += "  - {plugin: single_integrator, name: " + state + "_dynamics, state: " + state +
           ", control: " + control + "}\n";
  };
  const double fz[3] = {0, 0, r->weight() / std::max(1, r->numPoints())};
  for (const Foot& f : r->feet)
    for (int i = 0; i < static_cast<int>(f.points.size()); ++i) {
      const Eigen::Vector3d p = robot::framePosition(m, d, f.frame_index, f.points[i]);
      add(pointPosition(f.name, i), pointVelocityControl(f.name, i), 3, list(p.data(), 3));
      add(pointForce(f.name, i), pointForceControl(f.name, i), 3, list(fz, 3));
    }
  const double zero6[6] = {0, 0, 0, 0, 0, 0};
  add(kMomentum, "momentum_rate", 6, list(zero6, 6));
  add(kBasePosition, kBaseVelocity, 3, list(r->initial_q.data(), 3));
  add(kBaseQuaternion, kBaseQuaternionRate, 4, list(r->initial_q.data() + 3, 4));
  add(kJoints, kJointVelocities, n, list(r->initial_q.data() + 7, n));
  return "horizon: {intervals: " + std::to_string(intervals) +
         ", dt: 0.1}\nrobot: {plugin: test_robot, model: " + model + "}\nvariables:\n" + vars +
         "dynamics:\n" + dyn + "costs:\n" + costs + extra +
         "integrator: {plugin: trapezoidal}\ntranscription: {plugin: multiple_shooting}\n"
         "solver: {plugin: ipopt}\n";
}

Setup build(const std::string& yaml) {
  Config c = parseConfig(yaml, "test.yaml", OCELOT_SOURCE_DIR);
  return buildSetup(c, registry());
}

void expectBuildError(const std::string& model, const std::string& costs,
                      std::initializer_list<std::string> parts, const std::string& extra) {
  const std::string yaml = problemYaml(model, costs, extra);
  expectErrorContaining<ConfigError>([&] { build(yaml); }, parts);
}

void replaceOnce(std::string& s, const std::string& from, const std::string& to) {
  const size_t at = s.find(from);
  ASSERT_NE(at, std::string::npos) << from;
  s.replace(at, from.size(), to);
}

double* Knot::var(const std::string& name) {
  return z.data() + problem->layout.get(name).offset;
}
void Knot::set(const std::string& name, std::initializer_list<double> values) {
  std::copy(values.begin(), values.end(), var(name));
}
void Knot::set(const std::string& name, const Eigen::VectorXd& values) {
  std::copy(values.data(), values.data() + values.size(), var(name));
}

Knot standingKnot(const Setup& s) {
  Knot k;
  k.problem = s.problem.get();
  k.z = s.problem->initial_guess[0];
  return k;
}

const CostTerm& costOf(const Setup& s, const std::string& owner) {
  for (const auto& c : s.problem->costs)
    if (c.owner == owner) return c.term;
  throw Error("no cost of '" + owner + "'");
}

std::vector<double> localInputs(const OcpProblem& p, const KnotFunction& f,
                                const std::vector<double>& z) {
  std::vector<double> local;
  for (const FunctionInput& in : f.inputs()) {
    const VariableInfo& v = p.layout.get(in.variable);
    local.insert(local.end(), z.begin() + v.offset, z.begin() + v.offset + v.spec.size);
  }
  return local;
}

Evaluated evaluate(const OcpProblem& p, const KnotFunction& f, const std::vector<double>& z,
                   double t_rel) {
  const std::vector<double> local = localInputs(p, f, z);
  const int n = static_cast<int>(local.size());
  KnotContext ctx;
  ctx.t_rel = t_rel;
  auto data = f.createData();
  Evaluated e;
  f.evaluate(local.data(), ctx, data.get(), &e.value);
  std::vector<double> jv(f.jacobianSparsity().nnz()), hv(f.hessianSparsity().nnz());
  f.jacobian(local.data(), ctx, data.get(), jv.data());
  const double w = 1.0;
  f.hessian(local.data(), ctx, data.get(), &w, hv.data());
  e.gradient.assign(n, 0.0);
  for (int k = 0; k < f.jacobianSparsity().nnz(); ++k)
    e.gradient[f.jacobianSparsity().cols[k]] += jv[k];
  e.hessian = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < f.hessianSparsity().nnz(); ++k) {
    const int i = f.hessianSparsity().rows[k], j = f.hessianSparsity().cols[k];
    e.hessian(i, j) += hv[k];
    if (i != j) e.hessian(j, i) += hv[k];
  }
  return e;
}

void expectMinimum(const OcpProblem& p, const KnotFunction& f, const std::vector<double>& z,
                   double t_rel, double value_tol, double gradient_tol) {
  const Evaluated e = evaluate(p, f, z, t_rel);
  EXPECT_NEAR(e.value, 0.0, value_tol) << f.name();
  for (size_t i = 0; i < e.gradient.size(); ++i)
    EXPECT_NEAR(e.gradient[i], 0.0, gradient_tol) << f.name() << " gradient entry " << i;
}

void expectDerivativesPass(const Setup& s, uint64_t seed, double sample_scale) {
  CheckOptions opt;
  opt.seed = seed;
  opt.sample_scale = sample_scale;
  std::printf("[ seed     ] derivative check seed %llu, sample scale %g\n",
              static_cast<unsigned long long>(seed), sample_scale);
  const CheckReport report = checkProblem(*s.problem, opt);
  EXPECT_TRUE(report.passed) << report.summary();
  EXPECT_GT(report.functions_checked, 0);
}

double timeJacobianHessian(const std::string& label, const OcpProblem& p, const KnotFunction& f,
                           const std::vector<double>& z) {
  const std::vector<double> local = localInputs(p, f, z);
  auto data = f.createData();
  std::vector<double> jv(f.jacobianSparsity().nnz()), hv(f.hessianSparsity().nnz());
  KnotContext ctx;
  ctx.t_rel = 0.3;
  const double w = 1.0;
  std::vector<double> x = local;
  using clock = std::chrono::steady_clock;
  // The machine is shared: report the fastest of several batches (each long enough
  // to make the clock's resolution irrelevant), for the jacobian alone and with the
  // hessian. Every call moves the point a little so that no cache short-cuts the
  // work; jacobian and hessian of one call share the point, as in the transcription.
  auto batch = [&](bool with_hessian) {
    const int calls = 400;
    const auto start = clock::now();
    for (int c = 0; c < calls; ++c) {
      x[c % x.size()] = local[c % x.size()] + 1e-9 * (c + 1);  // never a repeated point
      f.jacobian(x.data(), ctx, data.get(), jv.data());
      if (with_hessian) f.hessian(x.data(), ctx, data.get(), &w, hv.data());
    }
    return 1e6 * std::chrono::duration<double>(clock::now() - start).count() / calls;
  };
  double jac = 1e300, both = 1e300;
  for (int b = 0; b < 15; ++b) {
    jac = std::min(jac, batch(false));
    both = std::min(both, batch(true));
  }
  std::printf(
      "[ timing   ] %-28s per knot: jacobian %7.2f us, jacobian+hessian %7.2f us (%d "
      "inputs, %d jac nnz, %d hess nnz)\n",
      label.c_str(), jac, both, static_cast<int>(local.size()), f.jacobianSparsity().nnz(),
      f.hessianSparsity().nnz());
  return both;
}

}  // namespace ocelot::walking::test
