// No allocation in evaluate / jacobian / hessian after createData(), for every function of
// the walking_robot plugins. This binary interposes malloc and friends, so Eigen's heap
// temporaries (Eigen calls malloc directly) and operator new (which calls malloc) inside the
// dlopen-ed plugin are counted; it is its own executable so nothing else is affected.
#include <atomic>
#include <cstddef>

#include "../common/malloc_interposer.hpp"
#include "support.hpp"

using ocelot::test::g_allocations;
using ocelot::test::g_counting;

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
    // The counter works: a vector allocates.
    g_counting = true;
    std::vector<double> probe(5);
    g_counting = false;
    EXPECT_GT(g_allocations.load(), 0) << "malloc is not interposed";
    ++checked;
  }
  EXPECT_EQ(checked, 1 + 1 + 2 + 1 + 1 + 1 + 1 + 2);  // seven constraints (two feet) + two dynamics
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
