#pragma once
// Correcting the blend's root velocity toward what the module's parameters
// ask (DESIGN §6, Root). A blend of real takes does not travel exactly at the
// requested speed and turning rate: the examples' chords point different
// ways, their posture differs from the request, weights leave their hull. In
// a cycle at fixed weights the blend plays each segment s (timewarp.h) in
// D_s = sum_i w_i d_is seconds, while example i moves at its own pace over
// its d_is seconds of that segment (v_is, SegmentRoot): so the blended root
// moves, per second of the cycle,
//   sum_s D_s sum_i w_i v_is  /  sum_s D_s,
// and the correction compares that mean with the request and adjusts every
// step of the cycle alike: the gait's own sway within the cycle is kept, its
// mean is moved. (A pelvis that sways 12 degrees either way turns 20 degrees
// one way in one half-cycle and back in the other: a mean over the whole
// cycle missed that the blend paces the halves apart, by up to 1 deg/s.)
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

// The SegmentRoot of each segment of `example` of `module`, from its frames:
// its root steps from frame to frame, as an update adds them up.
std::vector<SegmentRoot> segment_roots(const Module& module, const Example& example,
                                       const std::vector<ExampleFrame>& frames);
// The fastest example's own mean speed over its cycle (m/s), from every
// example's segment_roots: locomotion is never corrected beyond it.
float fastest_speed(const std::vector<std::vector<SegmentRoot>>& segment_root);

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
