#pragma once
// Analytic two-joint leg IK (DESIGN §6): bend the knee until the hip-ankle
// distance is the hip-target distance, then swing the hip onto the target.
// The knee turns about the normal of its current hip-knee-ankle plane, and
// the hip by the smallest rotation, so the knee keeps pointing where the
// animation pointed it; the foot keeps its world orientation.

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <vector>

#include "penmime/motion_set.h"
#include "penmime/pose.h"
#include "penmime/skeleton.h"

namespace penmime {

// A leg as solve_leg_ik moves it, set up once. Most rigs hang the ankle off
// the knee. A rig exported with its IK targets (RobotExpressive's Foot.L
// hangs off the root, beside the leg) has an ankle that no hip or knee
// carries: the solve then bends the leg to bring the shin's end, where the
// ankle sat on it in the reference pose, to the target, and moves the ankle
// there with its world rotation kept.
struct LegChain {
  Leg leg;
  std::vector<int> below_hip;  // joints whose world transforms the solve changes, in index order
  std::optional<Eigen::Vector3f> ankle_in_knee;  // a detached ankle: its point in the knee's frame
};

// The chain of `leg` with `reference` (world transforms of a pose where the
// ankle sits on the shin), or nothing when the IK cannot move the ankle: a
// joint missing or the root, the knee not below the hip, the ankle below the
// hip but not below the knee.
std::optional<LegChain> leg_chain(const Skeleton& skeleton, const Leg& leg,
                                  std::span<const Eigen::Affine3f> reference);

// Whether the ankle of `leg` hangs outside the hip's subtree (an IK target):
// the knee does not carry it, and its bone is the knee's to it.
bool ankle_detached(const Skeleton& skeleton, const Leg& leg);

// Where the shin ends (the ankle's point) in `world`.
Eigen::Vector3f shin_end(const LegChain& chain, std::span<const Eigen::Affine3f> world);

// Moves the ankle of `chain` onto `target` (or as near as the leg reaches),
// updating the local rotations of hip, knee and ankle (a detached ankle's
// translation) in `pose` and the world transforms of the hip and of
// chain.below_hip. `bend_axis` is used when the leg is straight and its
// plane undefined (the figure's facing x up bends the knee forward). Legs
// must be unscaled.
void solve_leg_ik(const Skeleton& skeleton, const LegChain& chain, const Eigen::Vector3f& target,
                  const Eigen::Vector3f& bend_axis, Pose& pose, std::span<Eigen::Affine3f> world);

// The descendants of `joint` in index order (a skeleton lists parents first).
std::vector<int> descendants(const Skeleton& skeleton, int joint);

}  // namespace penmime
