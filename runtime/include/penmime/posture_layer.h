#pragma once
// The posture layer (DESIGN §4): tilt, bend_stretch and duck applied
// procedurally on top of the blend for a module whose examples do not span
// them. The spine leans about the character frame's forward (tilt) or lateral
// (bend) axis, spread evenly over a few spine joints; ducking lowers the
// pelvis and leaves the knees to the leg IK, which keeps the feet where the
// blend put them.

#include <Eigen/Geometry>
#include <array>
#include <span>
#include <vector>

#include "penmime/motion_set.h"
#include "penmime/pose.h"
#include "penmime/skeleton.h"

namespace penmime {

inline constexpr float kMaxLeanDegrees = 60.0f;  // requests beyond are clamped
inline constexpr float kMaxDuckFraction = 0.5f;  // of the pelvis height, likewise
inline constexpr int kMaxLeanJoints = 3;

// The dimensions the layer can do, in the order the engine keeps them.
inline constexpr std::array<Parameter, 3> kPostureParameters = {
    Parameter::tilt, Parameter::bend_stretch, Parameter::duck};

// Whether examples spread over `spread` in posture dimension `p` (tilt and
// bend_stretch degrees, duck metres) vary in it deliberately: a capture whose
// run leans 7 degrees by the way cannot lean a walk 20 degrees. Where they do
// not, the posture layer does that dimension and the blend leaves it out.
inline bool posture_spread_is_deliberate(Parameter p, float spread) {
  constexpr float kDegrees = 10, kMetres = 0.05f;
  return spread >= (p == Parameter::duck ? kMetres : kDegrees);
}

// Standing holds a lean or a duck for as long as the pen does (DESIGN §7):
// its examples lean in and out again within their loop, so the posture
// layer does its posture over the upright blend.
inline bool layer_holds_posture(ModuleKind kind) {
  return kind == ModuleKind::standing;
}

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
