#include "penmime/pipeline/root_motion.h"

#include "penmime/forward_kinematics.h"
#include "penmime/pipeline/body_root.h"
#include "penmime/pipeline/joint_naming.h"

namespace penmime {
namespace {

// Horizontal facing of the figure in world space from its left/right pairs.
Eigen::Vector3f facing_from_sides(const Skeleton& s, const std::vector<Eigen::Affine3f>& world) {
  Eigen::Vector3f lateral = Eigen::Vector3f::Zero();
  for (const auto& [l, r] : left_right_pairs(s))
    lateral += world[l].translation() - world[r].translation();
  Eigen::Vector3f f = lateral.cross(Eigen::Vector3f::UnitY());
  f.y() = 0;
  return f.norm() > 1e-6f ? f.normalized() : Eigen::Vector3f::UnitZ();
}

}  // namespace

RootMotion decompose_clip_root(const Clip& clip) {
  RootMotion out;
  out.pelvis = find_body_root(clip.skeleton).joint;
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  std::vector<Eigen::Affine3f> world(clip.joint_count());
  out.frames.reserve(clip.frame_count);
  for (int f = 0; f < clip.frame_count; ++f) {
    frame_pose(clip, f, pose);
    forward_kinematics(clip.skeleton, pose, clip.root_parent, world);
    const Eigen::Affine3f& pelvis = world[out.pelvis];
    if (f == 0)
      out.facing_in_pelvis =
          (pelvis.linear().inverse() * facing_from_sides(clip.skeleton, world)).normalized();
    out.frames.push_back(decompose_root(pelvis, out.facing_in_pelvis));
  }
  return out;
}

std::vector<Eigen::Vector3f> world_positions(const Clip& clip) {
  Pose pose;
  pose.resize(clip.joint_count(), clip.has_scales());
  std::vector<Eigen::Affine3f> world(clip.joint_count());
  std::vector<Eigen::Vector3f> out;
  out.reserve(static_cast<size_t>(clip.frame_count) * clip.joint_count());
  for (int f = 0; f < clip.frame_count; ++f) {
    frame_pose(clip, f, pose);
    forward_kinematics(clip.skeleton, pose, clip.root_parent, world);
    for (const auto& m : world) out.push_back(m.translation());
  }
  return out;
}

}  // namespace penmime
