// Evaluation never allocates (counted with a replaced global operator new; this file is its
// own executable so the replacement affects nothing else), and distinct Data objects can be
// used from different threads.
#include <atomic>
#include <cstdlib>
#include <new>
#include <thread>

#include "test_support.hpp"

namespace {
std::atomic<bool> g_counting{false};
std::atomic<long> g_allocations{0};

void* allocate(std::size_t size) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  if (void* p = std::malloc(size ? size : 1)) return p;
  throw std::bad_alloc();
}
void* allocateAligned(std::size_t size, std::align_val_t align) {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
  const std::size_t a = static_cast<std::size_t>(align);
  if (void* p = std::aligned_alloc(a, (size + a - 1) / a * a)) return p;
  throw std::bad_alloc();
}
}  // namespace

void* operator new(std::size_t size) {
  return allocate(size);
}
void* operator new[](std::size_t size) {
  return allocate(size);
}
void* operator new(std::size_t size, std::align_val_t a) {
  return allocateAligned(size, a);
}
void* operator new[](std::size_t size, std::align_val_t a) {
  return allocateAligned(size, a);
}
void operator delete(void* p) noexcept {
  std::free(p);
}
void operator delete[](void* p) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete(void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept {
  std::free(p);
}

namespace ocelot::robot::test {
namespace {

using Eigen::MatrixXd;
using Eigen::Vector3d;
using Eigen::VectorXd;

/// Output buffers of one full evaluation (allocated before counting starts).
struct Buffers {
  explicit Buffers(const Model& m)
      : J3(3, m.nq()),
        J9(9, m.nq()),
        Jh(6, m.nq() + m.nv()),
        H(m.nq(), m.nq()),
        Hh(m.nq() + m.nv(), m.nq() + m.nv()),
        cmm(6, m.nv()),
        h(6),
        l3(3),
        l6(6),
        l9(9) {
    l3.setConstant(0.3);
    l6.setConstant(-0.2);
    l9.setConstant(0.1);
  }
  MatrixXd J3, J9, Jh, H, Hh, cmm;
  VectorXd h, l3, l6, l9;
};

/// Everything the library evaluates per knot; returns a checksum of the results.
double evaluateAll(const Model& m, Data& d, const VectorXd& q, const VectorXd& nu, FrameIndex a,
                   FrameIndex b, Buffers& o) {
  double sum = 0.0;
  computeKinematics(m, d, q);
  computeCentroidal(m, d);
  computeMomentum(m, d, nu);
  const Vector3d p(0.01, 0.02, -0.03);
  sum += framePosition(m, d, a, p).sum() + frameRotation(m, d, a).sum();
  framePositionJacobian(m, d, a, p, o.J3);
  sum += o.J3.sum();
  framePositionHessian(m, d, a, p, o.l3, o.H);
  sum += o.H.sum();
  frameRotationJacobian(m, d, a, o.J9);
  sum += o.J9.sum();
  frameRotationHessian(m, d, a, o.l9, o.H);
  sum += o.H.sum();
  sum += relativePosition(m, d, a, p, b).sum() + relativeRotation(m, d, a, b).sum();
  relativePositionJacobian(m, d, a, p, b, o.J3);
  sum += o.J3.sum();
  relativePositionHessian(m, d, a, p, b, o.l3, o.H);
  sum += o.H.sum();
  relativeRotationJacobian(m, d, a, b, o.J9);
  sum += o.J9.sum();
  relativeRotationHessian(m, d, a, b, o.l9, o.H);
  sum += o.H.sum();
  sum += centerOfMass(m, d).sum();
  centerOfMassJacobian(m, d, o.J3);
  sum += o.J3.sum();
  centerOfMassHessian(m, d, o.l3, o.H);
  sum += o.H.sum();
  centroidalMomentumMatrix(m, d, o.cmm);
  centroidalMomentum(m, d, o.h);
  centroidalMomentumJacobian(m, d, o.Jh);
  centroidalMomentumHessian(m, d, o.l6, o.Hh);
  return sum + o.cmm.sum() + o.h.sum() + o.Jh.sum() + o.Hh.sum();
}

std::shared_ptr<const Model> testModel() {
  const ModelOptions o = icubOptions();
  return fileExists(o.urdf_path) ? loadModel(o) : loadModel(branchyOptions());
}

std::pair<FrameIndex, FrameIndex> testFrames(const Model& m) {
  if (m.hasFrame("l_sole")) return {m.frameIndex("l_sole"), m.frameIndex("r_sole")};
  return {m.frameIndex("sole"), m.frameIndex("arm_tip")};
}

TEST(Allocation, EvaluationDoesNotAllocate) {
  const auto model = testModel();
  Data data(*model);
  Buffers buffers(*model);
  SeededRng rng;
  const VectorXd q = rng.configuration(*model);
  const VectorXd nu = rng.uniformVector(model->nv(), -1, 1);
  const auto [a, b] = testFrames(*model);
  evaluateAll(*model, data, q, nu, a, b, buffers);  // warm-up
  g_allocations = 0;
  g_counting = true;
  const double sum = evaluateAll(*model, data, q, nu, a, b, buffers);
  g_counting = false;
  EXPECT_EQ(g_allocations.load(), 0)
      << "heap allocations during evaluation (checksum " << sum << ")";
  // Sanity: the counter does see allocations.
  g_counting = true;
  {
    auto* v = new std::vector<double>(10);
    delete v;
  }
  g_counting = false;
  EXPECT_GE(g_allocations.load(), 1);
}

TEST(Threads, DistinctDataGiveTheSerialResults) {
  const auto model = testModel();
  SeededRng rng;
  const auto [a, b] = testFrames(*model);
  constexpr int kThreads = 2, kIterations = 50;
  std::vector<VectorXd> qs, nus;
  for (int i = 0; i < kThreads * kIterations; ++i) {
    qs.push_back(rng.configuration(*model));
    nus.push_back(rng.uniformVector(model->nv(), -1, 1));
  }
  std::vector<double> serial(qs.size()), parallel(qs.size());
  {
    Data data(*model);
    Buffers buffers(*model);
    for (std::size_t i = 0; i < qs.size(); ++i)
      serial[i] = evaluateAll(*model, data, qs[i], nus[i], a, b, buffers);
  }
  std::vector<std::thread> threads;
  for (int t = 0; t < kThreads; ++t) {
    threads.emplace_back([&, t] {
      Data data(*model);
      Buffers buffers(*model);
      for (std::size_t i = t; i < qs.size(); i += kThreads)
        parallel[i] = evaluateAll(*model, data, qs[i], nus[i], a, b, buffers);
    });
  }
  for (auto& th : threads) th.join();
  for (std::size_t i = 0; i < qs.size(); ++i) EXPECT_EQ(serial[i], parallel[i]) << i;
}

}  // namespace
}  // namespace ocelot::robot::test
