#include "penmime/forward_kinematics.h"

#include <cassert>
#include "cpu_clones.h"

namespace penmime {

PENMIME_CPU_CLONES void forward_kinematics(const Skeleton& skeleton, const Pose& pose,
                                           const Eigen::Affine3f& root_parent,
                                           std::span<Eigen::Affine3f> world) {
  const int joints = skeleton.joint_count();
  assert(static_cast<int>(world.size()) >= joints && pose.joint_count() == joints);
  const bool scaled = !pose.scales.empty();
  for (int j = 0; j < joints; ++j) {
    Eigen::Matrix3f local = pose.rotations[j].toRotationMatrix();
    if (scaled) local *= pose.scales[j].asDiagonal();
    const int parent = skeleton.parents[j];
    const Eigen::Affine3f& p = parent < 0 ? root_parent : world[parent];
    // parent * local written into world[j] directly: no temporary 4x4 matrices.
    Eigen::Affine3f& out = world[j];
    out.linear().noalias() = p.linear() * local;
    out.translation().noalias() = p.linear() * pose.translations[j] + p.translation();
    out.makeAffine();
  }
}

}  // namespace penmime
