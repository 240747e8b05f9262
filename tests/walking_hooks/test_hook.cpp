// The walking_steps hook, driven through a fake MpcContext with synthetic executed
// knots, and its configuration errors.
#include <gtest/gtest.h>

#include <Eigen/Core>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "ocelot/config.hpp"
#include "ocelot/error.hpp"
#include "ocelot/mpc.hpp"
#include "ocelot/walking/resources.hpp"
#include "ocelot/walking/variables.hpp"

using namespace ocelot;
using namespace ocelot::walking;

namespace {

PluginRegistry& registry() {
  static PluginRegistry* r = [] {
    auto* reg = new PluginRegistry;
    reg->loadAll();
    return reg;
  }();
  return *r;
}

const char* kLynx = R"(horizon: {intervals: 2, dt: 0.1}
robot:
  plugin: urdf_robot
  urdf: $DATA/robots/lynx/model.urdf
  joints: [l_hip_pitch, l_knee, l_ankle_pitch, r_hip_pitch, r_knee, r_ankle_pitch]
  angle_unit: rad
  initial_posture: {l_hip_pitch: 0.3, l_knee: -0.6, l_ankle_pitch: 0.3,
                    r_hip_pitch: 0.3, r_knee: -0.6, r_ankle_pitch: 0.3}
  feet:
    left: {frame: l_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}
    right: {frame: r_sole, rectangle: {x: [0.08, -0.08], y: [0.04, -0.04], z: 0}}
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
)";

std::string expand(std::string text) {
  const std::string key = "$DATA";
  for (size_t at; (at = text.find(key)) != std::string::npos;)
    text.replace(at, key.size(), OCELOT_SOURCE_DIR);
  return text;
}

ocelot::Setup build(const std::string& sections,
                    const std::string& hook = "{plugin: walking_steps}") {
  Config c = parseConfig(expand(std::string(kLynx) + sections + "hooks: [" + hook + "]\n"),
                         "walking_steps test", OCELOT_SOURCE_DIR);
  return buildSetup(c, registry());
}

const char* kProblem =
    "dynamics: [{plugin: contact_points}]\n"
    "costs: [{plugin: contact_centroid, name: centroid}]\n";

// An MpcContext around a real problem and NLP whose solution the test writes knot
// by knot, recording what the hook sets and publishes.
class FakeContext final : public MpcContext {
 public:
  explicit FakeContext(ocelot::Setup& s) : setup_(s), nlp_(s.transcription->transcribe(s.problem)) {
    x_.assign(nlp_->structure().num_variables, 0.0);
    // Where each entry of each knot vector lives in x (probed through knotVector).
    const int nz = s.problem->layout.knotSize();
    where_.assign(nlp_->numKnots(), std::vector<int>(nz, -1));
    std::vector<double> e(x_.size(), 0.0), z(nz);
    for (size_t j = 0; j < x_.size(); ++j) {
      e[j] = 1.0;
      for (int k = 0; k < nlp_->numKnots(); ++k) {
        nlp_->knotVector(e.data(), k, z.data());
        for (int i = 0; i < nz; ++i)
          if (z[i] == 1.0) where_[k][i] = static_cast<int>(j);
      }
      e[j] = 0.0;
    }
  }

  const OcpProblem& problem() const override { return *setup_.problem; }
  TranscribedNlp& nlp() override { return *nlp_; }
  const std::vector<double>& solution() const override { return x_; }
  double time() const override { return time_; }
  int iteration() const override { return iteration_; }
  void setParameter(const std::string& instance, const std::string& parameter,
                    const std::vector<double>& value) override {
    setup_.problem->component(instance).setRuntimeParameter(parameter, value);
    ++sets;
  }
  std::vector<double> parameter(const std::string& instance,
                                const std::string& parameter) const override {
    return setup_.problem->component(instance).runtimeParameter(parameter);
  }
  void publish(const std::string& key, const std::string& json_value) override {
    published_[key] = json_value;
  }
  std::vector<std::pair<std::string, std::string>> published() const override {
    return {published_.begin(), published_.end()};
  }
  std::string publishedValue(const std::string& key) const {
    auto it = published_.find(key);
    return it == published_.end() ? "<not published>" : it->second;
  }

