#pragma once
// What `ocelot view DIR` draws (docs/viewer.md). A resource or a problem component that can show
// itself implements Visual: given the columns of a run's trajectory.csv it returns a VisualTrack,
// which describes the geometry once (links made of primitive shapes, contact points, marker
// points) and turns each trajectory row into poses and positions in the world. `ocelot run`
// records both as it goes (visual_record.hpp); the viewer reads only that record, so the
// kinematics stay with the plugin and no plugin runs when a run is viewed.
#include <memory>
#include <string>
#include <vector>

namespace ocelot {

// A primitive shape, placed in its link's frame.
struct VisualShape {
  enum class Type { Box, Cylinder, Sphere, Capsule };
  Type type = Type::Box;
  // Box: edge lengths x, y, z. Cylinder: radius, length (along the shape's z axis). Sphere:
  // radius. Capsule: radius, length between the two hemisphere centres (along z). [m]
  double size[3] = {0, 0, 0};
  double position[3] = {0, 0, 0};         // shape origin in the link frame [m]
  double quaternion[4] = {1, 0, 0, 0};    // w, x, y, z: shape orientation in the link frame
  double rgba[4] = {0.7, 0.7, 0.7, 1.0};  // colour, each in [0, 1]
  // True when the shape stands in for geometry that is not drawn as such (e.g. a mesh).
  bool substitute = false;
};

struct VisualLink {
  std::string name;
  std::vector<VisualShape> shapes;  // may be empty (a frame only)
};

struct VisualPoint {
  std::string name;   // identifier, e.g. "com"
  std::string label;  // shown in the page's legend
  double rgba[4] = {1, 0, 0, 1};
};

struct VisualDescription {
  std::vector<VisualLink> links;      // the first link of a robot is its floating base
  std::vector<std::string> contacts;  // contact points, each with a position and a force per row
  std::vector<VisualPoint> points;    // marker points (CoM, centroid reference, ...)
  // What could not be shown and why (e.g. no force columns); printed by `ocelot view`.
  std::vector<std::string> notes;
};

// One trajectory row in the world frame (z up).
struct VisualFrame {
  std::vector<double> link_poses;  // 7 per link: x, y, z, qw, qx, qy, qz
  std::vector<double> contacts;    // 6 per contact: px, py, pz, fx, fy, fz [m, N]; NaN: unknown
  std::vector<double> points;      // 3 per point [m]; NaN: unknown at this row
};

class VisualTrack {
 public:
  virtual ~VisualTrack();
  virtual const VisualDescription& description() const = 0;
  // `row` holds one value per column given to Visual::visualTrack (time first). Fills `out`
  // with the sizes the description implies.
  virtual void frame(const double* row, VisualFrame& out) const = 0;
};

class Visual {
 public:
  virtual ~Visual();
  // A track for a trajectory with these columns (trajectory.csv's header). Throws Error naming
  // the missing columns when the trajectory lacks what the track needs.
  virtual std::unique_ptr<VisualTrack> visualTrack(
      const std::vector<std::string>& columns) const = 0;
};

}  // namespace ocelot
