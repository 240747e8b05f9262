#include "ocelot/walking/resources.hpp"

#include "ocelot/error.hpp"

namespace ocelot::walking {

RobotResource::~RobotResource() = default;
WalkingSurface::~WalkingSurface() = default;

int RobotResource::numPoints() const {
  int n = 0;
  for (const auto& f : feet) n += static_cast<int>(f.points.size());
  return n;
}

const Foot& RobotResource::foot(const std::string& name, const std::string& requester) const {
  for (const auto& f : feet)
    if (f.name == name) return f;
  throw ConfigError("plugin '" + requester + "': the robot has no foot named '" + name + "'");
}

}  // namespace ocelot::walking
