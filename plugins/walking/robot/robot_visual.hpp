#pragma once
// The walking robot as `ocelot view` draws it (core interface ocelot/visual.hpp): the URDF's
// primitive shapes, capsules for links that have only meshes, link poses by forward kinematics of
// each trajectory row, the contact points with their forces, the CoM and the contact centroid.
#include <memory>
#include <string>
#include <vector>

#include "ocelot/visual.hpp"
#include "ocelot/walking/resources.hpp"

namespace ocelot::walking {

// The resource `urdf_robot` builds. The URDF's visuals are read when a track is asked for.
class VisualRobotResource : public RobotResource, public Visual {
 public:
  std::unique_ptr<VisualTrack> visualTrack(const std::vector<std::string>& columns) const override;
};

// The links of the URDF at `urdf_path` as drawn (base link first, then depth first from the URDF
// root; links without any geometry are left out, except the base): a link's box, cylinder and
// sphere visuals when it has any, else, when it has only meshes, a capsule of `capsule_radius`
// from its origin to each child joint origin whose subtree has geometry (or, when none has, to
// every child joint origin, or to its centre of mass), or a sphere when none of those is away
// from the origin. Throws ConfigError when the file cannot be parsed.
std::vector<VisualLink> urdfVisualLinks(const std::string& urdf_path, const std::string& base_link,
                                        double capsule_radius);

}  // namespace ocelot::walking
