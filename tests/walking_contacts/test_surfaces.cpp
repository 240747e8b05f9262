// Walking surfaces: values against hand formulas, frames orthonormal and right
// handed, first and second derivatives against central finite differences.
#include <Eigen/Dense>
#include <cmath>
#include <iostream>
#include <random>

#include "ocelot/params.hpp"
#include "support.hpp"

namespace ocelot::test {
namespace {

using walking::WalkingSurface;

std::shared_ptr<const WalkingSurface> makeSurface(const std::string& plugin,
                                                  const std::string& params) {
  const PluginClass& c = registry().get(PluginKind::Resource, plugin);
  const Params p = validateParams(c.schema, YAML::Load(params), "test.yaml", plugin, {});
  BuildContext ctx;
  ctx.instance_name = plugin;
  auto s = std::dynamic_pointer_cast<const WalkingSurface>(c.resource(ctx, p));
  if (!s) throw Error(plugin + " is not a WalkingSurface");
  return s;
}

double heightAt(const WalkingSurface& s, const Eigen::Vector3d& p) {
  WalkingSurface::Scalar h;
  s.height(p.data(), h);
  return h.value;
}
Eigen::Matrix3d frameAt(const WalkingSurface& s, const Eigen::Vector3d& p) {
  WalkingSurface::Scalar R[9];
  s.frame(p.data(), R);
  Eigen::Matrix3d M;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) M(r, c) = R[3 * r + c].value;
  return M;
}

void expectRotation(const Eigen::Matrix3d& R, const std::string& where) {
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 1e-12) << where;
  EXPECT_NEAR(R.determinant(), 1.0, 1e-12) << where;
  // t1 is world x projected onto the tangent plane: no component along t2.
  EXPECT_NEAR(R.col(1).x(), 0.0, 1e-12) << where;
  EXPECT_GT(R.col(0).x(), 0.0) << where;
  EXPECT_GT(R.col(2).z(), 0.0) << where;
}

// Central differences of the value (-> gradient) and of the analytic gradient
// (-> Hessian) of one scalar entry. Steps 1e-6 and 1e-5: the truncation errors
// (step^2 |f'''| / 6) stay below 1e-6 relative for the surfaces tested here
// (|s'''| ~ H / w^3, |s''''| ~ H / w^4), rounding below 1e-9.
template <class Get>
void checkScalar(const Eigen::Vector3d& p, Get get, const std::string& what) {
  const WalkingSurface::Scalar s0 = get(p);
  for (int j = 0; j < 3; ++j) {
    const double h1 = 1e-6, h2 = 1e-5;
    Eigen::Vector3d pp = p, pm = p;
    pp[j] += h1;
    pm[j] -= h1;
    const double g = (get(pp).value - get(pm).value) / (2 * h1);
    EXPECT_NEAR(s0.grad[j], g, 1e-6 * std::max(1.0, std::abs(g))) << what << ", d/dp" << j;
    pp = p;
    pm = p;
    pp[j] += h2;
    pm[j] -= h2;
    const WalkingSurface::Scalar sp = get(pp), sm = get(pm);
    for (int i = 0; i < 3; ++i) {
      const double hij = (sp.grad[i] - sm.grad[i]) / (2 * h2);
      EXPECT_NEAR(s0.hess[3 * i + j], hij, 1e-5 * std::max(1.0, std::abs(hij)))
          << what << ", d2/dp" << i << "dp" << j;
      EXPECT_EQ(s0.hess[3 * i + j], s0.hess[3 * j + i]) << what << " Hessian symmetric";
    }
  }
}

void checkDerivatives(const WalkingSurface& s, const Eigen::Vector3d& p, const std::string& name) {
  checkScalar(
      p,
      [&](const Eigen::Vector3d& x) {
        WalkingSurface::Scalar h;
        s.height(x.data(), h);
        return h;
      },
      name + " h at " + std::to_string(p.x()));
  for (int e = 0; e < 9; ++e)
    checkScalar(
        p,
        [&](const Eigen::Vector3d& x) {
          WalkingSurface::Scalar R[9];
          s.frame(x.data(), R);
          return R[e];
        },
        name + " R[" + std::to_string(e) + "] at " + std::to_string(p.x()));
}