  void setKnot(int k, const std::vector<double>& z) {
    for (size_t i = 0; i < z.size(); ++i) {
      ASSERT_GE(where_[k][i], 0) << "knot " << k << " entry " << i;
      x_[where_[k][i]] = z[i];
    }
  }
  // Iteration `it` starting at t, applying `apply` knots (as runMpc sets them).
  void begin(int it, double t, int apply) {
    iteration_ = it;
    nlp_->setStartTime(t);
    time_ = t + apply * setup_.problem->horizon.dt;
  }
  MpcIterationRecord record(double t) const {
    MpcIterationRecord r;
    r.index = iteration_;
    r.t = t;
    r.status = SolveStatus::Success;
    return r;
  }

  int sets = 0;

 private:
  ocelot::Setup& setup_;
  std::unique_ptr<TranscribedNlp> nlp_;
  std::vector<double> x_;
  std::vector<std::vector<int>> where_;
  double time_ = 0.0;
  int iteration_ = 0;
  std::map<std::string, std::string> published_;
};

// Knot vectors of a walk: both feet down, each point carrying an eighth of the
// weight, except where a foot is lifted (5 cm up, no force). Feet: left at y = +0.1,
// right at y = -0.1; `offset[foot]` moves a foot.
struct Walk {
  Walk(const ocelot::Setup& s) : layout(s.problem->layout) {
    robot = s.resources.get<RobotResource>("robot", "test");
    weight = robot->weight();
  }
  std::vector<double> knot(const Eigen::Vector3d offset[2], int lifted = -1) const {
    std::vector<double> z(layout.knotSize(), 0.0);
    for (int f = 0; f < 2; ++f) {
      const Foot& foot = robot->feet[f];
      const double y = foot.name == "left" ? 0.1 : -0.1;
      for (int i = 0; i < static_cast<int>(foot.points.size()); ++i) {
        Eigen::Vector3d p(i < 2 ? 0.08 : -0.08, y + (i % 2 ? -0.04 : 0.04), 0.0);
        p += offset[f];
        double force = weight / 8;
        if (f == lifted) {
          p.z() += 0.05;
          force = 0;
        }
        const int po = layout.get(pointPosition(foot.name, i)).offset;
        const int fo = layout.get(pointForce(foot.name, i)).offset;
        for (int a = 0; a < 3; ++a) z[po + a] = p[a];
        z[fo + 2] = force;
      }
    }
    return z;
  }
  // 12 knots, dt 0.1: the second foot (right) lifted at knots 2-4, down 0.2 m ahead
  // from 5; the first (left) lifted at 7-9, down 0.2 m ahead from 10.
  std::vector<std::vector<double>> twoSteps(const Eigen::Vector3d& ahead) const {
    std::vector<std::vector<double>> knots;
    const int right = robot->feet[0].name == "right" ? 0 : 1, left = 1 - right;
    for (int k = 0; k < 12; ++k) {
      Eigen::Vector3d offset[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
      int lifted = -1;
      if (k >= 2 && k <= 4) {
        lifted = right;
        offset[right] = 0.5 * ahead;
      }
      if (k >= 5) offset[right] = ahead;
      if (k >= 7 && k <= 9) {
        lifted = left;
        offset[left] = 0.5 * ahead;
      }
      if (k >= 10) offset[left] = ahead;
      knots.push_back(knot(offset, lifted));
    }
    return knots;
  }
  // Knots the hook must not see: both feet high in the air.
  std::vector<double> garbage() const {
    std::vector<double> z(layout.knotSize(), 0.0);
    for (const Foot& foot : robot->feet)
      for (int i = 0; i < static_cast<int>(foot.points.size()); ++i)
        z[layout.get(pointPosition(foot.name, i)).offset + 2] = 0.3;
    return z;
  }

  const VariableLayout& layout;
  std::shared_ptr<RobotResource> robot;
  double weight = 0;
};

std::string configError(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  } catch (const std::exception& e) {
    return std::string("not a ConfigError: ") + e.what();
  }
  return "no error";
}

}  // namespace

