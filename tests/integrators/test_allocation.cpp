// No heap allocation in defect / defectJacobian / defectHessian after
// createData(). This binary interposes malloc and friends (operator new calls
// malloc), so allocations inside the plugin modules and in SUNDIALS are counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cstddef>
#include <cstdlib>
#include <random>

#include "../common/malloc_interposer.hpp"
#include "integrator_support.hpp"
#include "mock_dynamics.hpp"

using ocelot::test::g_allocations;
using ocelot::test::g_counting;

namespace ocelot::test {
namespace {

// Counts allocations while alive.
class AllocationCounter {
 public:
  AllocationCounter() {
    g_allocations = 0;
    g_counting = true;
  }
  ~AllocationCounter() { g_counting = false; }
  long count() const { return g_allocations.load(); }
};

TEST(Allocation, TheCounterSeesAllocations) {
  long n = 0;
  {
    AllocationCounter counter;
    auto* v = new std::vector<double>(100);
    delete v;
    n = counter.count();
  }
  EXPECT_GE(n, 2);
}

void checkNoAllocation(const std::string& name, const std::string& params,
                       const ContinuousDynamics& dyn, bool warm_up) {
  SCOPED_TRACE(name + " " + params);
  auto integ = makeIntegrator(name, params);
  integ->setup(dyn);
  const IntervalLayout& L = integ->intervalLayout();
  std::mt19937_64 rng(testSeed());
  std::vector<std::vector<double>> points;
  for (int i = 0; i < 3; ++i) points.push_back(randomInterval(L, rng));
  std::vector<double> d(L.nx), jac(integ->defectJacobianSparsity().nnz()),
      hes(integ->defectHessianSparsity().nnz()), lambda(L.nx, 0.5);
  const IntervalContext ctx = intervalContext(0.2, 0.1);
  auto data = integ->createData();
  auto evaluate = [&](const std::vector<double>& w) {
    integ->defect(w.data(), ctx, *data, d.data());
    integ->defectJacobian(w.data(), ctx, *data, jac.data());
    if (integ->providesExactHessian())
      integ->defectHessian(w.data(), ctx, *data, lambda.data(), hes.data());
  };
  if (warm_up) evaluate(points[0]);
  long n = 0;
  {
    AllocationCounter counter;
    for (const auto& w : points) evaluate(w);
    n = counter.count();
  }
  EXPECT_EQ(n, 0) << "allocations in 3 x (defect, defectJacobian"
                  << (integ->providesExactHessian() ? ", defectHessian" : "") << ")";
}

TEST(Allocation, StageIntegratorsAllocateNothingAfterCreateData) {
  const ChainDynamics small(5, 2, 1), walking(87, 78, 2);
  for (const std::string& name : integratorNames()) {
    if (name == "cvodes") continue;
    checkNoAllocation(name, "{}", small, false);
    checkNoAllocation(name, "{}", walking, false);
    checkNoAllocation(name, "{}", *walkingLike(), false);
  }
}

#ifdef OCELOT_TEST_HAVE_CVODES
// CVODES memory is reused across calls: with the dense solver nothing is allocated
// at all; KLU allocates its symbolic analysis and factors in the first call only.
TEST(Allocation, CvodesReusesItsMemory) {
  const ChainDynamics small(5, 2, 1), walking(87, 78, 2);
  checkNoAllocation("cvodes", "{linear_solver: dense}", small, false);
  checkNoAllocation("cvodes", "{linear_solver: dense, method: adams}", small, false);
  checkNoAllocation("cvodes", "{linear_solver: sparse}", walking, true);
  checkNoAllocation("cvodes", "{linear_solver: dense, sensitivity_method: simultaneous}", small,
                    false);
}
#endif

}  // namespace
}  // namespace ocelot::test
