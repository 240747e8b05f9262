// No heap allocation in evaluate / jacobian / hessian of any task after
// createData(). This binary interposes malloc and friends (operator new calls
// malloc), so allocations inside the plugin module and the robot library count.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstddef>
#include <cstdlib>

#include "../common/malloc_interposer.hpp"
#include "task_test_support.hpp"

using ocelot::test::g_allocations;
using ocelot::test::g_counting;

using namespace ocelot;
using namespace ocelot::walking::test;

namespace {

void expectNoAllocation(const std::string& model, const std::string& extra_costs = "",
                        const std::string& resources = "") {
  const std::string costs =
      "  - {plugin: contact_centroid}\n  - {plugin: com_velocity}\n"
      "  - {plugin: frame_orientation}\n  - {plugin: force_regularization}\n"
      "  - {plugin: joint_regularization}\n  - {plugin: swing_height}\n"
      "  - {plugin: foot_yaw}\n  - {plugin: point_velocity_control}\n"
      "  - {plugin: base_angular_velocity}\n" +
      extra_costs;
  ocelot::Setup s = build(problemYaml(model, costs, resources));
  Knot k = standingKnot(s);
  for (size_t i = 0; i < k.z.size(); ++i) k.z[i] += 0.01 * std::sin(2.0 + 5.0 * i);
  for (const auto& c : s.problem->costs) {
    const KnotFunction& f = *c.term.function;
    std::vector<double> x = localInputs(*s.problem, f, k.z);
    std::vector<double> jv(f.jacobianSparsity().nnz()), hv(f.hessianSparsity().nnz());
    auto data = f.createData();
    KnotContext ctx;
    ctx.t_rel = 0.4;
    const double w = 2.0;
    double v = 0.0;
    g_allocations = 0;
    g_counting = true;
    for (int rep = 0; rep < 3; ++rep) {
      x[rep % x.size()] += 1e-3;
      f.evaluate(x.data(), ctx, data.get(), &v);
      f.jacobian(x.data(), ctx, data.get(), jv.data());
      f.hessian(x.data(), ctx, data.get(), &w, hv.data());
    }
    g_counting = false;
    EXPECT_EQ(g_allocations.load(), 0) << model << " " << c.owner;
  }
}

}  // namespace

TEST(Allocation, TheCounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  auto* v = new std::vector<double>(100);
  g_counting = false;
  delete v;
  EXPECT_GE(g_allocations.load(), 2);
}

TEST(Allocation, NoTaskAllocatesAfterCreateDataLynx) {
  expectNoAllocation("lynx", "  - {plugin: swing_height, name: above, surface: bumpy}\n",
                     "resources:\n  - {plugin: test_surface, name: bumpy, amplitude: 0.02}\n");
}

TEST(Allocation, NoTaskAllocatesAfterCreateDataIcub) {
  if (!haveIcub()) GTEST_SKIP() << "iCub model not found at " << icubPath();
  expectNoAllocation("icub");
}
