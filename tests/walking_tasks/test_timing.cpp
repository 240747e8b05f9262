// Per-knot jacobian + hessian time of every task, on lynx and on iCub (printed, never
// asserted); the assertion is that repeated calls give the same derivatives.
#include <cmath>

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

// No wall-clock bound in a test (the host's load decides it). Instead: with one
// FunctionData, the derivatives at z after a call at another point equal the first
// ones, so no cache keeps a stale point.
void expectRepeatableDerivatives(const OcpProblem& p, const KnotFunction& f,
                                 const std::vector<double>& z) {
  const std::vector<double> a = localInputs(p, f, z);
  std::vector<double> b = a;
  for (size_t i = 0; i < b.size(); ++i) b[i] += 1e-3 * std::cos(2.0 + i);
  auto data = f.createData();
  KnotContext ctx;
  ctx.t_rel = 0.3;
  const double w = 1.0;
  auto derivatives = [&](const std::vector<double>& x) {
    std::vector<double> d(f.jacobianSparsity().nnz() + f.hessianSparsity().nnz());
    f.jacobian(x.data(), ctx, data.get(), d.data());
    f.hessian(x.data(), ctx, data.get(), &w, d.data() + f.jacobianSparsity().nnz());
    return d;
  };
  const std::vector<double> first = derivatives(a);
  derivatives(b);
  EXPECT_EQ(derivatives(a), first) << f.name();
}

void timeEveryTask(const std::string& model) {
  ocelot::Setup s = build(problemYaml(model, kEveryTask));
  // A generic point: the standing knot with every variable perturbed.
  Knot k = standingKnot(s);
  for (size_t i = 0; i < k.z.size(); ++i) k.z[i] += 0.01 * std::sin(1.0 + 3.0 * i);
  double total = 0.0;
  for (const auto& c : s.problem->costs) {
    const double us = timeJacobianHessian(model + " " + c.owner, *s.problem, *c.term.function, k.z);
    expectRepeatableDerivatives(*s.problem, *c.term.function, k.z);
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
