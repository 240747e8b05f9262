#include "support.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iostream>

#include "ocelot/error.hpp"
#include "ocelot/robot/model.hpp"

namespace ocelot::test {

namespace {

const std::vector<std::string> kJoints = {
    "torso_pitch",    "torso_roll",    "torso_yaw",        "l_shoulder_pitch", "l_shoulder_roll",
    "l_shoulder_yaw", "l_elbow",       "r_shoulder_pitch", "r_shoulder_roll",  "r_shoulder_yaw",
    "r_elbow",        "l_hip_pitch",   "l_hip_roll",       "l_hip_yaw",        "l_knee",
    "l_ankle_pitch",  "l_ankle_roll",  "r_hip_pitch",      "r_hip_roll",       "r_hip_yaw",
    "r_knee",         "r_ankle_pitch", "r_ankle_roll"};

// Walking postures, in the order of kJoints [rad].
std::vector<double> lynxPosture() {
  // robots/lynx/README.md: torso_pitch 0.1, shoulder_roll 0.2, elbow 0.5, hip_pitch 0.3,
  // knee -0.6, ankle_pitch 0.3.
  const std::vector<double> arm = {0.0, 0.2, 0.0, 0.5}, leg = {0.3, 0.0, 0.0, -0.6, 0.3, 0.0};
  std::vector<double> s = {0.1, 0.0, 0.0};
  for (int side = 0; side < 2; ++side) s.insert(s.end(), arm.begin(), arm.end());
  for (int side = 0; side < 2; ++side) s.insert(s.end(), leg.begin(), leg.end());
  return s;
}
std::vector<double> icubPosture() {
  // design/reference-settings.md, degrees.
  const std::vector<double> arm = {-7, 22, 11, 30},
                            leg = {5.082, 0.406, -0.131, -45.249, -26.454, -0.351};
  std::vector<double> s = {15, 0, 0};
  for (int side = 0; side < 2; ++side) s.insert(s.end(), arm.begin(), arm.end());
  for (int side = 0; side < 2; ++side) s.insert(s.end(), leg.begin(), leg.end());
  for (double& v : s) v *= M_PI / 180.0;
  return s;
}

std::vector<Eigen::Vector3d> corners(double x_front, double x_rear, double y_left, double y_right,
                                     double z) {
  return {{x_front, y_left, z}, {x_front, y_right, z}, {x_rear, y_left, z}, {x_rear, y_right, z}};
}

}  // namespace

std::string icubUrdf() {
  const char* env = std::getenv("OCELOT_ICUB_URDF");
  const std::string path =
      env ? env : std::string(OCELOT_SOURCE_DIR) + "/../shared/robots/iCubGazeboV2_5/model.urdf";
  return std::filesystem::exists(path) ? path : "";
}

std::shared_ptr<walking::RobotResource> makeRobot(const std::string& which,
                                                  const Eigen::Vector3d& guess_translation) {
  auto r = std::make_shared<walking::RobotResource>();
  robot::ModelOptions o;
  o.joints = kJoints;
  std::vector<double> posture;
  std::vector<Eigen::Vector3d> points;
  if (which == "lynx") {
    o.urdf_path = std::string(OCELOT_SOURCE_DIR) + "/robots/lynx/model.urdf";
    posture = lynxPosture();
    points = corners(0.08, -0.08, 0.04, -0.04, 0.0);
  } else {
    o.urdf_path = icubUrdf();
    if (o.urdf_path.empty()) throw ConfigError("test_robot: the iCub URDF is not available");
    o.base_link = "root_link";
    posture = icubPosture();
    points = corners(0.1265, -0.0635, 0.041, -0.049, -0.01);
  }
  r->model = robot::loadModel(o);
  r->urdf_path = o.urdf_path;
  for (const auto& [name, frame] :
       {std::pair<std::string, std::string>{"left", "l_sole"}, {"right", "r_sole"}}) {
    walking::Foot f;
    f.name = name;
    f.frame = frame;
    f.frame_index = r->model->frameIndex(frame);
    f.points = points;
    r->feet.push_back(f);
  }
  const robot::Model& m = *r->model;
  Eigen::VectorXd q = Eigen::VectorXd::Zero(m.nq());
  q[3] = 1.0;
  for (size_t j = 0; j < posture.size(); ++j) q[7 + j] = posture[j];
  robot::Data data(m);
  robot::computeKinematics(m, data, q);
  // Rotate the base so that the left sole frame is the world frame (level soles, x along
  // world x); both postures are left-right symmetric, so the right sole is level too.
  const Eigen::Matrix3d Rs = robot::frameRotation(m, data, r->feet[0].frame_index);
  const Eigen::Quaterniond rho(Eigen::Matrix3d(Rs.transpose()));
  q[3] = rho.w();
  q[4] = rho.x();
  q[5] = rho.y();
  q[6] = rho.z();
  robot::computeKinematics(m, data, q);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double lowest = 1e9;
  int n = 0;
  for (const auto& f : r->feet)
    for (const auto& p : f.points) {
      const Eigen::Vector3d w = robot::framePosition(m, data, f.frame_index, p);
      mean += w;
      lowest = std::min(lowest, w.z());
      ++n;
    }
  mean /= n;
  q[0] -= mean.x();
  q[1] -= mean.y();
  q[2] -= lowest;
  r->initial_q = q;
  r->guess_translation = guess_translation;
  return r;
}

PluginRegistry& registry() {
  static PluginRegistry* reg = [] {
    auto* r = new PluginRegistry;
    r->loadAll();
    PluginClass cls;
    cls.kind = PluginKind::Robot;
    cls.name = "test_robot";
    cls.description = "test-only robot resource (walking_contacts tests)";
    cls.schema = Schema()
                     .withDefault("model", ParamType::String, "lynx", "lynx or icub")
                     .choices({"lynx", "icub"})
                     .withDefault("guess_translation", ParamType::DoubleList, "[0, 0, 0]",
                                  "translation of the initial guess at knots >= 1 [m]")
                     .size(3);
    cls.resource = [](const BuildContext&, const Params& p) -> std::shared_ptr<Resource> {
      const std::vector<double> t = p.getDoubles("guess_translation");
      return makeRobot(p.getString("model"), Eigen::Vector3d(t[0], t[1], t[2]));
    };
    r->add(cls);
    return r;
  }();
  return *reg;
}

Setup buildProblem(const std::string& sections, int intervals, const std::string& robot) {
  const std::string text = "horizon: {intervals: " + std::to_string(intervals) +
                           ", dt: 0.1}\n"
                           "robot: " +
                           robot + "\n" + sections +
                           "integrator: {plugin: trapezoidal}\n"
                           "transcription: {plugin: multiple_shooting}\n"
                           "solver: {plugin: ipopt}\n";
  Config c = parseConfig(text, "test.yaml", OCELOT_SOURCE_DIR);
  return buildSetup(c, registry());
}

FoundFunction findFunction(const OcpProblem& problem, const std::string& name) {
  FoundFunction out;
  for (const auto& t : problem.dynamics_terms)
    if (t.term.function->name() == name) {
      out.bound = BoundFunction::bind(t.term.function, problem.layout, t.owner);
      out.dynamics = &t;
      return out;
    }
  for (const auto& t : problem.constraints)
    if (t.term.function->name() == name) {
      out.bound = BoundFunction::bind(t.term.function, problem.layout, t.owner);
      out.constraint = &t;
      return out;
    }
  throw Error("no function named '" + name + "'");
}

std::vector<double> gather(const BoundFunction& f, const std::vector<double>& z) {
  std::vector<double> local(f.inputSize());
  f.gather(z.data(), local.data());
  return local;
}

void setVariable(const OcpProblem& problem, std::vector<double>& z, const std::string& name,
                 const Eigen::Vector3d& v) {
  const int o = problem.layout.get(name).offset;
  for (int i = 0; i < 3; ++i) z[o + i] = v[i];
}

std::vector<double> evaluate(const KnotFunction& f, const std::vector<double>& zlocal) {
  auto data = f.createData();
  std::vector<double> out(f.outputSize());
  f.evaluate(zlocal.data(), KnotContext(), data.get(), out.data());
  return out;
}

CheckReport check(const BoundFunction& b, const std::vector<double>& zlocal, uint64_t seed,
                  double sample_scale, const std::string& what) {
  CheckOptions opt;
  opt.seed = seed;
  opt.sample_scale = sample_scale;
  // The contact rows vary on the scale 1 / k_h = 3 mm: their fourth derivative in p is about
  // k_h^4 (K_f f_n + M_f) ~ 7e13 at f_n ~ 40 N. The checker differentiates the gradient with
  // a step sqrt(step) 1e-2; step 1e-8 makes that 1e-6 and the truncation error
  // (1e-6)^2 / 6 * 7e13 ~ 10, well within 1e-4 of Hessian entries ~ k_h^2 K_f f_n ~ 1e8.
  // Rounding noise (100 eps |f| / step) is discounted by the checker itself.
  opt.step = 1e-8;
  const KnotFunction& f = *b.function;
  std::cout << "derivative check of '" << f.name() << "' (" << what << "), seed " << seed
            << ", sample scale " << sample_scale << ", step " << opt.step << "\n";
  return checkFunction(f, b.input_names, b.owner, zlocal, KnotContext(), opt);
}

bool transcriptionJacobianConsistent(SparseNlp& nlp, std::string& first_mismatch) {
  const NlpStructure& st = nlp.structure();
  std::vector<double> x(st.num_variables), J(st.jac_rows.size()), gp(st.num_constraints),
      gm(st.num_constraints);
  nlp.initialGuess(x.data());
  nlp.jacobian(x.data(), J.data());
  std::vector<std::vector<std::pair<int, double>>> columns(st.num_variables);
  for (size_t k = 0; k < J.size(); ++k) columns[st.jac_cols[k]].emplace_back(st.jac_rows[k], J[k]);
  for (int j = 0; j < st.num_variables; ++j) {
    const double h = 1e-7 * std::max(1.0, std::abs(x[j]));
    std::vector<double> xp = x, xm = x;
    xp[j] += h;
    xm[j] -= h;
    nlp.constraints(xp.data(), gp.data());
    nlp.constraints(xm.data(), gm.data());
    std::vector<double> analytic(st.num_constraints, 0.0);
    for (const auto& [row, v] : columns[j]) analytic[row] += v;
    for (int i = 0; i < st.num_constraints; ++i) {
      const double fd = (gp[i] - gm[i]) / (2 * h);
      if (std::abs(fd - analytic[i]) > 1e-3 * std::max(1.0, std::abs(fd))) {
        first_mismatch = nlp.constraintName(i) + " / " + nlp.variableName(j) + ": " +
                         std::to_string(analytic[i]) + " vs " + std::to_string(fd);
        return false;
      }
    }
  }
  return true;
}

uint64_t testSeed() {
  const char* env = std::getenv("OCELOT_TEST_SEED");
  return env ? std::strtoull(env, nullptr, 10) : 20261215ULL;
}

void expectErrorContaining(const std::function<void()>& f,
                           std::initializer_list<std::string> parts) {
  try {
    f();
  } catch (const std::exception& e) {
    const std::string msg = e.what();
    for (const auto& p : parts)
      EXPECT_NE(msg.find(p), std::string::npos) << "message lacks '" << p << "':\n" << msg;
    return;
  }
  ADD_FAILURE() << "no exception thrown";
}

}  // namespace ocelot::test
