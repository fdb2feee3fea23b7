#include "penmime/pipeline/figure_recording.h"

namespace penmime {

void record_frame(const Figure& figure, Clip& clip, int frame) {
  const auto world = figure.world_transforms();
  const Skeleton& s = clip.skeleton;
  for (int j = 0; j < s.joint_count(); ++j) {
    const Eigen::Affine3f local =
        s.parents[j] < 0 ? world[j] : world[s.parents[j]].inverse() * world[j];
    const size_t i = size_t(frame) * s.joint_count() + j;
    clip.rotations[i] = Eigen::Quaternionf(local.rotation()).normalized();
    clip.translations[i] = local.translation();
  }
}

}  // namespace penmime
