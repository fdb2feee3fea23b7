#include "penmime/forward_kinematics.h"

#include <cassert>
#include "cpu_clones.h"

namespace penmime {

PENMIME_CPU_CLONES void forward_kinematics(const Skeleton& skeleton, const Pose& pose,
                                           const Eigen::Affine3f& root_parent,
                                           std::span<Eigen::Affine3f> world) {
  const int joints = skeleton.joint_count();
  assert(static_cast<int>(world.size()) >= joints && pose.joint_count() == joints);
  for (int j = 0; j < joints; ++j) {
    const int parent = skeleton.parents[j];
    joint_world(parent < 0 ? root_parent : world[parent], pose, j, world[j]);
  }
}

}  // namespace penmime
