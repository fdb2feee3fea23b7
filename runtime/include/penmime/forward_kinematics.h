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
  const Eigen::Vector4f p0 = p.col(0), p1 = p.col(1), p2 = p.col(2);
  Eigen::Matrix4f& m = out.matrix();
  m.col(0) = p0 * local(0, 0) + p1 * local(1, 0) + p2 * local(2, 0);
  m.col(1) = p0 * local(0, 1) + p1 * local(1, 1) + p2 * local(2, 1);
  m.col(2) = p0 * local(0, 2) + p1 * local(1, 2) + p2 * local(2, 2);
  m.col(3) = p0 * t.x() + p1 * t.y() + p2 * t.z() + p.col(3);
}

// world[j] = world[parent(j)] * T(translation_j) * R(rotation_j) * S(scale_j),
// with world[parent(root)] = root_parent. `world` must hold joint_count() entries.
void forward_kinematics(const Skeleton& skeleton, const Pose& pose,
                        const Eigen::Affine3f& root_parent, std::span<Eigen::Affine3f> world);

}  // namespace penmime
