// No allocation in evaluate / jacobian / hessian after createData(), for every function of
// the walking_robot plugins (counted with a replaced global operator new; this file is its
// own executable so the replacement affects nothing else).
#include <atomic>
#include <cstdlib>
#include <new>

#include "support.hpp"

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

namespace walking_test {
namespace {

void expectNoAllocation(const std::string& robot) {
  Problem s = buildAll(robot);
  const std::vector<double>& z0 = s.problem->initial_guess[1];
  int checked = 0;
  for (const Fn& fn : allFunctions(s)) {
    auto data = fn.f->createData();
    std::vector<double> za = fn.local(z0), zb = za;
    for (size_t i = 0; i < zb.size(); ++i) zb[i] += 0.01 * static_cast<double>(i % 7);
    std::vector<double> out(fn.f->outputSize()), jac(fn.f->jacobianSparsity().nnz()),
        hes(fn.f->hessianSparsity().nnz()), w(fn.f->outputSize(), 0.3);
    g_allocations = 0;
    g_counting = true;
    for (const auto* z : {&za, &zb, &zb, &za}) {  // first calls, new points and repeated points
      fn.f->evaluate(z->data(), KnotContext{}, data.get(), out.data());
      fn.f->jacobian(z->data(), KnotContext{}, data.get(), jac.data());
      fn.f->hessian(z->data(), KnotContext{}, data.get(), w.data(), hes.data());
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << fn.f->name();
    ++checked;
  }
  EXPECT_EQ(checked, 1 + 1 + 2 + 1 + 1 + 1 + 2);  // six constraints (two feet) + two dynamics terms
}

TEST(WalkingRobotAllocation, NoneAfterCreateDataOnLynx) {
  expectNoAllocation(lynxRobotConfig());
}

TEST(WalkingRobotAllocation, NoneAfterCreateDataOnIcub) {
  SKIP_WITHOUT_ICUB();
  expectNoAllocation(icubRobot(kIcubFlatPosture));
}

}  // namespace
}  // namespace walking_test
