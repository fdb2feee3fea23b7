#pragma once
// A clip: poses of one skeleton sampled at a fixed frame rate, stored as
// contiguous per-frame arrays (frame-major: element [f * joints + j]).

#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "penmime/pose.h"
#include "penmime/skeleton.h"

namespace penmime {

struct Clip {
  std::string name;
  Skeleton skeleton;
  double frame_time = 1.0 / 30.0;  // seconds between frames
  int frame_count = 0;
  std::vector<Eigen::Quaternionf> rotations;  // frame_count * joints, unit quaternions
  std::vector<Eigen::Vector3f> translations;  // frame_count * joints
  std::vector<Eigen::Vector3f> scales;        // empty, or frame_count * joints
  // Transform from the skeleton root's parent space to the world (the glTF
  // nodes above the skeleton, or the normalisation to the DESIGN §2 frame).
  Eigen::Affine3f root_parent = Eigen::Affine3f::Identity();

  int joint_count() const { return skeleton.joint_count(); }
  double fps() const { return 1.0 / frame_time; }
  double duration() const { return frame_count > 1 ? (frame_count - 1) * frame_time : 0.0; }
  bool has_scales() const { return !scales.empty(); }

  const Eigen::Quaternionf& rotation(int frame, int joint) const {
    return rotations[static_cast<size_t>(frame) * joint_count() + joint];
  }
  const Eigen::Vector3f& translation(int frame, int joint) const {
    return translations[static_cast<size_t>(frame) * joint_count() + joint];
  }
  // Resizes the frame arrays for `frames` frames of the current skeleton.
  void allocate(int frames, bool with_scales);
};

// Pose of `clip` at time `t` seconds (clamped to the clip), interpolating
// between the two nearest frames: slerp for rotations, lerp for the rest.
// `out` must have been resized for the clip's skeleton; nothing is allocated.
void sample_clip(const Clip& clip, double t, Pose& out);

// Pose of exactly frame `frame`.
void frame_pose(const Clip& clip, int frame, Pose& out);

}  // namespace penmime
