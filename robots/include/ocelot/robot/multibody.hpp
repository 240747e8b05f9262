// Rigid-body model of a floating-base robot: loading (Model) and evaluation caches (Data).
//
// Conventions (shared with the planner; do not change):
//   q  (nq = 7 + n) = [ p_B (3, world), rho (4: w, x, y, z), s (n, controlled joints) ]
//   nu (nv = 6 + n) = [ v_B (3, base linear velocity in BODY coordinates),
//                       omega_B (3, base angular velocity in BODY coordinates), sdot (n) ]
//   The base rotation is R(rho), the homogeneous quadratic form of the quaternion
//   (R00 = w^2+x^2-y^2-z^2, ...). It is a rotation matrix only for |rho| = 1; the planner
//   enforces the norm separately. Derivatives w.r.t. rho are ordinary derivatives in R^4.
//
// Model is immutable and shared (std::shared_ptr<const Model>). Data holds every cache of one
// evaluation, sized once at construction; evaluation never allocates. Use one Data per thread.
#pragma once

#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

namespace ocelot::robot {

/// Every error of this library (bad URDF, unknown names, unsupported joints, NaN input, size
/// mismatch). The message names the file and the offending name.
class ModelError : public std::runtime_error {
 public:
  explicit ModelError(const std::string& message) : std::runtime_error(message) {}
};

/// How to build a Model from a URDF file.
struct ModelOptions {
  /// Path of the URDF file.
  std::string urdf_path;
  /// Link used as floating base. Empty: the URDF root link. Any link may be chosen: the tree is
  /// re-rooted there (joints between the base and the URDF root are traversed in reverse).
  std::string base_link;
  /// Controlled joints, in the order of s. Supported types: revolute, prismatic, and continuous
  /// (treated as revolute with infinite limits). Fixed, floating and planar joints cannot be
  /// controlled.
  std::vector<std::string> joints;
  /// Positions of locked (non-controlled) revolute/continuous/prismatic joints. Joints neither
  /// controlled nor listed here are locked at 0. Locked and fixed joints are folded into rigid
  /// bodies.
  std::map<std::string, double> locked_joint_positions;
  /// Frames the caller intends to use. Every URDF link is a frame anyway; names listed here are
  /// validated at load time (ModelError with close matches) so mistakes surface early.
  std::vector<std::string> frames;
};

namespace detail {
struct ModelImpl;
struct DataImpl;
}  // namespace detail

/// Index of a frame (a URDF link, possibly merged into a rigid body). Obtain with
/// Model::frameIndex().
using FrameIndex = int;

class Model {
 public:
  ~Model();
  Model(const Model&) = delete;
  Model& operator=(const Model&) = delete;

  /// Size of q: 7 + numJoints().
  int nq() const;
  /// Size of nu: 6 + numJoints().
  int nv() const;
  /// Number of controlled joints n.
  int numJoints() const;
  /// Total mass [kg] (sum over all links, including those behind locked joints).
  double mass() const;

  const std::string& urdfPath() const;
  const std::string& baseLink() const;
  /// Controlled joints in the order of s.
  const std::vector<std::string>& jointNames() const;
  /// Index of a controlled joint in s (not in q: add 7 for q, 6 for nu). Throws ModelError with
  /// close matches if unknown.
  int jointIndex(const std::string& name) const;
  /// Joint position limits (radians or metres; +-infinity for continuous joints).
  const std::vector<double>& jointLowerLimits() const;
  const std::vector<double>& jointUpperLimits() const;
  /// Joint velocity limits from the URDF (<limit velocity>, positive; +infinity for a continuous
  /// joint without <limit>).
  const std::vector<double>& jointVelocityLimits() const;

  /// Every URDF link is a frame. Throws ModelError listing close matches if unknown.
  FrameIndex frameIndex(const std::string& name) const;
  bool hasFrame(const std::string& name) const;
  int numFrames() const;
  const std::string& frameName(FrameIndex frame) const;

  /// Neutral configuration: base at the origin, identity quaternion, s = 0.
  std::vector<double> neutralConfiguration() const;

  /// Internal representation (not part of the stable API).
  const detail::ModelImpl& impl() const { return *impl_; }

 private:
  explicit Model(std::unique_ptr<detail::ModelImpl> impl);
  friend std::shared_ptr<const Model> loadModel(const ModelOptions& options);
  std::unique_ptr<detail::ModelImpl> impl_;
};

/// Parses the URDF and builds the model. Throws ModelError for: a missing, malformed or
/// non-regular file (read with ocelot::readInputFile: no device or fifo, a size limit); an
/// unknown base link, joint or frame name (with close matches); a controlled joint that is
/// fixed or of an unsupported type, or whose velocity or effort limit is not positive and
/// finite, or whose position limits are not finite with lower <= upper; a duplicate controlled
/// joint; a locked position given for a controlled, fixed or unknown joint; an unsupported
/// (floating/planar) joint anywhere in the tree; a link with two parent joints, a joint from a
/// link to itself, a link not connected to the base (a cycle), a tree deeper than 1000 links;
/// an <inertial> whose mass is not positive and finite or whose inertia is not finite, positive
/// definite and within the triangle inequality; a non-finite joint origin or axis; a zero
/// total mass. A link without <inertial> is massless.
std::shared_ptr<const Model> loadModel(const ModelOptions& options);

/// Every cache of one evaluation for one Model. Allocates once here, never afterwards.
/// Not thread-safe itself: use one Data per thread (or per knot).
class Data {
 public:
  explicit Data(const Model& model);
  ~Data();
  Data(Data&&) noexcept;
  Data& operator=(Data&&) noexcept;
  Data(const Data&);
  Data& operator=(const Data&);

  /// Internal representation (not part of the stable API).
  detail::DataImpl& impl() { return *impl_; }
  const detail::DataImpl& impl() const { return *impl_; }

 private:
  std::unique_ptr<detail::DataImpl> impl_;
};

}  // namespace ocelot::robot
