#pragma once
// A pose: the local transform of every joint of a skeleton.
//
// DESIGN §2 describes a pose as local rotations plus the root translation.
// Real files also animate the translation of joints below the root (the
// Bandai-Namco files move `Hips` under a static `joint_Root`; glTF may animate
// any node's translation or scale), so a pose carries one translation per joint
// (the rest offset where nothing animates it) and optional per-joint scales.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <vector>

namespace penmime {

struct Pose {
  std::vector<Eigen::Quaternionf> rotations;  // local, one per joint
  std::vector<Eigen::Vector3f> translations;  // local, one per joint; [0] is the root translation
  std::vector<Eigen::Vector3f> scales;        // empty: all joints unscaled

  int joint_count() const { return static_cast<int>(rotations.size()); }
  void resize(int joints, bool with_scales);
};

}  // namespace penmime
