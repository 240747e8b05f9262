// The walking metrics and the step detector on synthetic trajectories with known
// answers.
#include <Eigen/Geometry>
#include <cmath>
#include <random>

#include "ocelot/error.hpp"
#include "support.hpp"

using namespace ocelot::walking;
using namespace walking_test;

namespace {

std::vector<Knot> standingStill(int n) {
  std::vector<Knot> knots;
  for (int k = 0; k < n; ++k) knots.push_back(standing(0.1 * k));
  return knots;
}

// An inclined plane through the origin, rising along +x by `angle`: h(p) = n . p.
class TestSlope final : public WalkingSurface {
 public:
  explicit TestSlope(double angle) {
    n_ = Eigen::Vector3d(-std::sin(angle), 0, std::cos(angle));
    t1_ = Eigen::Vector3d(std::cos(angle), 0, std::sin(angle));
  }
  void height(const double* p, Scalar& h) const override {
    h = Scalar();
    h.value = n_.dot(Eigen::Vector3d(p[0], p[1], p[2]));
    for (int i = 0; i < 3; ++i) h.grad[i] = n_[i];
  }
  void frame(const double*, Scalar* R) const override {
    const Eigen::Vector3d t2 = n_.cross(t1_);
    for (int i = 0; i < 3; ++i) {
      R[3 * i + 0] = Scalar();
      R[3 * i + 0].value = t1_[i];
      R[3 * i + 1] = Scalar();
      R[3 * i + 1].value = t2[i];
      R[3 * i + 2] = Scalar();
      R[3 * i + 2].value = n_[i];
    }
  }
  bool constantFrame() const override { return true; }
  Eigen::Vector3d n_, t1_;
};

}  // namespace

TEST(WalkingMetrics, StandingStill) {
  const WalkingMetrics m = computeMetrics(table(standingStill(5)), settings());
  EXPECT_EQ(m.knots, 5);
  EXPECT_DOUBLE_EQ(m.weight, kWeight);
  EXPECT_NEAR(m.lowest_height, 0.0, 1e-15);
  EXPECT_NEAR(m.max_cone_excess, -0.3 / 8, 1e-12);  // f_t = 0, f_n = W / 8
  EXPECT_EQ(m.max_negative_normal, 0.0);
  EXPECT_EQ(m.negative_normal_where.knot, -1);
  EXPECT_EQ(m.max_slide, 0.0);
  EXPECT_EQ(m.slide_where.knot, -1);
  EXPECT_NEAR(m.max_momentum_error, 0.0, 1e-15);
  EXPECT_TRUE(m.steps.empty());
  EXPECT_TRUE(m.steps_alternate);
  EXPECT_NEAR(m.centroid_advance, 0.0, 1e-15);
  EXPECT_NEAR(m.com_velocity, 0.0, 1e-15);
}

TEST(WalkingMetrics, ReportsAPointBelowTheGround) {
  auto knots = standingStill(5);
  knots[2].p[kLeft][1].z() = -0.002;
  const WalkingMetrics m = computeMetrics(table(knots), settings());
  EXPECT_NEAR(m.lowest_height, -0.002, 1e-15);
  EXPECT_EQ(m.lowest_where.knot, 2);
  EXPECT_NEAR(m.lowest_where.time, 0.2, 1e-15);
  EXPECT_EQ(m.lowest_where.point, "left_1");
}

TEST(WalkingMetrics, ReportsFrictionExcessAndNegativeNormalForce) {
  auto knots = standingStill(4);
  // |f_t| = 0.5 f_n with mu = 0.3: excess 0.2 f_n = 0.2 / 8 of the weight.
  knots[1].f[kRight][2] = Eigen::Vector3d(0.3, 0.4, 1.0) * kWeight / 8;
  knots[3].f[kLeft][3] = Eigen::Vector3d(0, 0, -0.05 * kWeight);
  const WalkingMetrics m = computeMetrics(table(knots), settings());
  EXPECT_NEAR(m.max_cone_excess, 0.2 / 8, 1e-12);
  EXPECT_EQ(m.cone_where.knot, 1);
  EXPECT_EQ(m.cone_where.point, "right_2");
  EXPECT_NEAR(m.max_negative_normal, 0.05, 1e-12);
  EXPECT_EQ(m.negative_normal_where.knot, 3);
  EXPECT_EQ(m.negative_normal_where.point, "left_3");
  // A pull is outside the cone too: |0| - mu (-0.05 W) = 0.015 W < 0.025 W.
}