TEST(WalkingStepsHook, MovesTheCentroidReferenceAtEachTouchDownAndPublishesSteps) {
  ocelot::Setup s = build(kProblem, "{plugin: walking_steps, advance: 0.1}");
  ASSERT_EQ(s.hooks.size(), 1u);
  MpcHook& hook = *s.hooks[0];
  FakeContext ctx(s);
  Walk walk(s);
  const std::vector<double> start = ctx.parameter("centroid", "reference");
  ASSERT_EQ(start.size(), 3u);

  hook.onStart(ctx);
  EXPECT_EQ(ctx.publishedValue("steps"), "[]");
  EXPECT_EQ(hook.progress(), "steps 0");

  const auto knots = walk.twoSteps(Eigen::Vector3d(0.2, 0, 0));
  for (int it = 0; it < static_cast<int>(knots.size()); ++it) {
    const double t = 0.1 * it;
    ctx.begin(it, t, 1);
    ctx.setKnot(0, knots[it]);
    ctx.setKnot(1, walk.garbage());
    ctx.setKnot(2, walk.garbage());
    hook.onIteration(ctx, ctx.record(t));
    const std::vector<double> ref = ctx.parameter("centroid", "reference");
    const double moved = it < 5 ? 0.0 : (it < 10 ? 0.1 : 0.2);
    EXPECT_NEAR(ref[0], start[0] + moved, 1e-12) << "iteration " << it;
    EXPECT_NEAR(ref[1], start[1], 1e-12) << "iteration " << it;
    EXPECT_NEAR(ref[2], start[2], 1e-12) << "iteration " << it;
    EXPECT_EQ(hook.progress(), "steps " + std::to_string(it < 5 ? 0 : (it < 10 ? 1 : 2)));
    if (it == 5) {
      EXPECT_EQ(ctx.publishedValue("steps"),
                "[{\"foot\": \"right\", \"liftoff_time\": 0.1, \"touchdown_time\": 0.5, "
                "\"advance_m\": 0.2}]");
    }
  }
  EXPECT_EQ(ctx.sets, 2);
  EXPECT_EQ(ctx.publishedValue("steps"),
            "[{\"foot\": \"right\", \"liftoff_time\": 0.1, \"touchdown_time\": 0.5, "
            "\"advance_m\": 0.2}, {\"foot\": \"left\", \"liftoff_time\": 0.6, "
            "\"touchdown_time\": 1, \"advance_m\": 0.2}]");
}

TEST(WalkingStepsHook, FeedsEveryAppliedKnot) {
  // Two knots applied per iteration: the lift-off and touch-down knots are found
  // whether they are the first or the second knot of an iteration.
  ocelot::Setup s = build(kProblem);
  MpcHook& hook = *s.hooks[0];
  FakeContext ctx(s);
  Walk walk(s);
  const std::vector<double> start = ctx.parameter("centroid", "reference");
  hook.onStart(ctx);
  const auto knots = walk.twoSteps(Eigen::Vector3d(0.2, 0, 0));
  for (int it = 0; 2 * it < static_cast<int>(knots.size()); ++it) {
    const double t = 0.2 * it;
    ctx.begin(it, t, 2);
    ctx.setKnot(0, knots[2 * it]);
    ctx.setKnot(1, knots[2 * it + 1]);
    ctx.setKnot(2, walk.garbage());
    hook.onIteration(ctx, ctx.record(t));
  }
  EXPECT_EQ(hook.progress(), "steps 2");
  EXPECT_NEAR(ctx.parameter("centroid", "reference")[0], start[0] + 0.2, 1e-12);
  EXPECT_EQ(ctx.publishedValue("steps"),
            "[{\"foot\": \"right\", \"liftoff_time\": 0.1, \"touchdown_time\": 0.5, "
            "\"advance_m\": 0.2}, {\"foot\": \"left\", \"liftoff_time\": 0.6, "
            "\"touchdown_time\": 1, \"advance_m\": 0.2}]");
}

