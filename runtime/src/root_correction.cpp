#include "penmime/root_correction.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace penmime {
namespace {

// Below this mean speed a blend has no direction to scale (in place): the
// correction leaves it; beyond these factors it would stretch the legs apart.
constexpr float kMinScaledSpeed = 0.05f;
constexpr float kMinScale = 0.5f, kMaxScale = 2.0f;

}  // namespace

MeanRootMotion mean_root_motion(std::span<const ExampleFrame> frames, double duration) {
  MeanRootMotion out;
  if (frames.size() < 2 || !(duration > 0)) return out;
  Eigen::Vector2f sum = Eigen::Vector2f::Zero();
  for (size_t f = 0; f + 1 < frames.size(); ++f) {
    const Eigen::Vector2f d = frames[f + 1].ground_position - frames[f].ground_position;
    const float s = frames[f].facing.x(), c = frames[f].facing.y();
    sum += Eigen::Vector2f(c * d.x() - s * d.y(), s * d.x() + c * d.y());
  }
  out.velocity = sum / static_cast<float>(duration);
  out.yaw_rate = static_cast<float>((frames.back().yaw - frames.front().yaw) / duration);
  return out;
}

RootCorrection root_correction(const Module& module, std::span<const ActiveExample> active,
                               float speed, float turning_rate) {
  RootCorrection out;
  const bool locomotion = module.kind == ModuleKind::locomotion;
  const bool standing = module.kind == ModuleKind::standing;
  const bool step = module.kind == ModuleKind::step_left || module.kind == ModuleKind::step_right ||
                    module.kind == ModuleKind::step_back;
  if (!locomotion && !standing && !step) return out;
  const std::vector<MeanRootMotion>& means = module.blend_tracks.mean_root;
  MeanRootMotion blend;
  for (const ActiveExample& a : active) {
    blend.velocity += a.weight * means[a.example].velocity;
    blend.yaw_rate += a.weight * means[a.example].yaw_rate;
  }
  if (standing) out.velocity_offset = -blend.velocity;
  if (locomotion) {
    // Scaled to the speed, and the mean turned straight ahead: locomotion
    // goes where the figure faces (it turns by the turning rate).
    // No faster than the fastest example: beyond it the blend has no gait.
    float fastest = 0;
    for (const MeanRootMotion& m : means) fastest = std::max(fastest, m.velocity.norm());
    const float mean_speed = blend.velocity.norm();
    if (mean_speed > kMinScaledSpeed && std::isfinite(speed)) {
      const float wanted = std::clamp(speed, 0.0f, fastest);
      out.speed_scale = std::clamp(wanted / mean_speed, kMinScale, kMaxScale);
      out.velocity_offset =
          Eigen::Vector2f(0, out.speed_scale * mean_speed) - out.speed_scale * blend.velocity;
    }
    const float wanted = turning_rate * std::numbers::pi_v<float> / 180;
    out.yaw_rate_offset = std::isfinite(wanted) ? wanted - blend.yaw_rate : 0.0f;
  } else {
    out.yaw_rate_offset = -blend.yaw_rate;
  }
  return out;
}

}  // namespace penmime
