#include "penmime/root_correction.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "penmime/timewarp.h"

namespace penmime {
namespace {

// Below this mean speed a blend has no direction to scale (in place): the
// correction leaves it; beyond these factors it would stretch the legs apart.
constexpr float kMinScaledSpeed = 0.05f;
constexpr float kMinScale = 0.5f, kMaxScale = 2.0f;

struct MeanMotion {
  Eigen::Vector2f velocity = Eigen::Vector2f::Zero();  // character frame, m/s
  float yaw_rate = 0;                                  // rad/s
};

// The blend's mean root motion over a cycle at the weights of `active` (see
// the header). D_s is kept at least half the shortest non-empty d_is, as
// the timewarp keeps it (KnotTable::weighted_segment_duration).
MeanMotion blended_mean(const Module& module, std::span<const ActiveExample> active) {
  const std::vector<std::vector<SegmentRoot>>& roots = module.blend_tracks.segment_root;
  MeanMotion out;
  float total = 0;
  for (int s = 0; s < segment_count(module); ++s) {
    float weighted = 0, shortest = INFINITY, yaw_rate = 0;
    Eigen::Vector2f velocity = Eigen::Vector2f::Zero();
    for (const ActiveExample& a : active) {
      const SegmentRoot& r = roots[a.example][s];
      weighted += a.weight * r.duration;
      if (!(r.duration > 0)) continue;
      shortest = std::min(shortest, r.duration);
      velocity += a.weight * r.velocity;
      yaw_rate += a.weight * r.yaw_rate;
    }
    if (shortest == INFINITY) continue;
    const float blended = std::max(weighted, 0.5f * shortest);  // D_s
    total += blended;
    out.velocity += blended * velocity;
    out.yaw_rate += blended * yaw_rate;
  }
  if (total > 0) {
    out.velocity /= total;
    out.yaw_rate /= total;
  }
  return out;
}

}  // namespace

std::vector<SegmentRoot> segment_roots(const Module& module, const Example& example,
                                       const std::vector<ExampleFrame>& frames) {
  std::vector<SegmentRoot> out(segment_count(module));
  const Clip& clip = example.motion;
  for (int s = 0; s < static_cast<int>(out.size()); ++s) {
    const float t0 = knot_time(example, s), t1 = knot_time(example, s + 1);
    out[s].duration = t1 - t0;
    if (!(t1 > t0) || frames.size() < 2) continue;
    Eigen::Vector2f travel = Eigen::Vector2f::Zero();
    float yaw = 0, a = t0;
    for (int f = static_cast<int>(t0 / clip.frame_time) + 1; a < t1; ++f) {
      const float b = std::min(t1, static_cast<float>(f * clip.frame_time));
      if (b <= a) continue;
      const RootStep step =
          root_step_between(clip, frames, locate_frame(clip, a), locate_frame(clip, b));
      travel += step.offset;
      yaw += step.yaw;
      a = b;
    }
    out[s].velocity = travel / out[s].duration;
    out[s].yaw_rate = yaw / out[s].duration;
  }
  return out;
}

float fastest_speed(const std::vector<std::vector<SegmentRoot>>& segment_root) {
  float fastest = 0;
  for (const std::vector<SegmentRoot>& roots : segment_root) {
    Eigen::Vector2f travel = Eigen::Vector2f::Zero();
    float duration = 0;
    for (const SegmentRoot& r : roots) travel += r.duration * r.velocity, duration += r.duration;
    if (duration > 0) fastest = std::max(fastest, travel.norm() / duration);
  }
  return fastest;
}

RootCorrection root_correction(const Module& module, std::span<const ActiveExample> active,
                               float speed, float turning_rate) {
  RootCorrection out;
  const bool locomotion = module.kind == ModuleKind::locomotion;
  const bool standing = module.kind == ModuleKind::standing;
  const bool step = module.kind == ModuleKind::step_left || module.kind == ModuleKind::step_right ||
                    module.kind == ModuleKind::step_back;
  if (!locomotion && !standing && !step) return out;
  const MeanMotion blend = blended_mean(module, active);
  if (standing) out.velocity_offset = -blend.velocity;
  if (locomotion) {
    // Scaled to the speed, and the mean turned straight ahead: locomotion
    // goes where the figure faces (it turns by the turning rate).
    // No faster than the fastest example: beyond it the blend has no gait.
    const float fastest = module.blend_tracks.fastest_speed;
    const float blend_speed = blend.velocity.norm();
    if (blend_speed > kMinScaledSpeed && std::isfinite(speed)) {
      const float wanted = std::clamp(speed, 0.0f, fastest);
      out.speed_scale = std::clamp(wanted / blend_speed, kMinScale, kMaxScale);
      out.velocity_offset =
          Eigen::Vector2f(0, out.speed_scale * blend_speed) - out.speed_scale * blend.velocity;
    }
    const float wanted = turning_rate * std::numbers::pi_v<float> / 180;
    out.yaw_rate_offset = std::isfinite(wanted) ? wanted - blend.yaw_rate : 0.0f;
  } else {
    out.yaw_rate_offset = -blend.yaw_rate;
  }
  return out;
}

}  // namespace penmime
