#include "ocelot/walking/metrics.hpp"

#include <cmath>
#include <limits>

#include "ocelot/error.hpp"
#include "ocelot/output.hpp"
#include "ocelot/run_files.hpp"

namespace ocelot::walking {

// ---- KnotTable and the trajectory.csv reader ------------------------------------------

int KnotTable::find(const std::string& name) const {
  for (size_t i = 0; i < names.size(); ++i)
    if (names[i] == name) return static_cast<int>(i);
  return -1;
}

int KnotTable::require(const std::string& name) const {
  const int i = find(name);
  if (i < 0) throw Error(source + ":1: missing column '" + name + "'");
  return i;
}

void KnotTable::addRow(double t, std::vector<double> values) {
  if (values.size() != names.size())
    throw Error(source + ": a knot with " + std::to_string(values.size()) +
                " values, the table has " + std::to_string(names.size()) + " columns");
  time.push_back(t);
  rows.push_back(std::move(values));
}

KnotTable readTrajectoryCsv(const std::string& path) {
  const TrajectoryTable file = readTrajectoryFile(path);  // a partial last line is left out
  KnotTable table;
  table.source = path;
  table.names.assign(file.header.begin() + 1, file.header.end());
  const std::size_t n = file.numColumns();
  for (std::size_t k = 0; k < file.numRows(); ++k) {
    table.time.push_back(file.at(k, 0));
    const auto row = file.values.begin() + static_cast<std::ptrdiff_t>(k * n);
    table.rows.emplace_back(row + 1, row + static_cast<std::ptrdiff_t>(n));
  }
  return table;
}

// ---- contact columns and the surface ---------------------------------------------------

ContactColumns::ContactColumns(const KnotTable& table) {
  for (const std::string foot : {"left", "right"}) {
    std::vector<std::array<int, 6>> points;
    for (int i = 0;; ++i) {
      const std::string base = foot + "_" + std::to_string(i) + "_";
      if (table.find(base + "px") < 0) break;
      std::array<int, 6> c;
      const char* suffix[6] = {"px", "py", "pz", "fx", "fy", "fz"};
      for (int j = 0; j < 6; ++j) c[j] = table.require(base + suffix[j]);
      points.push_back(c);
    }
    if (points.empty()) table.require(foot + "_0_px");  // throws, naming the column
    feet_.push_back(foot);
    columns_.push_back(std::move(points));
  }
}

void ContactColumns::sample(const KnotTable& table, int k, std::vector<FootSample>& out) const {
  out.resize(feet_.size());
  const std::vector<double>& row = table.rows.at(k);
  for (size_t f = 0; f < feet_.size(); ++f) {
    const auto& cols = columns_[f];
    out[f].positions.resize(cols.size());
    out[f].forces.resize(cols.size());
    for (size_t i = 0; i < cols.size(); ++i) {
      out[f].positions[i] = Eigen::Vector3d(row[cols[i][0]], row[cols[i][1]], row[cols[i][2]]);
      out[f].forces[i] = Eigen::Vector3d(row[cols[i][3]], row[cols[i][4]], row[cols[i][5]]);
    }
  }
}

double surfaceHeightAt(const WalkingSurface* surface, const Eigen::Vector3d& p) {
  if (!surface) return p.z();
  WalkingSurface::Scalar h;
  surface->height(p.data(), h);
  return h.value;
}

Eigen::Vector3d surfaceNormalAt(const WalkingSurface* surface, const Eigen::Vector3d& p) {
  if (!surface) return Eigen::Vector3d::UnitZ();
  WalkingSurface::Scalar R[9];
  surface->frame(p.data(), R);
  return Eigen::Vector3d(R[2].value, R[5].value, R[8].value);  // column 2 of R_plane
}

// ---- steps ---------------------------------------------------------------------------

namespace {

Eigen::Vector3d unitDirection(const Eigen::Vector3d& d, const char* who) {
  const double n = d.norm();
  if (!(n > 1e-12) || !std::isfinite(n))
    throw Error(std::string(who) + ": the forward direction must be a non-zero finite vector");
  return d / n;
}

Eigen::Vector3d centroid(const std::vector<Eigen::Vector3d>& points) {
  Eigen::Vector3d c = Eigen::Vector3d::Zero();
  for (const auto& p : points) c += p;
  return points.empty() ? c : Eigen::Vector3d(c / static_cast<double>(points.size()));
}

}  // namespace

StepDetector::StepDetector(std::vector<std::string> feet, const StepSettings& settings)
    : names_(std::move(feet)), settings_(settings) {
  if (names_.empty()) throw Error("step detector: no feet");
  if (!(settings_.weight > 0) || !std::isfinite(settings_.weight))
    throw Error("step detector: the weight m g must be positive");
  if (!(settings_.contact_height > 0) || !(settings_.lift_height > 0) ||
      !(settings_.force_fraction > 0))
    throw Error("step detector: contact_height, lift_height and force_fraction must be positive");
  if (settings_.lift_height < settings_.contact_height)
    throw Error("step detector: lift_height must be at least contact_height");
  direction_ = unitDirection(settings_.direction, "step detector");
  state_.resize(names_.size());
}

std::vector<Step> StepDetector::feed(double time, const std::vector<FootSample>& feet) {
  if (feet.size() != names_.size())
    throw Error("step detector: " + std::to_string(feet.size()) + " feet given, expected " +
                std::to_string(names_.size()));
  std::vector<Step> done;
  const double force_limit = settings_.force_fraction * settings_.weight;
  for (size_t f = 0; f < feet.size(); ++f) {
    const FootSample& s = feet[f];
    if (s.positions.empty() || s.positions.size() != s.forces.size())
      throw Error("step detector: foot '" + names_[f] +
                  "' needs as many forces as positions, at least one");
    bool down = true, lifted = true;
    for (size_t i = 0; i < s.positions.size(); ++i) {
      const double h = surfaceHeightAt(settings_.surface, s.positions[i]);
      const double fn = surfaceNormalAt(settings_.surface, s.positions[i]).dot(s.forces[i]);
      down = down && h < settings_.contact_height;
      lifted = lifted && h >= settings_.lift_height && fn < force_limit;
    }
    FootState& st = state_[f];
    if (down) {
      if (st.phase == Phase::Lifted) {
        Step step;
        step.foot = names_[f];
        step.liftoff_time = st.down_time;
        step.touchdown_time = time;
        step.advance_m = (centroid(s.positions) - st.down_centroid).dot(direction_);
        steps_.push_back(step);
        done.push_back(step);
      }
      st.phase = Phase::Down;
      st.down_time = time;
      st.down_centroid = centroid(s.positions);
    } else if (st.phase == Phase::Down || st.phase == Phase::Leaving) {
      st.phase = lifted ? Phase::Lifted : Phase::Leaving;
    }
    // Unknown (never down yet) stays Unknown until the foot is down; Lifted stays
    // Lifted until it is down again.
  }
  return done;
}

bool StepDetector::inSwing(const std::string& foot) const {
  for (size_t f = 0; f < names_.size(); ++f)
    if (names_[f] == foot) return state_[f].phase == Phase::Lifted;
  return false;
}

bool stepsAlternate(const std::vector<Step>& steps) {
  for (size_t i = 1; i < steps.size(); ++i)
    if (steps[i].foot == steps[i - 1].foot) return false;
  return true;
}

// ---- metrics -------------------------------------------------------------------------

WalkingMetrics computeMetrics(const KnotTable& table, const MetricsSettings& settings) {
  if (table.numKnots() == 0) throw Error(table.source + ": no knots (a header only)");
  if (!(settings.mass > 0) || !std::isfinite(settings.mass))
    throw Error("walking metrics: the mass must be positive");
  if (!(settings.friction > 0) || !std::isfinite(settings.friction))
    throw Error("walking metrics: the friction coefficient must be positive");
  if (!(settings.contact_height > 0) || !(settings.contact_force_fraction > 0))
    throw Error("walking metrics: contact_height and contact_force_fraction must be positive");
  const Eigen::Vector3d forward = unitDirection(settings.direction, "walking metrics");

  const ContactColumns contacts(table);
  int com[3], momentum[3];
  const char* axes[3] = {"x", "y", "z"};
  for (int a = 0; a < 3; ++a) {
    com[a] = table.require(std::string("com_") + axes[a]);
    momentum[a] = table.require(std::string("momentum_lin_") + axes[a]);
  }

  WalkingMetrics m;
  m.knots = table.numKnots();
  m.t_first = table.time.front();
  m.t_last = table.time.back();
  m.mass = settings.mass;
  m.weight = settings.mass * kGravity;
  m.friction = settings.friction;
  const double W = m.weight;

  StepSettings ss;
  ss.weight = W;
  ss.contact_height = settings.contact_height;
  ss.lift_height = settings.lift_height;
  ss.force_fraction = settings.step_force_fraction;
  ss.direction = forward;
  ss.surface = settings.surface;
  StepDetector detector(contacts.feet(), ss);

  m.lowest_height = std::numeric_limits<double>::infinity();
  m.max_cone_excess = -std::numeric_limits<double>::infinity();
  auto at = [&](int k, const std::string& point) {
    MetricLocation l;
    l.knot = k;
    l.time = table.time[k];
    l.point = point;
    return l;
  };

  std::vector<FootSample> feet, previous;
  std::vector<std::vector<bool>> in_contact, previous_contact;
  Eigen::Vector3d first_centroid = Eigen::Vector3d::Zero();
  for (int k = 0; k < m.knots; ++k) {
    contacts.sample(table, k, feet);
    in_contact.assign(feet.size(), {});
    Eigen::Vector3d all = Eigen::Vector3d::Zero();
    int count = 0;
    for (size_t f = 0; f < feet.size(); ++f) {
      const FootSample& s = feet[f];
      in_contact[f].assign(s.positions.size(), false);
      for (size_t i = 0; i < s.positions.size(); ++i) {
        const std::string point = contacts.feet()[f] + "_" + std::to_string(i);
        const Eigen::Vector3d& p = s.positions[i];
        const Eigen::Vector3d n = surfaceNormalAt(settings.surface, p);
        const double h = surfaceHeightAt(settings.surface, p);
        const double fn = n.dot(s.forces[i]);
        const double ft = (s.forces[i] - fn * n).norm();
        if (h < m.lowest_height) {
          m.lowest_height = h;
          m.lowest_where = at(k, point);
        }
        const double excess = (ft - settings.friction * fn) / W;
        if (excess > m.max_cone_excess) {
          m.max_cone_excess = excess;
          m.cone_where = at(k, point);
        }
        if (-fn / W > m.max_negative_normal) {
          m.max_negative_normal = -fn / W;
          m.negative_normal_where = at(k, point);
        }
        in_contact[f][i] = h < settings.contact_height && fn > settings.contact_force_fraction * W;
        if (k > 0 && in_contact[f][i] && previous_contact[f][i]) {
          const Eigen::Vector3d d = p - previous[f].positions[i];
          const double slide = (d - n.dot(d) * n).norm();
          if (slide > m.max_slide) {
            m.max_slide = slide;
            m.slide_where = at(k, point);
          }
        }
        all += p;
        ++count;
      }
    }
    all /= static_cast<double>(count);
    if (k == 0) first_centroid = all;
    if (k == m.knots - 1) m.centroid_advance = (all - first_centroid).dot(forward);
    detector.feed(table.time[k], feet);
    std::swap(feet, previous);
    std::swap(in_contact, previous_contact);
  }

  auto vec = [&](int k, const int* cols) {
    const auto& r = table.rows[k];
    return Eigen::Vector3d(r[cols[0]], r[cols[1]], r[cols[2]]);
  };
  for (int k = 0; k + 1 < m.knots; ++k) {
    const double h = table.time[k + 1] - table.time[k];
    const Eigen::Vector3d predicted =
        0.5 * h * (vec(k, momentum) + vec(k + 1, momentum)) / settings.mass;
    const double e = (vec(k + 1, com) - vec(k, com) - predicted).norm();
    if (e > m.max_momentum_error || m.momentum_where.knot < 0) {
      m.max_momentum_error = e;
      m.momentum_where = at(k + 1, "");
    }
  }
  if (m.knots > 1 && m.t_last > m.t_first)
    m.com_velocity = (vec(m.knots - 1, com) - vec(0, com)).dot(forward) / (m.t_last - m.t_first);

  m.steps = detector.steps();
  m.steps_alternate = stepsAlternate(m.steps);
  return m;
}

// ---- JSON ------------------------------------------------------------------------------

namespace {

std::string locationJson(const MetricLocation& l) {
  if (l.knot < 0) return "null";
  std::string s = "{\"knot\": " + std::to_string(l.knot) + ", \"time\": " + jsonNumber(l.time);
  if (!l.point.empty()) s += ", \"point\": " + jsonEscape(l.point);
  return s + "}";
}

}  // namespace

std::string stepsJson(const std::vector<Step>& steps) {
  std::ostringstream os;
  os << "[";
  for (size_t i = 0; i < steps.size(); ++i) {
    const Step& s = steps[i];
    os << (i ? ", " : "") << "{\"foot\": " << jsonEscape(s.foot)
       << ", \"liftoff_time\": " << jsonNumber(s.liftoff_time)
       << ", \"touchdown_time\": " << jsonNumber(s.touchdown_time)
       << ", \"advance_m\": " << jsonNumber(s.advance_m) << "}";
  }
  os << "]";
  return os.str();
}

std::string metricsJson(const WalkingMetrics& m) {
  std::ostringstream os;
  os << "{\n"
     << "  \"knots\": " << m.knots << ",\n"
     << "  \"t_first\": " << jsonNumber(m.t_first) << ",\n"
     << "  \"t_last\": " << jsonNumber(m.t_last) << ",\n"
     << "  \"mass\": " << jsonNumber(m.mass) << ",\n"
     << "  \"weight\": " << jsonNumber(m.weight) << ",\n"
     << "  \"friction\": " << jsonNumber(m.friction) << ",\n"
     << "  \"lowest_height_m\": " << jsonNumber(m.lowest_height) << ",\n"
     << "  \"lowest_where\": " << locationJson(m.lowest_where) << ",\n"
     << "  \"max_cone_excess_rel\": " << jsonNumber(m.max_cone_excess) << ",\n"
     << "  \"cone_where\": " << locationJson(m.cone_where) << ",\n"
     << "  \"max_negative_normal_rel\": " << jsonNumber(m.max_negative_normal) << ",\n"
     << "  \"negative_normal_where\": " << locationJson(m.negative_normal_where) << ",\n"
     << "  \"max_slide_m\": " << jsonNumber(m.max_slide) << ",\n"
     << "  \"slide_where\": " << locationJson(m.slide_where) << ",\n"
     << "  \"max_momentum_error_m\": " << jsonNumber(m.max_momentum_error) << ",\n"
     << "  \"momentum_where\": " << locationJson(m.momentum_where) << ",\n"
     << "  \"num_steps\": " << m.steps.size() << ",\n"
     << "  \"steps\": " << stepsJson(m.steps) << ",\n"
     << "  \"steps_alternate\": " << (m.steps_alternate ? "true" : "false") << ",\n"
     << "  \"centroid_advance_m\": " << jsonNumber(m.centroid_advance) << ",\n"
     << "  \"com_velocity_mps\": " << jsonNumber(m.com_velocity) << "\n"
     << "}\n";
  return os.str();
}

}  // namespace ocelot::walking
