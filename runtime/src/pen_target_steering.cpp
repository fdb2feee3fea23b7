#include "penmime/pen_target_steering.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace penmime {
namespace {

constexpr float kDegree = std::numbers::pi_v<float> / 180;
constexpr float kReachTime = 2;        // s a target's speed reaches it in
constexpr float kBraking = 1.2f;       // m/s²: a walk slowing to a halt
constexpr float kSlowestShare = 0.5f;  // root_correction.h slows a blend to half its speed, no less
constexpr float kHoldHeading = 0.3f;   // m from the aim within which the figure keeps its heading
constexpr float kLookahead = 0.6f;     // m along the trail: pure pursuit's aim
constexpr float kSearchAhead = 1.0f;   // m along the trail the figure's progress is looked for in
constexpr float kStroke = 0.3f;        // m: a shorter trail is a point, its speed from its distance
constexpr float kArrived = 0.25f;      // m from the goal a standing figure stays within
constexpr float kTurnInPlace = 30 * kDegree;  // from standing, a goal beyond this turns first
constexpr int kExitsAhead = 4;                // exits a stop is planned over
constexpr double kPenStill = 0.25;  // s without a new trail point: the pen has stopped drawing

bool is_turn(ModuleKind m) {
  return m == ModuleKind::turn_left || m == ModuleKind::turn_right;
}

}  // namespace

SteeringLimits steering_limits(const MotionSet& set) {
  SteeringLimits out;
  const Module* m = set.find(ModuleKind::locomotion);
  if (!m) return out;
  const auto at = std::find(m->parameters.begin(), m->parameters.end(), Parameter::speed);
  if (at == m->parameters.end()) return out;
  const size_t k = at - m->parameters.begin();
  bool first = true;
  for (const Example& e : m->examples) {
    if (k >= e.parameters.size()) continue;
    const float v = e.parameters[k];
    out.slowest = first ? v : std::min(out.slowest, v);
    out.fastest = first ? v : std::max(out.fastest, v);
    first = false;
  }
  return out;
}

Eigen::Vector2f floor_point(const AbsoluteModeConfig& config, const Eigen::Vector2f& start,
                            const Eigen::Vector2f& pen_mm) {
  return start - config.metres_per_mm * (pen_mm - config.start_on_tablet);
}

Eigen::Vector2f tablet_point(const AbsoluteModeConfig& config, const Eigen::Vector2f& start,
                             const Eigen::Vector2f& floor) {
  return config.start_on_tablet + (start - floor) / config.metres_per_mm;
}

// The aim's yaw minus the figure's, wrapped to (-pi, pi].
float heading_error(const CharacterFrame& figure, const Eigen::Vector2f& aim) {
  const Eigen::Vector2f d = aim - figure.ground_position;
  return std::remainder(std::atan2(d.x(), d.y()) - figure.yaw, 2 * std::numbers::pi_v<float>);
}

float pursuit_turn_rate(float error, float distance, float speed, float max_turn_rate) {
  if (distance < kHoldHeading) return 0;
  const float rate = 2 * speed * std::sin(error) / distance / kDegree;
  return std::clamp(rate, -max_turn_rate, max_turn_rate);
}

float distance_speed(float distance, const SteeringLimits& limits) {
  return std::clamp(distance / kReachTime, limits.slowest, limits.fastest);
}

float braking_speed(float remaining) {
  return std::sqrt(2 * kBraking * std::max(remaining, 0.0f));
}

// Among the next kExitsAhead exits the one a speed within [floor, cap]
// lands nearest the goal, |remaining - v_k t_k| with v_k = remaining / t_k
// clamped; the earliest of equals. Without exits ahead: stop when there.
StopPlan plan_stop(float remaining, float cap, const ExitTiming& exits,
                   const SteeringLimits& limits) {
  const float floor = kSlowestShare * limits.slowest;
  cap = std::max(cap, floor);
  if (!std::isfinite(exits.next)) return {remaining < kHoldHeading, cap};
  StopPlan best{false, cap};
  float best_error = std::numeric_limits<float>::infinity();
  for (int k = 0; k < kExitsAhead; ++k) {
    const float t = exits.next + k * (std::isfinite(exits.interval) ? exits.interval : 0.0f);
    const float v = t > 0 ? std::clamp(remaining / t, floor, cap) : cap;
    const float error = std::abs(remaining - v * t);
    if (error < best_error - 1e-3f) {
      best_error = error;
      best = {k == 0, v};
    }
  }
  // A goal farther than the exits ahead reach at the cap: on at the cap.
  if (remaining > cap * (exits.next + (kExitsAhead - 1) * exits.interval)) return {false, cap};
  return best;
}

void PenTargetSteering::press(const Eigen::Vector2f& p, double t, const CharacterFrame& figure) {
  path_.start(p, t);
  progress_ = 0;
  press_speed_ = distance_speed((p - figure.ground_position).norm(), limits_);
  active_ = down_ = limits_.fastest > 0;
  now_ = t;
}

bool PenTargetSteering::goal_moving() const {
  return down_ && now_ - path_.end_time() < kPenStill;
}

// A trail drawn as it is followed: the pen's own speed there; a point (or
// the first bit of a trail): the speed its distance asks.
float PenTargetSteering::cruise_speed() const {
  if (path_.length() < kStroke) return press_speed_;
  return std::clamp(path_.drawn_speed(progress_), limits_.slowest, limits_.fastest);
}

// Pure pursuit of the trail's point kLookahead past the figure's progress
// (the goal itself at the end), at the cruise speed, braking to the stop
// plan_stop times once the goal stands still. From standing, a goal off to the side or behind turns
// in place first; one within kArrived is where the figure is.
SteeringCommand PenTargetSteering::steer(const CharacterFrame& figure, ModuleKind current,
                                         const ExitTiming& exits) {
  if (!active_) return {};
  const Eigen::Vector2f here = figure.ground_position;
  progress_ = path_.nearest(here, progress_, progress_ + kSearchAhead);
  const float aim_s = std::min(progress_ + kLookahead, path_.length());
  const Eigen::Vector2f aim = path_.at(aim_s);
  const float to_aim = (aim - here).norm();
  const float remaining = to_aim + (path_.length() - aim_s);
  const float error = heading_error(figure, aim);
  if (current == ModuleKind::standing) {
    if (remaining < kArrived) {
      active_ = down_;  // arrived: a lifted pen's goal is done
      return {};
    }
    if (std::abs(error) > kTurnInPlace)
      return {error > 0 ? ModuleKind::turn_left : ModuleKind::turn_right, 0, error / kDegree};
  }
  const float cap = std::min(cruise_speed(), braking_speed(remaining));
  const bool stopping = current == ModuleKind::locomotion && !goal_moving();
  const StopPlan plan = stopping ? plan_stop(remaining, cap, exits, limits_) : StopPlan{false, cap};
  if (is_turn(current)) return {ModuleKind::locomotion, plan.speed, 0};
  return {plan.stop_now ? ModuleKind::standing : ModuleKind::locomotion, plan.speed,
          pursuit_turn_rate(error, to_aim, plan.speed, limits_.max_turn_rate)};
}

}  // namespace penmime