TEST(WalkingMetrics, ReportsSlidingInContactButNotMotionOutOfContact) {
  auto knots = standingStill(6);
  // left_0 in contact slides 3 mm along y between knots 2 and 3.
  for (int k = 3; k < 6; ++k) knots[k].p[kLeft][0] += Eigen::Vector3d(0, 0.003, 0);
  // The right foot, 5 cm up without force, moves 10 cm a knot: not in contact.
  for (int k = 1; k < 5; ++k) placeFoot(knots[k], kRight, Eigen::Vector3d(0.1 * k, 0, 0.05), 0);
  // ... and lands where it was at knot 4: landing is no slide.
  placeFoot(knots[5], kRight, Eigen::Vector3d(0.4, 0, 0), kWeight / 8);
  // A point on the ground without force moving 5 mm is not in contact either.
  knots[4].p[kLeft][2].x() += 0.005;
  knots[4].f[kLeft][2].setZero();
  knots[5].p[kLeft][2].x() += 0.010;
  knots[5].f[kLeft][2].setZero();
  const WalkingMetrics m = computeMetrics(table(knots), settings());
  EXPECT_NEAR(m.max_slide, 0.003, 1e-12);
  EXPECT_EQ(m.slide_where.knot, 3);
  EXPECT_EQ(m.slide_where.point, "left_0");
}

TEST(WalkingMetrics, SlideIgnoresMotionAlongTheNormal) {
  auto knots = standingStill(3);
  knots[2].p[kLeft][0].z() = 0.0005;  // still in contact (below 1 mm)
  const WalkingMetrics m = computeMetrics(table(knots), settings());
  EXPECT_NEAR(m.max_slide, 0.0, 1e-15);
}

TEST(WalkingMetrics, DetectsARightThenALeftStep) {
  const WalkingMetrics m = computeMetrics(table(twoSteps()), settings());
  ASSERT_EQ(m.steps.size(), 2u);
  EXPECT_EQ(m.steps[0].foot, "right");
  EXPECT_NEAR(m.steps[0].liftoff_time, 0.1, 1e-12);  // last knot down before the lift
  EXPECT_NEAR(m.steps[0].touchdown_time, 0.5, 1e-12);
  EXPECT_NEAR(m.steps[0].advance_m, 0.2, 1e-12);
  EXPECT_EQ(m.steps[1].foot, "left");
  EXPECT_NEAR(m.steps[1].liftoff_time, 0.6, 1e-12);
  EXPECT_NEAR(m.steps[1].touchdown_time, 1.0, 1e-12);
  EXPECT_NEAR(m.steps[1].advance_m, 0.2, 1e-12);
  EXPECT_TRUE(m.steps_alternate);
  EXPECT_NEAR(m.centroid_advance, 0.2, 1e-12);
  EXPECT_NEAR(m.com_velocity, 0.04, 1e-12);
  EXPECT_NEAR(m.max_momentum_error, 0.0, 1e-12);
  EXPECT_NEAR(m.lowest_height, 0.0, 1e-15);
  EXPECT_EQ(m.max_slide, 0.0);
}

TEST(WalkingMetrics, AdvanceIsMeasuredAlongTheDirection) {
  MetricsSettings s = settings();
  s.direction = Eigen::Vector3d(0, -2, 0);  // normalised: -y
  const WalkingMetrics m = computeMetrics(table(twoSteps()), s);
  ASSERT_EQ(m.steps.size(), 2u);
  EXPECT_NEAR(m.steps[0].advance_m, 0.0, 1e-12);
  EXPECT_NEAR(m.com_velocity, 0.0, 1e-12);
}

TEST(WalkingMetrics, ALiftOfFiveMillimetresIsNoStep) {
  auto knots = standingStill(8);
  for (int k = 2; k <= 4; ++k) placeFoot(knots[k], kRight, Eigen::Vector3d(0.05, 0, 0.005), 0.0);
  for (int k = 5; k < 8; ++k) placeFoot(knots[k], kRight, Eigen::Vector3d(0.1, 0, 0), kWeight / 8);
  EXPECT_TRUE(computeMetrics(table(knots), settings()).steps.empty());
}

TEST(WalkingMetrics, AFootStillCarryingFivePercentOfTheWeightIsNoStep) {
  auto knots = standingStill(8);
  // 5% of the weight on the foot: 1.25% on each point, above the 1% threshold.
  for (int k = 2; k <= 4; ++k)
    placeFoot(knots[k], kRight, Eigen::Vector3d(0.05, 0, 0.05), 0.05 * kWeight / 4);
  for (int k = 5; k < 8; ++k) placeFoot(knots[k], kRight, Eigen::Vector3d(0.1, 0, 0), kWeight / 8);
  EXPECT_TRUE(computeMetrics(table(knots), settings()).steps.empty());
  // With 0.5% per point it is a step.
  for (int k = 2; k <= 4; ++k)
    placeFoot(knots[k], kRight, Eigen::Vector3d(0.05, 0, 0.05), 0.005 * kWeight);
  EXPECT_EQ(computeMetrics(table(knots), settings()).steps.size(), 1u);
}