// advance_on: planned_centroid: the reference moves when the plan's centroid at
// 30% of the horizon (knot 1 of 3 here) is within the tolerance of it, once per
// iteration, and executed touch-downs no longer move it (they are still steps).
TEST(WalkingStepsHook, PlannedCentroidRuleMovesTheReferenceWhenThePlanReachesIt) {
  ocelot::Setup s =
      build(kProblem, "{plugin: walking_steps, advance: 0.1, advance_on: planned_centroid}");
  MpcHook& hook = *s.hooks[0];
  FakeContext ctx(s);
  Walk walk(s);
  const std::vector<double> start = ctx.parameter("centroid", "reference");
  hook.onStart(ctx);
  // Both feet moved by `d`: the centroid of the 8 points is (d.x, d.y, 0).
  const auto standingAt = [&](double x, double y) {
    const Eigen::Vector3d d(x, y, 0);
    const Eigen::Vector3d offset[2] = {d, d};
    return walk.knot(offset);
  };
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const Eigen::Vector3d still[2] = {origin, origin};
  struct Case {
    double planned_x, planned_y;  // the plan's centroid at knot 1
    double expected_moves;
  };
  const std::vector<Case> cases = {{0.0, 0.0, 0},  // far from the reference: no move
                                   {start[0] + 0.004, start[1], 1},  // within 5 mm: move by 0.1
                                   {start[0] + 0.004, start[1], 1},  // now 9.6 cm short: no move
                                   {start[0] + 0.1, start[1] - 0.003, 2},   // reached again
                                   {start[0] + 0.2, start[1] + 0.006, 2}};  // 6 mm off: no move
  for (size_t it = 0; it < cases.size(); ++it) {
    const double t = 0.1 * static_cast<double>(it);
    ctx.begin(static_cast<int>(it), t, 1);
    ctx.setKnot(0, walk.knot(still));
    ctx.setKnot(1, standingAt(cases[it].planned_x, cases[it].planned_y));
    ctx.setKnot(2, walk.garbage());
    hook.onIteration(ctx, ctx.record(t));
    const std::vector<double> ref = ctx.parameter("centroid", "reference");
    EXPECT_NEAR(ref[0], start[0] + 0.1 * cases[it].expected_moves, 1e-12) << "iteration " << it;
    EXPECT_NEAR(ref[1], start[1], 1e-12);
  }
  EXPECT_EQ(hook.progress(), "steps 0, reference +2");

  // Executed steps are detected and published, but do not move the reference.
  ocelot::Setup s2 =
      build(kProblem, "{plugin: walking_steps, advance: 0.1, advance_on: planned_centroid}");
  MpcHook& hook2 = *s2.hooks[0];
  FakeContext ctx2(s2);
  Walk walk2(s2);
  hook2.onStart(ctx2);
  const auto knots = walk2.twoSteps(Eigen::Vector3d(0.2, 0, 0));
  for (int it = 0; it < static_cast<int>(knots.size()); ++it) {
    ctx2.begin(it, 0.1 * it, 1);
    ctx2.setKnot(0, knots[it]);
    ctx2.setKnot(1, walk2.garbage());  // its centroid is far from the reference
    ctx2.setKnot(2, walk2.garbage());
    hook2.onIteration(ctx2, ctx2.record(0.1 * it));
  }
  EXPECT_EQ(hook2.progress(), "steps 2, reference +0");
  EXPECT_NEAR(ctx2.parameter("centroid", "reference")[0], start[0], 1e-12);
}

