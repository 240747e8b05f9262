// Structural dependencies of every function, from the tree alone.
#include "ocelot/robot/sparsity.hpp"

#include <algorithm>

#include "impl.hpp"

namespace ocelot::robot {

using detail::JointType;
using detail::ModelImpl;

namespace {

void addRange(std::vector<int>& out, int begin, int end) {
  for (int c = begin; c < end; ++c) out.push_back(c);
}

/// q columns of the joints between body a and body b (both sides of the common ancestor).
std::vector<int> pathColumns(const ModelImpl& m, int a, int b, bool revolute_only) {
  std::vector<int> cols;
  while (a != b) {
    int& k = m.bodies[a].depth >= m.bodies[b].depth ? a : b;
    if (!revolute_only || m.bodies[k].type == JointType::kRevolute) cols.push_back(m.qIndex(k));
    k = m.bodies[k].parent;
  }
  std::sort(cols.begin(), cols.end());
  return cols;
}

Dependencies worldDependencies(const ModelImpl& m, FrameIndex frame, bool position) {
  detail::checkFrame(m, frame);
  const std::vector<int> chain = pathColumns(m, m.frames[frame].body, 0, !position);
  Dependencies dep;
  addRange(dep.hessian, 3, 7);
  dep.hessian.insert(dep.hessian.end(), chain.begin(), chain.end());
  if (position) addRange(dep.jacobian, 0, 3);
  dep.jacobian.insert(dep.jacobian.end(), dep.hessian.begin(), dep.hessian.end());
  return dep;
}

Dependencies relativeDependencies(const ModelImpl& m, FrameIndex a, FrameIndex b, bool position) {
  detail::checkFrame(m, a);
  detail::checkFrame(m, b);
  Dependencies dep;
  dep.jacobian = pathColumns(m, m.frames[a].body, m.frames[b].body, !position);
  dep.hessian = dep.jacobian;
  return dep;
}

}  // namespace

Dependencies framePositionDependencies(const Model& model, FrameIndex frame) {
  return worldDependencies(model.impl(), frame, true);
}

Dependencies frameRotationDependencies(const Model& model, FrameIndex frame) {
  return worldDependencies(model.impl(), frame, false);
}

Dependencies relativePositionDependencies(const Model& model, FrameIndex a, FrameIndex b) {
  return relativeDependencies(model.impl(), a, b, true);
}

Dependencies relativeRotationDependencies(const Model& model, FrameIndex a, FrameIndex b) {
  return relativeDependencies(model.impl(), a, b, false);
}

Dependencies centerOfMassDependencies(const Model& model) {
  const ModelImpl& m = model.impl();
  Dependencies dep;
  addRange(dep.hessian, 3, 7);
  std::vector<int> joints;
  for (std::size_t k = 1; k < m.bodies.size(); ++k) {
    // A joint moves mass iff its subtree has mass.
    double subtree_mass = 0.0;
    for (int i = static_cast<int>(k); i < m.bodies[k].subtree_end; ++i)
      subtree_mass += m.bodies[i].mass;
    if (subtree_mass > 0.0) joints.push_back(m.qIndex(static_cast<int>(k)));
  }
  std::sort(joints.begin(), joints.end());
  dep.hessian.insert(dep.hessian.end(), joints.begin(), joints.end());
  addRange(dep.jacobian, 0, 3);
  dep.jacobian.insert(dep.jacobian.end(), dep.hessian.begin(), dep.hessian.end());
  return dep;
}

Dependencies centroidalMomentumDependencies(const Model& model) {
  const ModelImpl& m = model.impl();
  Dependencies dep;
  addRange(dep.jacobian, 3, m.nq + m.nv);
  dep.hessian = dep.jacobian;
  return dep;
}

}  // namespace ocelot::robot
