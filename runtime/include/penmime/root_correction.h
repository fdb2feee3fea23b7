#pragma once
// Correcting the blend's root velocity toward what the module's parameters
// ask (DESIGN §6, Root). A blend of real takes does not travel exactly at the
// requested speed and turning rate: the examples' chords point different
// ways, their posture differs from the request, weights leave their hull. Over
// a cycle at fixed weights the blended root moves at the weighted mean of the
// examples' own mean motions (MeanRootMotion), so the correction compares
// that mean with the request and adjusts every step of the cycle alike: the
// gait's own sway within the cycle is kept, its mean is moved.
//   locomotion      velocity scaled to the requested speed (within 0.5-2x,
//                   at most the fastest example's),
//                   its mean turned straight ahead, the yaw rate offset to
//                   the requested turning rate
//   standing        the mean drift removed (velocity and yaw rate)
//   steps           the mean yaw rate removed: a side or back step keeps the facing
//   turns, jumps    unchanged (a turn's angle and a jump's flight are their own)

#include <Eigen/Core>
#include <span>
#include <vector>

#include "penmime/motion_set.h"
#include "penmime/pose_blend.h"

namespace penmime {

// MeanRootMotion of an example's frames: its in-frame root steps summed, over its duration.
MeanRootMotion mean_root_motion(std::span<const ExampleFrame> frames, double duration);

struct RootCorrection {
  float speed_scale = 1;
  Eigen::Vector2f velocity_offset = Eigen::Vector2f::Zero();  // character frame, m/s
  float yaw_rate_offset = 0;                                  // rad/s
  Eigen::Vector2f apply(const Eigen::Vector2f& velocity) const {
    return speed_scale * velocity + velocity_offset;
  }
};

// For `module` blending `active` (weights normalised), asked for `speed`
// (m/s) and `turning_rate` (deg/s; locomotion reads both).
RootCorrection root_correction(const Module& module, std::span<const ActiveExample> active,
                               float speed, float turning_rate);

}  // namespace penmime
