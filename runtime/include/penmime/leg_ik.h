#pragma once
// Analytic two-joint leg IK (DESIGN §6): bend the knee until the hip-ankle
// distance is the hip-target distance, then swing the hip onto the target.
// The knee turns about the normal of its current hip-knee-ankle plane, and
// the hip by the smallest rotation, so the knee keeps pointing where the
// animation pointed it; the foot keeps its world orientation.

#include <Eigen/Geometry>
#include <span>

#include "penmime/motion_set.h"
#include "penmime/pose.h"
#include "penmime/skeleton.h"

namespace penmime {

// Moves the ankle of `leg` onto `target` (or as near as the leg reaches),
// updating the local rotations of hip, knee and ankle in `pose` and the world
// transforms of the hip and of `below_hip` (the hip's descendants in index
// order). `bend_axis` is used when the leg is straight and its plane undefined
// (the figure's facing x up bends the knee forward). Legs must be unscaled.
void solve_leg_ik(const Skeleton& skeleton, const Leg& leg, std::span<const int> below_hip,
                  const Eigen::Vector3f& target, const Eigen::Vector3f& bend_axis, Pose& pose,
                  std::span<Eigen::Affine3f> world);

// The descendants of `joint` in index order (a skeleton lists parents first).
std::vector<int> descendants(const Skeleton& skeleton, int joint);

}  // namespace penmime