// advance_time spreads each move over MPC iterations; the planned-centroid check
// compares with where the reference is going, and waits for the move to end.
TEST(WalkingStepsHook, AdvanceTimeRampsTheReference) {
  ocelot::Setup s = build(kProblem,
                          "{plugin: walking_steps, advance: 0.1, advance_on: planned_centroid, "
                          "advance_time: 0.3}");
  MpcHook& hook = *s.hooks[0];
  FakeContext ctx(s);
  Walk walk(s);
  const std::vector<double> start = ctx.parameter("centroid", "reference");
  hook.onStart(ctx);
  const auto standingAt = [&](double x) {
    const Eigen::Vector3d d(x, start[1], 0);
    const Eigen::Vector3d offset[2] = {d, d};
    return walk.knot(offset);
  };
  const Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  const Eigen::Vector3d still[2] = {origin, origin};
  struct Case {
    double planned_x;  // relative to the start reference
    double expected;   // reference moved so far
  };
  const std::vector<Case> cases = {{0.004, 0.1 / 3},  // reached: a move starts
                                   {0.102, 0.2 / 3},  // at the target, but moving: no new move
                                   {0.004, 0.1},      // the move ends
                                   {0.104, 0.1 + 0.1 / 3},  // the target reached: the next move
                                   {0.0, 0.2 - 0.1 / 3},   {0.0, 0.2}, {0.0, 0.2}};
  for (size_t it = 0; it < cases.size(); ++it) {
    const double t = 0.1 * static_cast<double>(it);
    ctx.begin(static_cast<int>(it), t, 1);
    ctx.setKnot(0, walk.knot(still));
    ctx.setKnot(1, standingAt(start[0] + cases[it].planned_x));
    ctx.setKnot(2, walk.garbage());
    hook.onIteration(ctx, ctx.record(t));
    EXPECT_NEAR(ctx.parameter("centroid", "reference")[0], start[0] + cases[it].expected, 1e-9)
        << "iteration " << it;
  }
  EXPECT_EQ(hook.progress(), "steps 0, reference +2");
}

TEST(WalkingStepsHook, AdvanceAndDirection) {
  ocelot::Setup s = build(kProblem, "{plugin: walking_steps, advance: 0.05, direction: [0, 2, 0]}");
  MpcHook& hook = *s.hooks[0];
  FakeContext ctx(s);
  Walk walk(s);
  const std::vector<double> start = ctx.parameter("centroid", "reference");
  hook.onStart(ctx);
  const auto knots = walk.twoSteps(Eigen::Vector3d(0.2, 0.1, 0));
  for (int it = 0; it < 6; ++it) {
    ctx.begin(it, 0.1 * it, 1);
    ctx.setKnot(0, knots[it]);
    hook.onIteration(ctx, ctx.record(0.1 * it));
  }
  const std::vector<double> ref = ctx.parameter("centroid", "reference");
  EXPECT_NEAR(ref[0], start[0], 1e-12);
  EXPECT_NEAR(ref[1], start[1] + 0.05, 1e-12);
  EXPECT_NE(ctx.publishedValue("steps").find("\"advance_m\": 0.1}"), std::string::npos)
      << ctx.publishedValue("steps");
}

TEST(WalkingStepsHook, RunsInTheMpcDriver) {
  // Three real iterations (the robot stands): the hook publishes `steps` and reports
  // its progress; no step, so the reference stays.
  ocelot::Setup s = build(
      "dynamics: [{plugin: contact_points}]\n"
      "costs: [{plugin: contact_centroid, name: centroid, reference_offset: [0, 0, 0]}]\n"
      "mpc: {duration: 0.3}\n");
  auto nlp = s.transcription->transcribe(s.problem);
  const std::vector<double> start = s.problem->component("centroid").runtimeParameter("reference");
  std::string published;
  auto observer = [&](const std::vector<std::vector<double>>&, const std::vector<double>&,
                      const MpcIterationRecord&, const MpcContext& ctx) {
    for (const auto& [k, v] : ctx.published())
      if (k == "steps") published = v;
  };
  MpcResult r = runMpc(*nlp, *s.solver, s.mpc, s.hooks, observer, nullptr);
  EXPECT_EQ(r.iterations.size(), 3u);
  EXPECT_EQ(published, "[]");
  EXPECT_EQ(s.hooks[0]->progress(), "steps 0");
  EXPECT_EQ(s.problem->component("centroid").runtimeParameter("reference"), start);
}

