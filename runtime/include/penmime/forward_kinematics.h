#pragma once
// Forward kinematics: the one function that turns local joint transforms into
// world transforms (DESIGN §3). Used by the runtime, the pipeline and the editor.

#include <Eigen/Geometry>
#include <span>

#include "penmime/pose.h"
#include "penmime/skeleton.h"

namespace penmime {

// One joint's world transform from its parent's: parent * T(translation_j) *
// R(rotation_j) * S(scale_j). Column by column on the 4x4 matrices (each
// column four floats in one register): out.col(c) = sum_k parent.col(k) *
// local(k, c); the parent's last row (0 0 0 1) keeps the result affine.
// Always inlined: its callers are the update's CPU clones (cpu_clones.h).
EIGEN_ALWAYS_INLINE void joint_world(const Eigen::Affine3f& parent, const Pose& pose, int j,
                                     Eigen::Affine3f& out) {
  Eigen::Matrix3f local = pose.rotations[j].toRotationMatrix();
  if (!pose.scales.empty()) local *= pose.scales[j].asDiagonal();
  const Eigen::Vector3f& t = pose.translations[j];
  const Eigen::Matrix4f& p = parent.matrix();
  Eigen::Matrix4f& m = out.matrix();
  for (int c = 0; c < 3; ++c)
    m.col(c) = p.col(0) * local(0, c) + p.col(1) * local(1, c) + p.col(2) * local(2, c);
  m.col(3) = p.col(0) * t.x() + p.col(1) * t.y() + p.col(2) * t.z() + p.col(3);
}

// world[j] = world[parent(j)] * T(translation_j) * R(rotation_j) * S(scale_j),
// with world[parent(root)] = root_parent. `world` must hold joint_count() entries.
void forward_kinematics(const Skeleton& skeleton, const Pose& pose,
                        const Eigen::Affine3f& root_parent, std::span<Eigen::Affine3f> world);

}  // namespace penmime
