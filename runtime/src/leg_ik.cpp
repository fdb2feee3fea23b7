#include "penmime/leg_ik.h"

#include <algorithm>
#include <cmath>
#include "cpu_clones.h"

namespace penmime {
namespace {

Eigen::Affine3f local_transform(const Pose& pose, int j) {
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  m.linear() = pose.rotations[j].toRotationMatrix();
  if (!pose.scales.empty()) m.linear() *= pose.scales[j].asDiagonal();
  m.translation() = pose.translations[j];
  return m;
}

// Turns joint j by the world rotation r: local' = local * (world^-1 r world).
void rotate_in_world(const Eigen::Quaternionf& r, const Eigen::Quaternionf& world_rotation,
                     Eigen::Quaternionf& local) {
  local = (local * (world_rotation.conjugate() * r * world_rotation)).normalized();
}

float angle_between(const Eigen::Vector3f& a, const Eigen::Vector3f& b) {
  return std::atan2(a.cross(b).norm(), a.dot(b));
}

}  // namespace

PENMIME_CPU_CLONES void solve_leg_ik(const Skeleton& skeleton, const Leg& leg,
                                     std::span<const int> below_hip, const Eigen::Vector3f& target,
                                     const Eigen::Vector3f& bend_axis, Pose& pose,
                                     std::span<Eigen::Affine3f> world) {
  const Eigen::Vector3f a = world[leg.hip].translation(), b = world[leg.knee].translation(),
                        c = world[leg.ankle].translation();
  const float thigh = (b - a).norm(), shin = (c - b).norm();
  const int hip_parent = skeleton.parents[leg.hip];
  if (thigh < 1e-6f || shin < 1e-6f || hip_parent < 0) return;
  const Eigen::Matrix3f foot = world[leg.ankle].linear();

  // Knee: interior angle from the law of cosines for the reachable distance.
  const float margin = 1e-4f * (thigh + shin);
  const float reach =
      std::clamp((target - a).norm(), std::abs(thigh - shin) + margin, thigh + shin - margin);
  const float cos_knee = (thigh * thigh + shin * shin - reach * reach) / (2 * thigh * shin);
  const float knee_now = angle_between(a - b, c - b);
  const float knee_wanted = std::acos(std::clamp(cos_knee, -1.0f, 1.0f));
  Eigen::Vector3f normal = (a - b).cross(c - b);
  normal = normal.norm() > 1e-6f * thigh * shin ? normal.normalized() : bend_axis;
  const Eigen::Quaternionf knee_turn(Eigen::AngleAxisf(knee_wanted - knee_now, normal));
  rotate_in_world(knee_turn, Eigen::Quaternionf(world[leg.knee].linear()),
                  pose.rotations[leg.knee]);

  // Hip: the smallest rotation taking the new ankle direction onto the target.
  const Eigen::Vector3f ankle = b + knee_turn * (c - b);
  const Eigen::Quaternionf hip_turn = Eigen::Quaternionf::FromTwoVectors(ankle - a, target - a);
  rotate_in_world(hip_turn, Eigen::Quaternionf(world[leg.hip].linear()), pose.rotations[leg.hip]);

  world[leg.hip] = world[hip_parent] * local_transform(pose, leg.hip);
  for (int j : below_hip) {
    if (j == leg.ankle) {
      // Keep the foot's world orientation: only the leg above it moved.
      const Eigen::Matrix3f parent = world[skeleton.parents[j]].linear();
      pose.rotations[j] = Eigen::Quaternionf(parent.transpose() * foot).normalized();
    }
    world[j] = world[skeleton.parents[j]] * local_transform(pose, j);
  }
}

std::vector<int> descendants(const Skeleton& skeleton, int joint) {
  std::vector<bool> below(skeleton.joint_count(), false);
  std::vector<int> out;
  for (int j = joint + 1; j < skeleton.joint_count(); ++j) {
    const int p = skeleton.parents[j];
    if (p == joint || (p >= 0 && below[p])) {
      below[j] = true;
      out.push_back(j);
    }
  }
  return out;
}

}  // namespace penmime
