#pragma once
// An example's parameters (DESIGN §4, the paper's §4.2), measured in the
// character frame of the root decomposition (DESIGN §2).
//
//   speed         m/s: ground distance from the first to the last frame / duration.
//   angle         locomotion: turning rate, degrees per second (yaw change / duration);
//                 turn_*: yaw change in degrees; yaw grows from +Z toward +X, which is
//                 the figure's left (Bandai's walk-turn-left goes from +X to -Z, yaw +90°
//                 to +180°), so a left turn is positive and a right turn negative;
//                 step_*: direction of the displacement relative to the first frame's
//                 facing, degrees in (-180, 180]: left ≈ +90, right ≈ -90; step_back in
//                 [0, 360) instead (back ≈ 180, back-left < 180 < back-right), so its examples
//                 around 180° blend without the ±180° seam.
//   height        m: highest pelvis height above its first-frame height.
//   tilt          degrees of lateral lean of the spine (pelvis to neck), > 0 to the right;
//   bend_stretch  degrees of forward (> 0) or backward (< 0) lean of that line;
//   duck          m (>= 0): how far the hips sit below their straight-leg height.
// Lean and duck: for standing, the extreme over the range, measured from the first
// frame's posture (a standing example leans and comes back); for locomotion, the mean
// over the range (a cycle's sway cancels, a lean held through the cycle remains).

#include <utility>
#include <vector>

#include "penmime/clip.h"
#include "penmime/motion_set.h"

namespace penmime {

// Values of module_parameters(module), in that order, for clip frames
// [first_frame, last_frame]. The clip must be in the DESIGN §2 world frame.
std::vector<std::pair<Parameter, double>> compute_parameters(const Clip& clip, ModuleKind module,
                                                             int first_frame, int last_frame);

}  // namespace penmime
