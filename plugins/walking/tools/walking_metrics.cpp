// ocelot-walking-metrics: measures a walking trajectory (trajectory.csv) and checks
// it against limits. Prints the metrics as JSON; exit 0 when every given limit
// holds, 1 when one fails (each named on stderr), 2 on bad input.
#include <sys/stat.h>

#include <cmath>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <sstream>
#include <string>
#include <vector>

#include "ocelot/walking/metrics.hpp"

namespace {

using namespace ocelot::walking;

const char* kUsage =
    "usage: ocelot-walking-metrics DIR|trajectory.csv --mass KG [options]\n"
    "\n"
    "Measures a walking trajectory (DIR/trajectory.csv of `ocelot run`) and prints the\n"
    "metrics as JSON (docs/walking.md). Exit status: 0 when every limit given holds, 1\n"
    "when one fails (each failed check is named on stderr), 2 on bad input.\n"
    "\n"
    "  --mass KG                      robot mass (required); the weight is m g, g = 9.81\n"
    "  --friction MU                  friction coefficient of the cone (default 0.3)\n"
    "  --contact-height H             a point is in contact below H [m] (default 0.001)\n"
    "  --force-fraction F             ... and with a normal force above F m g (default\n"
    "                                 0.01); also the largest force on a lifted foot\n"
    "  --lift-height H                a foot is lifted when all its points are at least\n"
    "                                 H high [m] (default 0.01)\n"
    "limits (each checked only when given):\n"
    "  --max-below D                  no point lower than D [m] below the surface\n"
    "  --max-cone E                   friction-cone excess (|f_t| - mu f_n) / (m g) <= E\n"
    "  --max-slide S                  a point in contact slides at most S [m] per knot\n"
    "  --max-momentum-error E         |com' - h_lin / m| integrated per knot <= E [m]\n"
    "  --min-steps N                  at least N steps\n"
    "  --min-centroid-advance M       the contact-points centroid advances at least M [m]\n"
    "  --com-velocity V               mean forward CoM velocity within the tolerance of V\n"
    "  --com-velocity-tolerance T     relative: |v - V| <= T |V| (absolute in m/s when\n"
    "                                 V = 0; default 0.3)\n"
    "  --alternating                  the steps alternate between the feet\n";

struct BadInput {
  std::string message;
};

double number(const std::string& option, const std::string& text) {
  char* end = nullptr;
  const double v = std::strtod(text.c_str(), &end);
  if (text.empty() || end != text.c_str() + text.size() || !std::isfinite(v))
    throw BadInput{option + ": '" + text + "' is not a number"};
  return v;
}

std::string where(const MetricLocation& l) {
  if (l.knot < 0) return "";
  std::ostringstream os;
  os << " at knot " << l.knot << " (t " << l.time << " s)";
  if (!l.point.empty()) os << ", point " << l.point;
  return os.str();
}

bool isDirectory(const std::string& path) {
  struct stat st;
  return ::stat(path.c_str(), &st) == 0 && S_ISDIR(st.st_mode);
}

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> args(argv + 1, argv + argc);
  std::string input;
  MetricsSettings settings;
  bool have_mass = false;
  std::optional<double> max_below, max_cone, max_slide, max_momentum, min_advance, velocity;
  std::optional<int> min_steps;
  double velocity_tolerance = 0.3;
  bool velocity_tolerance_given = false, alternating = false;
  try {
    for (size_t i = 0; i < args.size(); ++i) {
      const std::string& a = args[i];
      if (a == "--help" || a == "-h") {
        std::cout << kUsage;
        return 0;
      }
      if (a == "--alternating") {
        alternating = true;
        continue;
      }
      if (a.rfind("--", 0) == 0) {
        if (i + 1 >= args.size()) throw BadInput{a + ": missing value"};
        const std::string& v = args[++i];
        if (a == "--mass") {
          settings.mass = number(a, v);
          if (!(settings.mass > 0)) throw BadInput{"--mass: must be positive"};
          have_mass = true;
        } else if (a == "--friction") {
          settings.friction = number(a, v);
          if (!(settings.friction > 0)) throw BadInput{"--friction: must be positive"};
        } else if (a == "--contact-height") {
          settings.contact_height = number(a, v);
          if (!(settings.contact_height > 0)) throw BadInput{"--contact-height: must be positive"};
        } else if (a == "--force-fraction") {
          settings.contact_force_fraction = settings.step_force_fraction = number(a, v);
          if (!(settings.contact_force_fraction > 0))
            throw BadInput{"--force-fraction: must be positive"};
        } else if (a == "--lift-height") {
          settings.lift_height = number(a, v);
          if (!(settings.lift_height > 0)) throw BadInput{"--lift-height: must be positive"};
        } else if (a == "--max-below") {
          max_below = number(a, v);
        } else if (a == "--max-cone") {
          max_cone = number(a, v);
        } else if (a == "--max-slide") {
          max_slide = number(a, v);
        } else if (a == "--max-momentum-error") {
          max_momentum = number(a, v);
        } else if (a == "--min-steps") {
          const double n = number(a, v);
          if (n < 0 || n != std::floor(n))
            throw BadInput{"--min-steps: '" + v + "' is not a count"};
          min_steps = static_cast<int>(n);
        } else if (a == "--min-centroid-advance") {
          min_advance = number(a, v);
        } else if (a == "--com-velocity") {
          velocity = number(a, v);
        } else if (a == "--com-velocity-tolerance") {
          velocity_tolerance = number(a, v);
          velocity_tolerance_given = true;
          if (velocity_tolerance < 0) throw BadInput{"--com-velocity-tolerance: must be >= 0"};
        } else {
          throw BadInput{"unknown option '" + a + "'"};
        }
        continue;
      }
      if (!input.empty())
        throw BadInput{"more than one input given ('" + input + "', '" + a + "')"};
      input = a;
    }
    if (input.empty()) throw BadInput{"no input: give a run directory or a trajectory.csv"};
    if (!have_mass) throw BadInput{"--mass KG is required (the robot's weight scales the forces)"};
    if (velocity_tolerance_given && !velocity)
      throw BadInput{"--com-velocity-tolerance needs --com-velocity"};
    if (settings.lift_height < settings.contact_height)
      throw BadInput{"--lift-height must be at least --contact-height"};
  } catch (const BadInput& e) {
    std::cerr << "ocelot-walking-metrics: " << e.message << "\n\n" << kUsage;
    return 2;
  }

