#include "penmime/clip.h"

#include <algorithm>
#include <cmath>

namespace penmime {

void Clip::allocate(int frames, bool with_scales) {
  frame_count = frames;
  const size_t n = static_cast<size_t>(frames) * joint_count();
  rotations.assign(n, Eigen::Quaternionf::Identity());
  translations.assign(n, Eigen::Vector3f::Zero());
  if (with_scales)
    scales.assign(n, Eigen::Vector3f::Ones());
  else
    scales.clear();
}

void frame_pose(const Clip& clip, int frame, Pose& out) {
  const int joints = clip.joint_count();
  const size_t base = static_cast<size_t>(frame) * joints;
  std::copy_n(clip.rotations.begin() + base, joints, out.rotations.begin());
  std::copy_n(clip.translations.begin() + base, joints, out.translations.begin());
  if (clip.has_scales() && !out.scales.empty())
    std::copy_n(clip.scales.begin() + base, joints, out.scales.begin());
}

void sample_clip(const Clip& clip, double t, Pose& out) {
  if (clip.frame_count <= 1) {
    frame_pose(clip, 0, out);
    return;
  }
  const double position = std::clamp(t / clip.frame_time, 0.0, double(clip.frame_count - 1));
  const int f0 = std::min(static_cast<int>(position), clip.frame_count - 2);
  const float u = static_cast<float>(position - f0);
  const int joints = clip.joint_count();
  const size_t a = static_cast<size_t>(f0) * joints, b = a + joints;
  for (int j = 0; j < joints; ++j) {
    out.rotations[j] = clip.rotations[a + j].slerp(u, clip.rotations[b + j]);
    out.translations[j] = (1 - u) * clip.translations[a + j] + u * clip.translations[b + j];
  }
  if (clip.has_scales() && !out.scales.empty())
    for (int j = 0; j < joints; ++j)
      out.scales[j] = (1 - u) * clip.scales[a + j] + u * clip.scales[b + j];
}

}  // namespace penmime
