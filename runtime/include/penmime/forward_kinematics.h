#pragma once
// Forward kinematics: the one function that turns local joint transforms into
// world transforms (DESIGN §3). Used by the runtime, the pipeline and the editor.

#include <Eigen/Geometry>
#include <span>

#include "penmime/pose.h"
#include "penmime/skeleton.h"

namespace penmime {

// One joint's world transform from its parent's: parent * T(translation_j) *
// R(rotation_j) * S(scale_j), written into `out` with no temporary 4x4 matrices.
// Always inlined: its callers are the update's CPU clones (cpu_clones.h).
EIGEN_ALWAYS_INLINE void joint_world(const Eigen::Affine3f& parent, const Pose& pose, int j,
                                     Eigen::Affine3f& out) {
  Eigen::Matrix3f local = pose.rotations[j].toRotationMatrix();
  if (!pose.scales.empty()) local *= pose.scales[j].asDiagonal();
  out.linear().noalias() = parent.linear() * local;
  out.translation().noalias() = parent.linear() * pose.translations[j] + parent.translation();
  out.makeAffine();
}

// world[j] = world[parent(j)] * T(translation_j) * R(rotation_j) * S(scale_j),
// with world[parent(root)] = root_parent. `world` must hold joint_count() entries.
void forward_kinematics(const Skeleton& skeleton, const Pose& pose,
                        const Eigen::Affine3f& root_parent, std::span<Eigen::Affine3f> world);

}  // namespace penmime