TEST(FlatGround, HeightAboveThePlaneAndIdentityFrame) {
  auto s = makeSurface("flat_ground", "{height: 0.25}");
  EXPECT_TRUE(s->constantFrame());
  EXPECT_DOUBLE_EQ(heightAt(*s, {3.0, -2.0, 1.0}), 0.75);
  EXPECT_DOUBLE_EQ(heightAt(*s, {0.0, 0.0, 0.25}), 0.0);
  EXPECT_LT(heightAt(*s, {0.0, 0.0, 0.2}), 0.0);
  EXPECT_EQ(frameAt(*s, {1, 2, 3}), Eigen::Matrix3d::Identity());
  WalkingSurface::Scalar h;
  s->height(Eigen::Vector3d(1, 2, 3).data(), h);
  EXPECT_EQ(h.grad[0], 0.0);
  EXPECT_EQ(h.grad[1], 0.0);
  EXPECT_EQ(h.grad[2], 1.0);
  for (double v : h.hess) EXPECT_EQ(v, 0.0);
  auto dflt = makeSurface("flat_ground", "{}");
  EXPECT_DOUBLE_EQ(heightAt(*dflt, {0, 0, 0.1}), 0.1);
}

TEST(Slope, NormalHeightAndFrameMatchTheHandFormulas) {
  const double angle = 0.2, direction = 0.7, z0 = 0.1;
  auto s = makeSurface("slope", "{angle: 0.2, direction: 0.7, height: 0.1}");
  EXPECT_TRUE(s->constantFrame());
  const Eigen::Vector3d d(std::cos(direction), std::sin(direction), 0.0);
  const Eigen::Vector3d n(-std::sin(angle) * d.x(), -std::sin(angle) * d.y(), std::cos(angle));
  const Eigen::Matrix3d R = frameAt(*s, {0.3, -0.2, 0.5});
  EXPECT_LT((R.col(2) - n).norm(), 1e-14);
  expectRotation(R, "slope");
  // t1 = normalised projection of world x.
  const Eigen::Vector3d ex(1, 0, 0);
  EXPECT_LT((R.col(0) - (ex - n.x() * n).normalized()).norm(), 1e-14);
  // A point on the plane rising along d: z = z0 + tan(angle) * (d . xy).
  const Eigen::Vector3d on(0.4, -0.3, z0 + std::tan(angle) * (0.4 * d.x() - 0.3 * d.y()));
  EXPECT_NEAR(heightAt(*s, on), 0.0, 1e-15);
  // h is the perpendicular distance.
  EXPECT_NEAR(heightAt(*s, on + 0.37 * n), 0.37, 1e-14);
  EXPECT_NEAR(heightAt(*s, on - 0.05 * n), -0.05, 1e-14);
  // Constant frame and linear height: the frame from any point is the same.
  EXPECT_EQ(frameAt(*s, {-5, 4, 2}), R);
  checkDerivatives(*s, {0.1, 0.2, 0.3}, "slope");
  // Negative angles descend along the direction.
  auto down = makeSurface("slope", "{angle: -0.1}");
  EXPECT_GT(heightAt(*down, {1.0, 0.0, 0.0}), 0.0);
}