TEST(WalkingStepsHook, ConfigErrors) {
  auto onStart = [](const std::string& hook) {
    return configError([&] {
      ocelot::Setup s = build(kProblem, hook);
      FakeContext ctx(s);
      s.hooks[0]->onStart(ctx);
    });
  };
  std::string e = onStart("{plugin: walking_steps, centroid_task: centroids}");
  EXPECT_NE(e.find("key 'centroid_task'"), std::string::npos) << e;
  EXPECT_NE(e.find("no plugin instance named 'centroids' (did you mean 'centroid'?)"),
            std::string::npos)
      << e;
  e = onStart("{plugin: walking_steps, centroid_task: contact_points}");
  EXPECT_NE(e.find("key 'centroid_task'"), std::string::npos) << e;
  EXPECT_NE(e.find("'contact_points' has no runtime parameter 'reference'"), std::string::npos)
      << e;
  // The default instance name 'centroid' must exist.
  e = configError([] {
    ocelot::Setup s = build(
        "dynamics: [{plugin: contact_points}]\n"
        "costs: [{plugin: contact_centroid}]\n");
    FakeContext ctx(s);
    s.hooks[0]->onStart(ctx);
  });
  EXPECT_NE(e.find("key 'centroid_task'"), std::string::npos) << e;
  EXPECT_NE(e.find("no plugin instance named 'centroid'"), std::string::npos) << e;

  auto built = [](const std::string& hook) { return configError([&] { build(kProblem, hook); }); };
  e = built("{plugin: walking_steps, lift_height: 0.0005}");
  EXPECT_NE(e.find("key 'lift_height'"), std::string::npos) << e;
  EXPECT_NE(e.find("must be at least contact_height"), std::string::npos) << e;
  e = built("{plugin: walking_steps, lift_height: -1}");
  EXPECT_NE(e.find("lift_height"), std::string::npos) << e;
  e = built("{plugin: walking_steps, force_fraction: 2}");
  EXPECT_NE(e.find("force_fraction"), std::string::npos) << e;
  e = built("{plugin: walking_steps, direction: [0, 0, 0]}");
  EXPECT_NE(e.find("key 'direction'"), std::string::npos) << e;
  EXPECT_NE(e.find("non-zero"), std::string::npos) << e;
  e = built("{plugin: walking_steps, direction: [1, 0]}");
  EXPECT_NE(e.find("direction"), std::string::npos) << e;
  e = built("{plugin: walking_steps, advanc: 0.2}");
  EXPECT_NE(e.find("advanc"), std::string::npos) << e;
  EXPECT_NE(e.find("did you mean 'advance'"), std::string::npos) << e;
  e = built("{plugin: walking_steps, surface: ramp}");
  EXPECT_NE(e.find("key 'surface'"), std::string::npos) << e;
  EXPECT_NE(e.find("no resource named 'ramp'"), std::string::npos) << e;

  // No robot: the weight and the feet are unknown.
  e = configError([] {
    Config c = parseConfig(R"(horizon: {intervals: 2, dt: 0.1}
variables:
  - {name: x, kind: state, size: 1}
  - {name: u, kind: control, size: 1}
dynamics: [{plugin: single_integrator, state: x, control: u}]
costs: [{plugin: quadratic, variable: u}]
integrator: {plugin: trapezoidal}
transcription: {plugin: multiple_shooting}
solver: {plugin: ipopt}
hooks: [{plugin: walking_steps}]
)",
                           "no robot", OCELOT_SOURCE_DIR);
    buildSetup(c, registry());
  });
  EXPECT_NE(e.find("needs the robot resource"), std::string::npos) << e;
}
