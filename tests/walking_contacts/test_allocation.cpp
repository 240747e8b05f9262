// No heap allocation in evaluate / jacobian / hessian after createData(), for
// every function of contact_points and centroidal_momentum, on a constant-frame
// surface and on the smooth step. The calls run on a fresh thread, so the
// automatic-differentiation scratch of that thread starts empty: createData()
// must size it. This binary interposes malloc (operator new and Eigen use it).
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <random>
#include <thread>

#include "../common/malloc_interposer.hpp"
#include "support.hpp"

using ocelot::test::g_allocations;
using ocelot::test::g_counting;

namespace ocelot::test {
namespace {

// Allocations made by `f` (counted on every thread while it runs).
template <class F>
long allocationsOf(F&& f) {
  g_allocations = 0;
  g_counting = true;
  f();
  g_counting = false;
  return g_allocations.load();
}

TEST(Allocation, TheCounterSeesAllocations) {
  const long n = allocationsOf([] {
    auto* v = new std::vector<double>(100);
    delete v;
  });
  EXPECT_GE(n, 1);
}

void expectNoAllocation(const std::string& resources) {
  SCOPED_TRACE(resources);
  ocelot::Setup s = buildProblem(
      resources + "dynamics: [{plugin: contact_points}, {plugin: centroidal_momentum}]\n");
  const OcpProblem& P = *s.problem;
  std::vector<KnotFunctionPtr> functions;
  for (const auto& t : P.dynamics_terms) functions.push_back(t.term.function);
  for (const auto& t : P.constraints) functions.push_back(t.term.function);
  ASSERT_EQ(functions.size(), 17u);
  std::mt19937_64 rng(testSeed());
  std::normal_distribution<double> N(0.0, 0.01);
  for (const KnotFunctionPtr& f : functions) {
    SCOPED_TRACE(f->name());
    const BoundFunction b = BoundFunction::bind(f, P.layout, "test");
    std::vector<std::vector<double>> points;
    for (int k = 0; k < 3; ++k) {
      std::vector<double> z = gather(b, P.initial_guess[1]);
      for (double& v : z) v += N(rng);
      points.push_back(z);
    }
    std::vector<double> out(f->outputSize()), w(f->outputSize(), 0.7),
        jac(f->jacobianSparsity().nnz()), hes(f->hessianSparsity().nnz());
    long count = -1;
    std::thread worker([&] {
      auto data = f->createData();
      count = allocationsOf([&] {
        for (const auto& z : points) {
          f->evaluate(z.data(), KnotContext(), data.get(), out.data());
          f->jacobian(z.data(), KnotContext(), data.get(), jac.data());
          f->hessian(z.data(), KnotContext(), data.get(), w.data(), hes.data());
        }
      });
    });
    worker.join();
    EXPECT_EQ(count, 0) << "allocations in 3 x (evaluate, jacobian, hessian)";
  }
}

TEST(Allocation, NoneAfterCreateDataOnFlatGround) {
  expectNoAllocation("");
}
TEST(Allocation, NoneAfterCreateDataOnTheSmoothStep) {
  expectNoAllocation(
      "resources: [{plugin: smooth_step, name: surface, height: 0.04, position: 0.3}]\n");
}

}  // namespace
}  // namespace ocelot::test
