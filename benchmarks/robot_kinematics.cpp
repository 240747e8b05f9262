// Per-knot cost of everything the walking planner evaluates on iCub (23 joints):
// 8 contact points (4 corners per sole), CoM, CMM nu (momentum), left-sole position and
// rotation relative to the right sole, sole and neck_2 rotations.
//   BM_PlannerKnotFirstOrder:  stages + values + Jacobians
//   BM_PlannerKnotSecondOrder: the multiplier-weighted Hessians of the same functions (the
//                              stages and first derivatives are not included)
// Model path: $OCELOT_ICUB_URDF or ../shared/robots/iCubGazeboV2_5/model.urdf relative to the
// source root.
#include <benchmark/benchmark.h>

#include <Eigen/Core>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <memory>
#include <ocelot/robot/model.hpp>
#include <string>
#include <vector>

namespace {

using namespace ocelot::robot;
using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

std::string icubPath() {
  if (const char* env = std::getenv("OCELOT_ICUB_URDF")) return env;
  return std::string(OCELOT_SOURCE_DIR) + "/../shared/robots/iCubGazeboV2_5/model.urdf";
}

struct Knot {
  std::shared_ptr<const Model> model;
  std::unique_ptr<Data> data;
  VectorXd q, nu;
  FrameIndex l_sole = 0, r_sole = 0, neck = 0;
  std::vector<Vector3d> corners;
  // Outputs.
  MatrixXd Jp, Jr, Jh, Hq, Hh;
  VectorXd h, l3, l6, l9;
  Vector3d sink = Vector3d::Zero();

  bool load(benchmark::State& state) {
    if (!std::ifstream(icubPath()).good()) {
      state.SkipWithError(("iCub model not found at " + icubPath()).c_str());
      return false;
    }
    ModelOptions o;
    o.urdf_path = icubPath();
    o.base_link = "root_link";
    o.joints = {"torso_pitch",     "torso_roll",     "torso_yaw",   "l_shoulder_pitch",
                "l_shoulder_roll", "l_shoulder_yaw", "l_elbow",     "r_shoulder_pitch",
                "r_shoulder_roll", "r_shoulder_yaw", "r_elbow",     "l_hip_pitch",
                "l_hip_roll",      "l_hip_yaw",      "l_knee",      "l_ankle_pitch",
                "l_ankle_roll",    "r_hip_pitch",    "r_hip_roll",  "r_hip_yaw",
                "r_knee",          "r_ankle_pitch",  "r_ankle_roll"};
    model = loadModel(o);
    data = std::make_unique<Data>(*model);
    l_sole = model->frameIndex("l_sole");
    r_sole = model->frameIndex("r_sole");
    neck = model->frameIndex("neck_2");
    for (double x : {0.1265, -0.0635})
      for (double y : {0.041, -0.049}) corners.emplace_back(x, y, -0.01);
    // Reference posture (degrees) of reference-settings.md, slightly rotated base.
    const std::vector<double> deg = {15,    0,      0,       -7,      22,     11,
                                     30,    -7,     22,      11,      30,     5.082,
                                     0.406, -0.131, -45.249, -26.454, -0.351, 5.082,
                                     0.406, -0.131, -45.249, -26.454, -0.351};
    const int nq = model->nq(), nv = model->nv();
    q = VectorXd::Zero(nq);
    q.head<3>() << 0.01, -0.02, 0.6;
    q.segment<4>(3) = Eigen::Vector4d(0.99, 0.05, -0.1, 0.08).normalized();
    for (int j = 0; j < 23; ++j) q[7 + j] = deg[j] * M_PI / 180.0;
    nu = VectorXd::LinSpaced(nv, -0.5, 0.5);
    Jp.resize(3, nq);
    Jr.resize(9, nq);
    Jh.resize(6, nq + nv);
    Hq.resize(nq, nq);
    Hh.resize(nq + nv, nq + nv);
    h.resize(6);
    l3 = VectorXd::Constant(3, 0.7);
    l6 = VectorXd::Constant(6, -0.3);
    l9 = VectorXd::Constant(9, 0.2);
    return true;
  }

  void stages() {
    computeKinematics(*model, *data, q);
    computeCentroidal(*model, *data);
    computeMomentum(*model, *data, nu);
  }

  void firstOrder() {
    stages();
    for (FrameIndex foot : {l_sole, r_sole}) {
      for (const Vector3d& c : corners) {
        sink += framePosition(*model, *data, foot, c);
        framePositionJacobian(*model, *data, foot, c, Jp);
      }
    }
    sink += centerOfMass(*model, *data);
    centerOfMassJacobian(*model, *data, Jp);
    centroidalMomentum(*model, *data, h);
    centroidalMomentumJacobian(*model, *data, Jh);
    sink += relativePosition(*model, *data, l_sole, Vector3d::Zero(), r_sole);
    relativePositionJacobian(*model, *data, l_sole, Vector3d::Zero(), r_sole, Jp);
    sink += relativeRotation(*model, *data, l_sole, r_sole).col(0);
    relativeRotationJacobian(*model, *data, l_sole, r_sole, Jr);
    for (FrameIndex f : {l_sole, r_sole, neck}) {
      sink += frameRotation(*model, *data, f).col(2);
      frameRotationJacobian(*model, *data, f, Jr);
    }
  }

  void secondOrder() {
    for (FrameIndex foot : {l_sole, r_sole})
      for (const Vector3d& c : corners) framePositionHessian(*model, *data, foot, c, l3, Hq);
    centerOfMassHessian(*model, *data, l3, Hq);
    centroidalMomentumHessian(*model, *data, l6, Hh);
    relativePositionHessian(*model, *data, l_sole, Vector3d::Zero(), r_sole, l3, Hq);
    relativeRotationHessian(*model, *data, l_sole, r_sole, l9, Hq);
    for (FrameIndex f : {l_sole, r_sole, neck}) frameRotationHessian(*model, *data, f, l9, Hq);
  }
};

void BM_PlannerKnotFirstOrder(benchmark::State& state) {
  Knot k;
  if (!k.load(state)) return;
  for (auto _ : state) {
    k.firstOrder();
    benchmark::DoNotOptimize(k.Jh.data());
    benchmark::DoNotOptimize(k.Jp.data());
    benchmark::ClobberMemory();
  }
  benchmark::DoNotOptimize(k.sink);
}
BENCHMARK(BM_PlannerKnotFirstOrder)->Unit(benchmark::kMicrosecond);

void BM_PlannerKnotSecondOrder(benchmark::State& state) {
  Knot k;
  if (!k.load(state)) return;
  k.firstOrder();
  for (auto _ : state) {
    k.secondOrder();
    benchmark::DoNotOptimize(k.Hh.data());
    benchmark::DoNotOptimize(k.Hq.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_PlannerKnotSecondOrder)->Unit(benchmark::kMicrosecond);

void BM_Stages(benchmark::State& state) {
  Knot k;
  if (!k.load(state)) return;
  for (auto _ : state) {
    k.stages();
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_Stages)->Unit(benchmark::kMicrosecond);

void BM_MomentumHessian(benchmark::State& state) {
  Knot k;
  if (!k.load(state)) return;
  k.stages();
  for (auto _ : state) {
    centroidalMomentumHessian(*k.model, *k.data, k.l6, k.Hh);
    benchmark::DoNotOptimize(k.Hh.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_MomentumHessian)->Unit(benchmark::kMicrosecond);

}  // namespace

BENCHMARK_MAIN();
