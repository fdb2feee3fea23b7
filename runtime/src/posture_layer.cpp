#include "penmime/posture_layer.h"

#include <algorithm>
#include <numbers>

namespace penmime {

std::vector<int> lean_joints(const Skeleton& skeleton, int pelvis,
                             std::span<const Eigen::Affine3f> world) {
  auto above_pelvis = [&](int j) {
    for (int p = skeleton.parents[j]; p >= 0; p = skeleton.parents[p])
      if (p == pelvis) return true;
    return false;
  };
  int top = -1;
  for (int j = 0; j < skeleton.joint_count(); ++j)
    if (above_pelvis(j) && (top < 0 || world[j].translation().y() > world[top].translation().y()))
      top = j;
  std::vector<int> path;  // pelvis (exclusive) up to top (exclusive)
  if (top < 0) return path;
  for (int j = skeleton.parents[top]; j != pelvis; j = skeleton.parents[j]) path.push_back(j);
  std::reverse(path.begin(), path.end());
  if (path.size() > kMaxLeanJoints) path.resize(kMaxLeanJoints);
  return path;
}

void lean_spine(std::span<const int> spine, const Eigen::Quaternionf& pelvis_rotation,
                float tilt_degrees, float bend_degrees, Pose& pose) {
  if (spine.empty() || (tilt_degrees == 0 && bend_degrees == 0)) return;
  constexpr float radians = std::numbers::pi_v<float> / 180;
  const float n = static_cast<float>(spine.size());
  // Rotating about +Z (forward) by +a moves +Y toward -X, the figure's right;
  // about +X by +a moves +Y toward +Z, forward.
  const Eigen::Quaternionf step =
      Eigen::Quaternionf(Eigen::AngleAxisf(tilt_degrees * radians / n, Eigen::Vector3f::UnitZ())) *
      Eigen::AngleAxisf(bend_degrees * radians / n, Eigen::Vector3f::UnitX());
  // Each joint turns by `step` about the frame's axes, so the top of the
  // spine ends up turned by the whole lean.
  Eigen::Quaternionf parent = pelvis_rotation;
  for (int j : spine) {
    // lean_joints gives a path: each joint's parent is the one before it.
    Eigen::Quaternionf& local = pose.rotations[j];
    local = (parent.conjugate() * step * parent * local).normalized();
    parent = parent * local;
  }
}

}  // namespace penmime
