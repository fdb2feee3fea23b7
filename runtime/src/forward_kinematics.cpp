#include "penmime/forward_kinematics.h"

#include <cassert>

namespace penmime {

void forward_kinematics(const Skeleton& skeleton, const Pose& pose,
                        const Eigen::Affine3f& root_parent, std::span<Eigen::Affine3f> world) {
  const int joints = skeleton.joint_count();
  assert(static_cast<int>(world.size()) >= joints && pose.joint_count() == joints);
  const bool scaled = !pose.scales.empty();
  for (int j = 0; j < joints; ++j) {
    Eigen::Affine3f local;
    local.linear() = pose.rotations[j].toRotationMatrix();
    if (scaled) local.linear() *= pose.scales[j].asDiagonal();
    local.translation() = pose.translations[j];
    local.makeAffine();
    const int parent = skeleton.parents[j];
    world[j] = (parent < 0 ? root_parent : world[parent]) * local;
  }
}

}  // namespace penmime