  WalkingMetrics m;
  try {
    const std::string path = isDirectory(input) ? input + "/trajectory.csv" : input;
    m = computeMetrics(readTrajectoryCsv(path), settings);
  } catch (const std::exception& e) {
    std::cerr << "ocelot-walking-metrics: " << e.what() << "\n";
    return 2;
  }
  std::cout << metricsJson(m);

  std::vector<std::string> failed;
  auto check = [&](bool ok, const std::string& what) {
    if (!ok) failed.push_back(what);
  };
  std::ostringstream os;
  auto text = [&](auto... parts) {
    os.str("");
    (os << ... << parts);
    return os.str();
  };
  if (max_below)
    check(m.lowest_height >= -*max_below,
          text("max-below: the lowest point is ", -m.lowest_height, " m below the surface",
               where(m.lowest_where), " (limit ", *max_below, " m)"));
  if (max_cone)
    check(m.max_cone_excess <= *max_cone,
          text("max-cone: the friction-cone excess is ", m.max_cone_excess, " of the weight",
               where(m.cone_where), " (limit ", *max_cone, ")"));
  if (max_slide)
    check(m.max_slide <= *max_slide,
          text("max-slide: a point in contact slides ", m.max_slide, " m", where(m.slide_where),
               " (limit ", *max_slide, " m)"));
  if (max_momentum)
    check(m.max_momentum_error <= *max_momentum,
          text("max-momentum-error: the CoM moves ", m.max_momentum_error,
               " m away from the integrated momentum", where(m.momentum_where), " (limit ",
               *max_momentum, " m)"));
  if (min_steps)
    check(static_cast<int>(m.steps.size()) >= *min_steps,
          text("min-steps: ", m.steps.size(), " steps (at least ", *min_steps, " required)"));
  if (min_advance)
    check(m.centroid_advance >= *min_advance,
          text("min-centroid-advance: the contact-points centroid advances ", m.centroid_advance,
               " m (at least ", *min_advance, " m required)"));
  if (velocity) {
    const double tol =
        *velocity == 0 ? velocity_tolerance : velocity_tolerance * std::abs(*velocity);
    check(std::abs(m.com_velocity - *velocity) <= tol,
          text("com-velocity: the mean CoM velocity is ", m.com_velocity, " m/s (expected ",
               *velocity, " +- ", tol, " m/s)"));
  }
  if (alternating) {
    std::string feet;
    for (const Step& s : m.steps) feet += (feet.empty() ? "" : ", ") + s.foot;
    check(m.steps_alternate, "alternating: the steps do not alternate (" + feet + ")");
  }
  for (const auto& f : failed) std::cerr << "ocelot-walking-metrics: FAILED " << f << "\n";
  return failed.empty() ? 0 : 1;
}
