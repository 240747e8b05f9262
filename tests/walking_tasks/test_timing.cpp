// Per-knot jacobian + hessian time of every task, on lynx and on iCub (printed; the
// only assertion is a generous upper bound that catches a pathological slowdown).
#include "task_test_support.hpp"

using namespace ocelot;
using namespace ocelot::walking;
using namespace ocelot::walking::test;

namespace {

const char* kEveryTask =
    "  - {plugin: contact_centroid}\n"
    "  - {plugin: com_velocity}\n"
    "  - {plugin: frame_orientation}\n"
    "  - {plugin: force_regularization}\n"
    "  - {plugin: joint_regularization}\n"
    "  - {plugin: swing_height}\n"
    "  - {plugin: foot_yaw}\n"
    "  - {plugin: point_velocity_control}\n"
    "  - {plugin: base_angular_velocity}\n";

void timeEveryTask(const std::string& model) {
  ocelot::Setup s = build(problemYaml(model, kEveryTask));
  // A generic point: the standing knot with every variable perturbed.
  Knot k = standingKnot(s);
  for (size_t i = 0; i < k.z.size(); ++i) k.z[i] += 0.01 * std::sin(1.0 + 3.0 * i);
  double total = 0.0;
  for (const auto& c : s.problem->costs) {
    const double us = timeJacobianHessian(model + " " + c.owner, *s.problem, *c.term.function, k.z);
    EXPECT_LT(us, 1000.0) << c.owner;
    total += us;
  }
  std::printf("[ timing   ] %-28s jacobian+hessian per knot: %8.2f us (all tasks)\n",
              (model + " total").c_str(), total);
}

}  // namespace

TEST(Timing, EveryTaskPerKnotLynx) {
  timeEveryTask("lynx");
}

TEST(Timing, EveryTaskPerKnotIcub) {
  if (!haveIcub()) GTEST_SKIP() << "iCub model not found at " << icubPath();
  timeEveryTask("icub");
}
