#include "walking_steps.hpp"

#include <algorithm>
#include <cmath>

#include "ocelot/error.hpp"
#include "ocelot/walking/variables.hpp"

namespace ocelot::walking::hooks {

namespace {

constexpr const char* kDefaultSurface = "surface";

// The surface named by `surface`, or null (flat ground at z = 0) when the default
// name is not a resource and no walking surface is configured: the same rule as
// the contact_points plugin, so that both measure heights from the same surface.
std::shared_ptr<const WalkingSurface> resolveSurface(const BuildContext& ctx, const Params& p) {
  const std::string name = p.getString("surface");
  if (ctx.resources->has(name)) {
    try {
      return ctx.resources->get<WalkingSurface>(name, ctx.instance_name);
    } catch (const ConfigError& e) {
      p.fail("surface", std::string(e.what()) + " (expected a walking surface)");
    }
  }
  std::string list;
  for (const std::string& n : ctx.resources->names()) {
    try {
      ctx.resources->get<WalkingSurface>(n, ctx.instance_name);
      list += (list.empty() ? "'" : ", '") + n + "'";
    } catch (const ConfigError&) {
    }
  }
  if (name != kDefaultSurface)
    p.fail("surface", "no resource named '" + name + "'" +
                          (list.empty() ? std::string(" (no walking surface is configured)")
                                        : "; walking surfaces: " + list));
  if (!list.empty())
    p.fail("surface", "no resource named '" + name +
                          "', but the config defines walking surface(s) " + list +
                          ": name one with `surface: <name>`");
  return nullptr;
}

}  // namespace

WalkingStepsHook::WalkingStepsHook(const BuildContext& ctx, const Params& p)
    : instance_(ctx.instance_name), params_(p) {
  if (!ctx.resources || !ctx.resources->has("robot"))
    throw ConfigError(p.context() +
                      ": needs the robot resource (a `robot:` section, e.g. plugin urdf_robot) "
                      "for the weight and the feet");
  robot_ = ctx.resources->get<RobotResource>("robot", instance_);
  if (!robot_->model) throw ConfigError(p.context() + ": the robot has no model");
  if (robot_->feet.empty() || robot_->numPoints() == 0)
    throw ConfigError(p.context() + ": the robot has no feet with contact points");
  surface_ = resolveSurface(ctx, p);
  centroid_task_ = p.getString("centroid_task");
  if (centroid_task_.empty()) p.fail("centroid_task", "must name a contact_centroid instance");
  advance_ = p.getDouble("advance");
  advance_on_plan_ = p.getString("advance_on") == "planned_centroid";
  advance_time_ = p.getDouble("advance_time");
  plan_tolerance_ = p.getDouble("planned_centroid_tolerance");
  plan_fraction_ = p.getDouble("planned_centroid_fraction");
  const std::vector<double> d = p.getDoubles("direction");
  direction_ = Eigen::Vector3d(d[0], d[1], d[2]);
  const double norm = direction_.norm();
  if (!std::isfinite(norm) || !(norm > 1e-9))
    p.fail("direction", "must be a non-zero finite vector");
  direction_ /= norm;
  StepSettings s;
  s.weight = robot_->weight();
  s.contact_height = p.getDouble("contact_height");
  s.lift_height = p.getDouble("lift_height");
  s.force_fraction = p.getDouble("force_fraction");
  s.direction = direction_;
  s.surface = surface_.get();
  if (s.lift_height < s.contact_height)
    p.fail("lift_height",
           "must be at least contact_height (" + std::to_string(s.contact_height) + " m)");
  std::vector<std::string> feet;
  for (const Foot& f : robot_->feet) feet.push_back(f.name);
  detector_ = std::make_unique<StepDetector>(feet, s);
}

void WalkingStepsHook::resolve(MpcContext& ctx) {
  const OcpProblem& problem = ctx.problem();
  // The centroid task and its runtime parameter.
  std::vector<std::string> names;
  try {
    names = problem.component(centroid_task_).runtimeParameterNames();
  } catch (const ConfigError& e) {
    params_.fail("centroid_task", std::string(e.what()) +
                                      "; it must name the contact_centroid task whose "
                                      "'reference' the hook moves");
  }
  if (std::find(names.begin(), names.end(), "reference") == names.end()) {
    std::string list;
    for (const auto& n : names) list += (list.empty() ? "'" : ", '") + n + "'";
    params_.fail("centroid_task", "plugin instance '" + centroid_task_ +
                                      "' has no runtime parameter 'reference' (it has " +
                                      (list.empty() ? std::string("none") : list) +
                                      "); name a contact_centroid task");
  }
  const std::vector<double> reference = ctx.parameter(centroid_task_, "reference");
  if (reference.size() != 3)
    params_.fail("centroid_task", "the 'reference' of '" + centroid_task_ + "' has " +
                                      std::to_string(reference.size()) +
                                      " values, expected 3 (a contact_centroid task)");
  // The contact-point variables.
  offsets_.clear();
  for (const Foot& f : robot_->feet) {
    std::vector<std::pair<int, int>> points;
    for (int i = 0; i < static_cast<int>(f.points.size()); ++i) {
      const std::string p = pointPosition(f.name, i), force = pointForce(f.name, i);
      for (const std::string& v : {p, force})
        if (!problem.layout.has(v) || problem.layout.get(v).spec.size != 3)
          throw ConfigError(params_.context() + ": the problem has no 3-vector variable '" + v +
                            "' (the contact-point states of the contact_points plugin)");
      points.emplace_back(problem.layout.get(p).offset, problem.layout.get(force).offset);
    }
    offsets_.push_back(std::move(points));
  }
  z_.assign(problem.layout.knotSize(), 0.0);
  samples_.assign(robot_->feet.size(), {});
  for (size_t f = 0; f < offsets_.size(); ++f) {
    samples_[f].positions.resize(offsets_[f].size());
    samples_[f].forces.resize(offsets_[f].size());
  }
  resolved_ = true;
}

void WalkingStepsHook::onStart(MpcContext& ctx) {
  resolve(ctx);
  ramp_time_ = ctx.time();
  ctx.publish("steps", stepsJson(detector_->steps()));
}

void WalkingStepsHook::onIteration(MpcContext& ctx, const MpcIterationRecord& record) {
  (void)record;
  if (!resolved_) resolve(ctx);
  TranscribedNlp& nlp = ctx.nlp();
  const std::vector<double>& x = ctx.solution();
  if (x.empty()) return;
  // The executed knots are those before the next iteration's start time (the
  // first apply_intervals knots); knots already fed are skipped.
  const int knots = nlp.numKnots();
  const double t0 = nlp.knotTime(x.data(), 0);
  const double h = knots > 1 ? nlp.knotTime(x.data(), 1) - t0 : 0.0;
  const double tolerance = 1e-6 * std::max(std::abs(h), 1e-9);
  for (int k = 0; k < knots; ++k) {
    const double t = nlp.knotTime(x.data(), k);
    if (k > 0 && t >= ctx.time() - tolerance) break;
    if (fed_any_ && t <= last_time_ + tolerance) continue;
    nlp.knotVector(x.data(), k, z_.data());
    for (size_t f = 0; f < offsets_.size(); ++f)
      for (size_t i = 0; i < offsets_[f].size(); ++i) {
        const double* p = z_.data() + offsets_[f][i].first;
        const double* force = z_.data() + offsets_[f][i].second;
        samples_[f].positions[i] = Eigen::Vector3d(p[0], p[1], p[2]);
        samples_[f].forces[i] = Eigen::Vector3d(force[0], force[1], force[2]);
      }
    for (const Step& step : detector_->feed(t, samples_)) {
      (void)step;
      if (!advance_on_plan_) moveReference();
    }
    fed_any_ = true;
    last_time_ = t;
  }
  if (advance_on_plan_ && pending_ <= 0.0 && plannedCentroidError(ctx) < plan_tolerance_)
    moveReference();
  rampReference(ctx);
  ctx.publish("steps", stepsJson(detector_->steps()));
}

void WalkingStepsHook::moveReference() {
  pending_ += advance_;
  ++reference_moves_;
}

void WalkingStepsHook::rampReference(MpcContext& ctx) {
  const double elapsed = ctx.time() - ramp_time_;
  ramp_time_ = ctx.time();
  if (pending_ <= 0.0) return;
  double move = advance_time_ > 0.0 ? advance_ * elapsed / advance_time_ : pending_;
  if (move >= pending_ - 1e-12 * advance_) move = pending_;  // the last share ends the move
  pending_ -= move;
  std::vector<double> reference = ctx.parameter(centroid_task_, "reference");
  for (int a = 0; a < 3; ++a) reference[a] += move * direction_[a];
  ctx.setParameter(centroid_task_, "reference", reference);
}

double WalkingStepsHook::plannedCentroidError(MpcContext& ctx) {
  TranscribedNlp& nlp = ctx.nlp();
  const std::vector<double>& x = ctx.solution();
  const int last = nlp.numKnots() - 1;
  const int k = std::clamp(static_cast<int>(std::lround(plan_fraction_ * last)), 0, last);
  nlp.knotVector(x.data(), k, z_.data());
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  int count = 0;
  for (const auto& foot : offsets_)
    for (const auto& point : foot) {
      centroid += Eigen::Vector3d(z_[point.first], z_[point.first + 1], z_[point.first + 2]);
      ++count;
    }
  centroid /= std::max(count, 1);
  const std::vector<double> r = ctx.parameter(centroid_task_, "reference");
  // Planar: the centroid lies on the ground; the reference's height is not a target.
  return std::hypot(centroid.x() - r[0], centroid.y() - r[1]);
}

std::string WalkingStepsHook::progress() const {
  std::string s = "steps " + std::to_string(detector_->steps().size());
  if (advance_on_plan_) s += ", reference +" + std::to_string(reference_moves_);
  return s;
}

std::shared_ptr<MpcHook> makeWalkingSteps(const BuildContext& ctx, const Params& params) {
  return std::make_shared<WalkingStepsHook>(ctx, params);
}

}  // namespace ocelot::walking::hooks