TEST(WalkingMetrics, AFootThatHasNotLandedIsNoStep) {
  auto knots = twoSteps();
  knots.resize(9);  // the left foot is still in the air
  const WalkingMetrics m = computeMetrics(table(knots), settings());
  ASSERT_EQ(m.steps.size(), 1u);
  EXPECT_EQ(m.steps[0].foot, "right");
}

TEST(WalkingMetrics, ReportsMomentumInconsistency) {
  auto knots = twoSteps();
  for (size_t k = 6; k < knots.size(); ++k) knots[k].com.y() += 0.01;  // a 1 cm jump at knot 6
  const WalkingMetrics m = computeMetrics(table(knots), settings());
  EXPECT_NEAR(m.max_momentum_error, 0.01, 1e-12);
  EXPECT_EQ(m.momentum_where.knot, 6);
}

TEST(WalkingMetrics, MeasuresHeightsAndForcesFromASlope) {
  const double angle = 0.1;
  TestSlope slope(angle);
  auto knots = standingStill(3);
  // Points on the slope (height 0 along its normal), forces inside the cone about its
  // normal: |f_t| = 0.2 f_n.
  const Eigen::Vector3d f = (slope.n_ + 0.2 * slope.t1_) * kWeight / 8;
  for (auto& k : knots)
    for (int foot = 0; foot < 2; ++foot)
      for (int i = 0; i < 4; ++i) {
        auto& p = k.p[foot][i];
        p.z() = std::tan(angle) * p.x();
        k.f[foot][i] = f;
      }
  MetricsSettings s = settings();
  s.surface = &slope;
  const WalkingMetrics m = computeMetrics(table(knots), s);
  EXPECT_NEAR(m.lowest_height, 0.0, 1e-12);
  EXPECT_NEAR(m.max_cone_excess, (0.2 - 0.3) / 8, 1e-12);
  // On flat ground the same points are up to 8 mm below and the forces tilted.
  const WalkingMetrics flat = computeMetrics(table(knots), settings());
  EXPECT_NEAR(flat.lowest_height, -std::tan(angle) * 0.08, 1e-12);
}

TEST(StepDetector, FeedsOneKnotAtATime) {
  StepSettings s;
  s.weight = kWeight;
  StepDetector d({"left", "right"}, s);
  const auto knots = twoSteps();
  std::vector<int> completed_at;
  for (size_t k = 0; k < knots.size(); ++k) {
    std::vector<FootSample> feet(2);
    for (int foot = 0; foot < 2; ++foot) {
      feet[foot].positions.assign(knots[k].p[foot].begin(), knots[k].p[foot].end());
      feet[foot].forces.assign(knots[k].f[foot].begin(), knots[k].f[foot].end());
    }
    const auto done = d.feed(knots[k].t, feet);
    if (!done.empty()) completed_at.push_back(static_cast<int>(k));
    if (k == 3) {
      EXPECT_TRUE(d.inSwing("right"));
      EXPECT_FALSE(d.inSwing("left"));
    }
  }
  EXPECT_EQ(completed_at, (std::vector<int>{5, 10}));
  EXPECT_EQ(d.steps().size(), 2u);
  EXPECT_THROW(d.feed(2.0, std::vector<FootSample>(1)), ocelot::Error);
  s.weight = 0;
  EXPECT_THROW(StepDetector({"left"}, s), ocelot::Error);
  s.weight = kWeight;
  s.lift_height = 0.0005;
  EXPECT_THROW(StepDetector({"left"}, s), ocelot::Error);
  s.lift_height = 0.01;
  s.direction.setZero();
  EXPECT_THROW(StepDetector({"left"}, s), ocelot::Error);
}

TEST(StepDetector, AlternationHelper) {
  EXPECT_TRUE(stepsAlternate({}));
  EXPECT_TRUE(stepsAlternate({{"right", 0, 1, 0.1}}));
  EXPECT_TRUE(stepsAlternate({{"right", 0, 1, 0.1}, {"left", 1, 2, 0.1}, {"right", 2, 3, 0.1}}));
  EXPECT_FALSE(stepsAlternate({{"right", 0, 1, 0.1}, {"right", 1, 2, 0.1}}));
}

