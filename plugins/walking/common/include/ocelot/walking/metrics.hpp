#pragma once
// Measurements of a walking trajectory: contact-point heights, friction cone,
// sliding in contact, momentum consistency and the steps taken. They work on a
// table of knots with the columns of trajectory.csv (docs/output-formats.md,
// "Walking problems"); the step detector also runs incrementally, one knot at a
// time, inside the receding-horizon driver (the walking_steps hook).
//
// Definitions (all thresholds are settings):
// - height of a point: h(p) of the walking surface (flat ground z = 0 when none is
//   given); normal n(p) the third column of the surface frame R_plane(p);
//   normal force f_n = n . f, tangential force f_t = f - f_n n.
// - a point is in contact when h < contact_height AND f_n > contact_force_fraction m g.
// - a foot is down when all its points have h < contact_height (forces not
//   considered); it is lifted when all its points have h >= lift_height AND
//   f_n < force_fraction m g.
// - a step of a foot: the foot is down, then lifted (possibly after knots where it
//   is neither), then down again. liftoff_time is the time of the last knot at
//   which the foot was down before it lifted; touchdown_time the time of the first
//   knot at which it is down again; advance_m the displacement of the centroid of
//   the foot's points between those two knots, along `direction`. A foot that
//   rises but comes down again without having been lifted makes no step.
#include <Eigen/Core>
#include <array>
#include <string>
#include <vector>

#include "ocelot/walking/resources.hpp"

namespace ocelot::walking {

// A table of knots: a time column and named columns (trajectory.csv's header).
struct KnotTable {
  std::string source;                     // file name (or a description) for messages
  std::vector<std::string> names;         // column names, without "time"
  std::vector<double> time;               // one per knot
  std::vector<std::vector<double>> rows;  // rows[k][column], same order as names

  int numKnots() const { return static_cast<int>(rows.size()); }
  // Index of a column, or -1.
  int find(const std::string& name) const;
  // Index of a column; Error "<source>:1: missing column '<name>'" when absent.
  int require(const std::string& name) const;
  // Append a knot; `values` in the order of `names` (Error on a size mismatch).
  void addRow(double t, std::vector<double> values);
};

// Reads trajectory.csv with the core's reader (ocelot/run_files.hpp): a header row
// whose first column is "time", then one row of finite numbers per knot; a last line
// without a line end (cut while written) is left out. Throws ocelot::Error
// "file:line: what" for a missing or unreadable file, an empty file, a header
// without "time" first or with a duplicate name, rows with more or fewer fields than
// the header (ragged rows) and fields that are not numbers (naming the column).
KnotTable readTrajectoryCsv(const std::string& path);

// Positions and forces of the points of one foot at one knot (world, m and N).
struct FootSample {
  std::vector<Eigen::Vector3d> positions;
  std::vector<Eigen::Vector3d> forces;
};

// The columns of the contact points of the feet `left` and `right` in a table:
// `<foot>_<i>_p{x,y,z}` and `<foot>_<i>_f{x,y,z}`, i = 0 .. N-1 (as many as
// `<foot>_<i>_px` exist). Errors name the first missing column.
class ContactColumns {
 public:
  explicit ContactColumns(const KnotTable& table);
  const std::vector<std::string>& feet() const { return feet_; }
  // The samples of every foot at knot k (same order as feet()).
  void sample(const KnotTable& table, int k, std::vector<FootSample>& out) const;

 private:
  std::vector<std::string> feet_;
  // Per foot, per point: the column indices of px, py, pz, fx, fy, fz.
  std::vector<std::vector<std::array<int, 6>>> columns_;
};

// Height and normal of the surface at p (flat ground z = 0 when surface is null).
double surfaceHeightAt(const WalkingSurface* surface, const Eigen::Vector3d& p);
Eigen::Vector3d surfaceNormalAt(const WalkingSurface* surface, const Eigen::Vector3d& p);

struct Step {
  std::string foot;
  double liftoff_time = 0.0;
  double touchdown_time = 0.0;
  double advance_m = 0.0;
};

struct StepSettings {
  double weight = 0.0;           // m g [N], > 0
  double contact_height = 1e-3;  // a foot is down when all its points are below [m]
  double lift_height = 0.01;     // lifted: all points at least this high [m] ...
  double force_fraction = 0.01;  // ... and all normal forces below this fraction of m g
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // advance_m is measured along it
  const WalkingSurface* surface = nullptr;               // null: flat ground z = 0
};

// Detects steps knot by knot (definition at the top of this file).
class StepDetector {
 public:
  // Throws Error for an empty foot list or invalid settings (weight <= 0, thresholds
  // <= 0, zero direction, lift_height < contact_height).
  StepDetector(std::vector<std::string> feet, const StepSettings& settings);
  // Feed the next knot (times increasing); `feet` in the order given to the
  // constructor. Returns the steps completed at this knot (usually none; one per
  // foot that lands). Error when the samples do not match the feet.
  std::vector<Step> feed(double time, const std::vector<FootSample>& feet);
  const std::vector<Step>& steps() const { return steps_; }
  const std::vector<std::string>& feet() const { return names_; }
  // True while the foot is lifted (a step has started but not landed).
  bool inSwing(const std::string& foot) const;
  const StepSettings& settings() const { return settings_; }