TEST(SmoothStep, ValuesOnAndAwayFromTheRiser) {
  const double H = 0.05, x0 = 0.3, w = 0.02, base = -0.01;
  auto s = makeSurface("smooth_step",
                       "{height: 0.05, position: 0.3, width: 0.02, base_height: "
                       "-0.01}");
  EXPECT_FALSE(s->constantFrame());
  auto z = [&](double x) { return base + 0.5 * H * (1 + std::tanh((x - x0) / w)); };
  auto slope = [&](double x) { return 0.5 * H / (w * std::pow(std::cosh((x - x0) / w), 2)); };
  for (double x : {-1.0, 0.0, 0.25, 0.29, 0.3, 0.31, 0.35, 1.0}) {
    SCOPED_TRACE("x = " + std::to_string(x));
    // Measured along world z.
    EXPECT_NEAR(heightAt(*s, {x, 0.7, 0.2}), 0.2 - z(x), 1e-15);
    EXPECT_NEAR(heightAt(*s, {x, -3.0, z(x)}), 0.0, 1e-15);
    const Eigen::Matrix3d R = frameAt(*s, {x, 0.1, 0.4});
    expectRotation(R, "smooth_step");
    const Eigen::Vector3d n = Eigen::Vector3d(-slope(x), 0, 1).normalized();
    EXPECT_LT((R.col(2) - n).norm(), 1e-14);
    // The normal is perpendicular to the surface's tangent (1, 0, s') and to y.
    EXPECT_NEAR(R.col(2).dot(Eigen::Vector3d(1, 0, slope(x))), 0.0, 1e-14);
    EXPECT_LT((R.col(1) - Eigen::Vector3d(0, 1, 0)).norm(), 1e-14);
    // The frame does not depend on y or z.
    EXPECT_EQ(frameAt(*s, {x, -2.0, 7.0}), R);
  }
  EXPECT_NEAR(heightAt(*s, {-1.0, 0, 0}), 0.01, 1e-12);   // flat before the step
  EXPECT_NEAR(heightAt(*s, {1.0, 0, 0.04}), 0.0, 1e-12);  // flat after it
  EXPECT_LT((frameAt(*s, {-1.0, 0, 0}) - Eigen::Matrix3d::Identity()).norm(), 1e-12);
  // A step down.
  auto down = makeSurface("smooth_step", "{height: -0.04}");
  EXPECT_NEAR(heightAt(*down, {2.0, 0, 0}), 0.04, 1e-12);
}

TEST(SmoothStep, DerivativesMatchFiniteDifferencesNearAndAwayFromTheRiser) {
  const uint64_t seed = testSeed();
  std::cout << "smooth_step finite differences, seed " << seed << "\n";
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> near(0.25, 0.35), far(-1.0, 1.0), y(-0.5, 0.5);
  auto s = makeSurface("smooth_step", "{height: 0.05, position: 0.3, width: 0.02}");
  for (double x : {0.3, 0.29, 0.32, 0.26, 0.36, -0.5, 0.9})
    checkDerivatives(*s, {x, y(rng), 0.02}, "smooth_step");
  for (int k = 0; k < 5; ++k) {
    checkDerivatives(*s, {near(rng), y(rng), 0.03}, "smooth_step");
    checkDerivatives(*s, {far(rng), y(rng), 0.0}, "smooth_step");
  }
  // A wide, tall step as well.
  auto wide = makeSurface("smooth_step", "{height: 0.3, position: -0.2, width: 0.1}");
  for (int k = 0; k < 5; ++k) checkDerivatives(*wide, {far(rng), y(rng), 0.1}, "wide step");
}

TEST(Surfaces, BadParametersNameTheKey) {
  expectErrorContaining([] { makeSurface("smooth_step", "{width: 0}"); }, {"width", "> 0"});
  expectErrorContaining([] { makeSurface("smooth_step", "{width: -0.1}"); }, {"width"});
  expectErrorContaining([] { makeSurface("smooth_step", "{height: 2}"); }, {"height", "<= 1"});
  expectErrorContaining([] { makeSurface("smooth_step", "{heigth: 0.1}"); },
                        {"heigth", "did you mean", "height"});
  expectErrorContaining([] { makeSurface("slope", "{angle: 1.5}"); }, {"angle", "<= 1.2"});
  expectErrorContaining([] { makeSurface("slope", "{direction: 4}"); }, {"direction"});
  expectErrorContaining([] { makeSurface("slope", "{angle: fast}"); }, {"angle"});
  expectErrorContaining([] { makeSurface("flat_ground", "{height: [1, 2]}"); }, {"height"});
}

}  // namespace
}  // namespace ocelot::test
