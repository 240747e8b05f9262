#include <algorithm>
#include <cmath>
#include <limits>
#include <sstream>

#include "walking_robot.hpp"

namespace ocelot::walking {

std::string formatNumber(double v) {
  std::ostringstream os;
  os.precision(6);
  os << v;
  return os.str();
}

double finiteNumber(const Params& p, const std::string& key, const YAML::Node& n,
                    const std::string& what) {
  double v = 0;
  if (!readNumber(n, v)) p.fail(key, what + ": expected a number, got " + describeNode(n));
  if (!std::isfinite(v)) p.fail(key, what + ": " + n.Scalar() + " is not a finite number");
  return v;
}

void checkMapKeys(const Params& p, const std::string& key, const YAML::Node& n,
                  const std::vector<std::string>& valid, const std::string& what) {
  if (!n.IsMap()) p.fail(key, what + ": expected a map");
  for (auto it = n.begin(); it != n.end(); ++it) {
    const std::string k = it->first.Scalar();
    if (std::find(valid.begin(), valid.end(), k) != valid.end()) continue;
    const std::string near = closestMatch(k, valid);
    p.fail(key, what + ": unknown key '" + k + "'" +
                    (near.empty() ? "" : " (did you mean '" + near + "'?)"));
  }
}

int controlledJoint(const Params& p, const std::string& key, const robot::Model& model,
                    const std::string& name) {
  const auto& names = model.jointNames();
  auto it = std::find(names.begin(), names.end(), name);
  if (it == names.end()) {
    const std::string near = closestMatch(name, names);
    p.fail(key, "'" + name +
                    "' is not a controlled joint of the robot (not in urdf_robot's "
                    "'joints')" +
                    (near.empty() ? "" : "; did you mean '" + near + "'?"));
  }
  return static_cast<int>(it - names.begin());
}

}  // namespace ocelot::walking