 private:
  enum class Phase { Unknown, Down, Leaving, Lifted };
  struct FootState {
    Phase phase = Phase::Unknown;
    double down_time = 0.0;  // last knot at which the foot was down
    Eigen::Vector3d down_centroid = Eigen::Vector3d::Zero();
  };
  std::vector<std::string> names_;
  StepSettings settings_;
  Eigen::Vector3d direction_;  // unit
  std::vector<FootState> state_;
  std::vector<Step> steps_;
};

// True when no two consecutive steps are of the same foot (also for 0 or 1 step).
bool stepsAlternate(const std::vector<Step>& steps);

struct MetricsSettings {
  double mass = 0.0;                     // robot mass [kg], > 0; the weight is mass * kGravity
  double friction = 0.3;                 // mu of the cone |f_t| <= mu f_n
  double contact_height = 1e-3;          // contact for the slide: h below this [m] ...
  double contact_force_fraction = 0.01;  // ... and f_n above this fraction of m g
  double lift_height = 0.01;             // steps: see StepSettings
  double step_force_fraction = 0.01;
  Eigen::Vector3d direction = Eigen::Vector3d::UnitX();  // forward, for advances and velocity
  const WalkingSurface* surface = nullptr;               // null: flat ground z = 0
};

// Where a worst value occurred: knot index, its time and the point ("left_2");
// knot -1 when there was nothing to measure.
struct MetricLocation {
  int knot = -1;
  double time = 0.0;
  std::string point;
};

struct WalkingMetrics {
  int knots = 0;
  double t_first = 0.0, t_last = 0.0;
  double mass = 0.0, weight = 0.0, friction = 0.0;
  // Lowest h(p) over all points and knots [m] (negative: below the surface).
  double lowest_height = 0.0;
  MetricLocation lowest_where;
  // max (|f_t| - mu f_n) / (m g) over all points and knots (<= 0: inside the cone).
  double max_cone_excess = 0.0;
  MetricLocation cone_where;
  // max(0, -f_n) / (m g): the worst pull (negative normal force), 0 when none.
  double max_negative_normal = 0.0;
  MetricLocation negative_normal_where;
  // Largest tangential displacement [m] of a point between consecutive knots k-1
  // and k at both of which it is in contact; where = knot k. 0 when none.
  double max_slide = 0.0;
  MetricLocation slide_where;
  // max_k |com_{k+1} - com_k - (t_{k+1} - t_k) (h_k + h_{k+1}) / (2 m)| [m], h the
  // linear momentum; where = knot k + 1.
  double max_momentum_error = 0.0;
  MetricLocation momentum_where;
  std::vector<Step> steps;
  bool steps_alternate = true;
  // Mean of all contact points, last knot minus first, along `direction` [m].
  double centroid_advance = 0.0;
  // (com(last) - com(first)) . direction / (t_last - t_first) [m/s]; 0 for one knot.
  double com_velocity = 0.0;
};

// Throws Error for a table without knots, missing columns (named) or invalid settings.
WalkingMetrics computeMetrics(const KnotTable& table, const MetricsSettings& settings);

// The metrics as a JSON object (numbers with 10 significant digits, null for NaN/Inf).
std::string metricsJson(const WalkingMetrics& m);
// The steps as a JSON array [{"foot", "liftoff_time", "touchdown_time", "advance_m"}, ...].
std::string stepsJson(const std::vector<Step>& steps);

}  // namespace ocelot::walking
