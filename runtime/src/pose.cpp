#include "penmime/pose.h"

namespace penmime {

void Pose::resize(int joints, bool with_scales) {
  rotations.assign(joints, Eigen::Quaternionf::Identity());
  translations.assign(joints, Eigen::Vector3f::Zero());
  if (with_scales)
    scales.assign(joints, Eigen::Vector3f::Ones());
  else
    scales.clear();
}

}  // namespace penmime
