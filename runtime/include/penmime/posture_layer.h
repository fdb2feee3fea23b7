#pragma once
// The posture layer (DESIGN §4): tilt, bend_stretch and duck applied
// procedurally on top of the blend for a module whose examples do not span
// them. The spine leans about the character frame's forward (tilt) or lateral
// (bend) axis, spread evenly over a few spine joints; ducking lowers the
// pelvis and leaves the knees to the leg IK, which keeps the feet where the
// blend put them.

#include <Eigen/Geometry>
#include <span>
#include <vector>

#include "penmime/pose.h"
#include "penmime/skeleton.h"

namespace penmime {

inline constexpr float kMaxLeanDegrees = 60.0f;  // requests beyond are clamped
inline constexpr float kMaxDuckFraction = 0.5f;  // of the pelvis height, likewise
inline constexpr int kMaxLeanJoints = 3;

// The joints that lean: up to kMaxLeanJoints on the path from the pelvis to
// the highest joint of `world` (a pose of the figure standing upright),
// starting just above the pelvis and stopping short of that highest joint.
std::vector<int> lean_joints(const Skeleton& skeleton, int pelvis,
                             std::span<const Eigen::Affine3f> world);

// Leans `spine` (from lean_joints) by tilt (degrees, > 0 to the figure's
// right) and bend (degrees, > 0 forward). `pelvis_rotation` is the pelvis's
// rotation in the character frame (+Z forward, +Y up).
void lean_spine(std::span<const int> spine, const Eigen::Quaternionf& pelvis_rotation,
                float tilt_degrees, float bend_degrees, Pose& pose);

}  // namespace penmime
