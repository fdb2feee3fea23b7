#pragma once
// Retargeting a clip from one skeleton to another (DESIGN §4, borrowing).
//
// Each skeleton gets a reference pose: its most upright, straight-legged pose
// (the rest pose, or the most standing frame of a clip of it) turned to face
// +Z, with every mapped bone swung onto one canonical direction (spine up,
// legs down, arms out sideways, feet forward), so that a T-pose and an A-pose
// (or Bandai's all-zero rest, which is no pose at all) meet in the same place.
// A mapped joint's world rotation is carried over as its change from the
// reference (rotations transferred in each joint's rest frame); unmapped
// joints keep the target's own local rotation. The body is carried where the
// legs carry it: the point between the hips travels the source's path scaled
// by the ratio of leg lengths (so do jump heights), heights measured from
// each skeleton's planted ankles; each ankle follows the source's as seen
// from its own hip, scaled (wide hips keep their feet under them), through
// the leg IK (runtime/leg_ik.h), which keeps the planted feet on the ground.
// A foot without toes (the robot's) rolls about a point as far ahead of its
// ankle as the source's toes are, scaled. Only rotations and the pelvis
// translation change: the target's bone lengths never do.

#include <array>
#include <string>
#include <vector>

#include "penmime/clip.h"
#include "penmime/leg_ik.h"
#include "penmime/motion_set.h"
#include "penmime/pipeline/joint_roles.h"

namespace penmime {

struct RetargetProfile {
  Skeleton skeleton;
  RoleMap roles;
  std::array<Leg, 2> legs;  // from the roles; toe is the toe tip where it has one
  Pose base;                // the skeleton's own upright pose (unmapped joints keep it)
  Pose reference;           // base, facing +Z, mapped bones on the canonical directions
  std::vector<Eigen::Quaternionf> reference_world;  // world rotation of each joint there
  std::array<LegChain, 2> chains;  // the legs as the IK bends them, from the clip's first frame
  float leg_length = 0;            // hip-knee + knee-ankle, mean of both legs, metres
  float planted_ankle = 0;         // ankle height when planted (5th percentile over the clip)
  float planted_contact = 0;       // the same for the contact point (toe tip, else toe_in_ankle)
  // Per leg without a toe: the point of its ankle's frame that stands for the
  // toe tip (zero here; a retarget gives it the source's foot length, scaled).
  std::array<Eigen::Vector3f, 2> toe_in_ankle{Eigen::Vector3f::Zero(), Eigen::Vector3f::Zero()};
  std::string base_source;  // "rest pose" or "frame N of CLIP"
};

// The profile of `clip`'s skeleton, from the clip (DESIGN §2 world frame).
// `override_json` (may be empty) is an override_roles() map; `origin` names it
// in messages. Throws std::invalid_argument when the legs cannot be found.
RetargetProfile make_profile(const Clip& clip, const std::string& override_json = "",
                             const std::string& origin = "");

// (target joint, source joint) for every role both maps have; the spine
// chains pair by their position between pelvis and chest.
std::vector<std::pair<int, int>> mapped_joints(const RoleMap& to, const RoleMap& from);

// `source` (a clip of from.skeleton) on to.skeleton: same frames and timing.
// `keep_contacts` pins each planted foot's heel or toe as the source's moves
// (false: the ankles only follow the source's, scaled; the rotations are then
// the transfer's alone, exactly invertible).
Clip retarget_clip(const Clip& source, const RetargetProfile& from, const RetargetProfile& to,
                   bool keep_contacts = true);

// The retargeted clip measured against its source (DESIGN §4 targets).
struct RetargetQuality {
  float leg_ratio = 1;
  int contacts = 0;
  int planted_frames = 0;  // contact frames whose source foot is within 1 cm of the ground
  // The foot's planted point (the heel or the toe, the one nearer its planted
  // height in the source): in those frames, how far it is off the ground.
  double contact_height_cm_max = 0, source_contact_height_cm_max = 0;
  // Its ground path over each contact while it stays the planted point, cm.
  double slide_cm_mean = 0, slide_cm_max = 0, source_slide_cm_mean = 0;
  int frames_with_changed_bones = 0;  // any bone below the pelvis (and the shins) off by > 0.1 mm
  // The pelvis's height where the legs carry it (between the hips) above the
  // planted ankles, h: max |h_target / (ratio * h_source) - 1|, percent. (The
  // pelvis joint itself sits above or below the hips as each skeleton has it.)
  double pelvis_height_error_percent_max = 0;
};

RetargetQuality measure_retarget(const Clip& source, const Clip& result,
                                 const RetargetProfile& from, const RetargetProfile& to);

// Largest angle (degrees) between the world rotations of joints `a` in clip
// `x` and `b` in clip `y`, over frames and pairs; for the round-trip check.
double max_world_rotation_difference(const Clip& x, const Clip& y,
                                     const std::vector<std::pair<int, int>>& joints);

}  // namespace penmime