// Random step sequences (seeded; the seed is printed): the detector finds exactly
// the steps that were made, with their times and advances.
TEST(StepDetector, RandomStepSequences) {
  const unsigned seed = 20261214;
  std::cout << "random step sequences, seed " << seed << "\n";
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> lift(0.011, 0.08), advance(-0.05, 0.3), unit(0, 1);
  for (int trial = 0; trial < 50; ++trial) {
    std::vector<Knot> knots;
    std::vector<Step> expected;
    Eigen::Vector3d at[2] = {Eigen::Vector3d::Zero(), Eigen::Vector3d::Zero()};
    double t = 0;
    int foot = unit(rng) < 0.5 ? kLeft : kRight;
    const int steps = 1 + static_cast<int>(unit(rng) * 5);
    auto push = [&](int swing, const Eigen::Vector3d& swing_at, double force) {
      Knot k = standing(t);
      for (int f = 0; f < 2; ++f)
        placeFoot(k, f, f == swing ? swing_at : at[f],
                  f == swing ? force : kWeight / (swing >= 0 ? 4 : 8));
      knots.push_back(k);
      t += 0.1;
    };
    for (int s = 0; s < steps; ++s) {
      const int stance_knots = 1 + static_cast<int>(unit(rng) * 3);
      for (int i = 0; i < stance_knots; ++i) push(-1, {}, 0);
      const double liftoff = t - 0.1;
      const double h = lift(rng), a = advance(rng);
      const int swing_knots = 1 + static_cast<int>(unit(rng) * 4);
      for (int i = 0; i < swing_knots; ++i)
        push(foot, at[foot] + Eigen::Vector3d(a * (i + 1) / (swing_knots + 1), 0, h),
             0.009 * kWeight * unit(rng));
      at[foot].x() += a;
      expected.push_back({footName(foot), liftoff, t, a});
      foot = 1 - foot;
    }
    push(-1, {}, 0);
    const WalkingMetrics m = computeMetrics(table(knots), settings());
    ASSERT_EQ(m.steps.size(), expected.size()) << "trial " << trial << ", seed " << seed;
    for (size_t i = 0; i < expected.size(); ++i) {
      EXPECT_EQ(m.steps[i].foot, expected[i].foot) << "trial " << trial;
      EXPECT_NEAR(m.steps[i].liftoff_time, expected[i].liftoff_time, 1e-9) << "trial " << trial;
      EXPECT_NEAR(m.steps[i].touchdown_time, expected[i].touchdown_time, 1e-9) << "trial " << trial;
      EXPECT_NEAR(m.steps[i].advance_m, expected[i].advance_m, 1e-9) << "trial " << trial;
    }
    EXPECT_TRUE(m.steps_alternate);
  }
}

TEST(WalkingMetrics, Json) {
  const WalkingMetrics m = computeMetrics(table(twoSteps()), settings());
  const std::string j = metricsJson(m);
  for (const char* key :
       {"\"knots\": 12", "\"lowest_height_m\": ", "\"lowest_where\": {\"knot\": ",
        "\"max_cone_excess_rel\": ", "\"max_negative_normal_rel\": 0",
        "\"negative_normal_where\": null", "\"max_slide_m\": 0", "\"slide_where\": null",
        "\"max_momentum_error_m\": ", "\"num_steps\": 2", "\"steps_alternate\": true",
        "\"centroid_advance_m\": 0.2", "\"com_velocity_mps\": 0.04"})
    EXPECT_NE(j.find(key), std::string::npos) << key << "\n" << j;
  EXPECT_EQ(stepsJson({{"right", 0.1, 0.5, 0.2}}),
            "[{\"foot\": \"right\", \"liftoff_time\": 0.1, \"touchdown_time\": 0.5, "
            "\"advance_m\": 0.2}]");
  EXPECT_EQ(stepsJson({}), "[]");
}

TEST(WalkingMetrics, MissingColumnsAreNamed) {
  auto t = table(standingStill(2));
  auto without = [&](const std::string& column) {
    KnotTable u = t;
    const int c = u.find(column);
    u.names.erase(u.names.begin() + c);
    for (auto& r : u.rows) r.erase(r.begin() + c);
    try {
      computeMetrics(u, settings());
    } catch (const ocelot::Error& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  for (const char* c : {"com_z", "momentum_lin_x", "left_1_fz", "right_3_py", "left_0_px"})
    EXPECT_NE(without(c).find(std::string("missing column '") + c + "'"), std::string::npos)
        << without(c);
  KnotTable empty = t;
  empty.rows.clear();
  empty.time.clear();
  EXPECT_THROW(computeMetrics(empty, settings()), ocelot::Error);
  MetricsSettings s = settings();
  s.mass = 0;
  EXPECT_THROW(computeMetrics(t, s), ocelot::Error);
}
