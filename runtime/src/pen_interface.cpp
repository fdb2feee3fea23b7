#include "penmime/pen_interface.h"

#include <algorithm>
#include <cmath>

namespace penmime {
namespace {

constexpr double kTick = 1.0 / kPenTickRate;
constexpr double kInputTimeout = 0.25;   // no sample for this long: the pen has stopped
constexpr float kTouching = 0.02f;       // pressure above which the pen is down
constexpr float kMaxCoordinate = 10000;  // mm: no tablet is 10 m wide
constexpr float kSlightForward = 0.3f;   // x move_threshold: slow enough to be "slight"
constexpr double kTurnWindow = 0.6;      // s after a slight forward motion a sideways one turns
constexpr float kMaxTurnRate = 180;      // deg/s
constexpr double kJumpWait = 1.5;        // s a jump request is held for the engine to take off
constexpr int kMaxCatchUpTicks = int(kPenTickRate);  // 1 s: more than kInputTimeout

float wrapped_degrees(float radians) {
  float d = radians * 180.0f / float(M_PI);
  while (d > 180) d -= 360;
  while (d <= -180) d += 360;
  return d;
}

bool finite(const PenSample& s) {
  return std::isfinite(s.t) && std::isfinite(s.x) && std::isfinite(s.y) &&
         std::isfinite(s.pressure) && std::isfinite(s.tilt_x) && std::isfinite(s.tilt_y);
}

bool in_bounds(const PenSample& s) {
  return std::abs(s.x) <= kMaxCoordinate && std::abs(s.y) <= kMaxCoordinate && s.pressure >= 0 &&
         s.pressure <= 1 && std::abs(s.tilt_x) <= 90 && std::abs(s.tilt_y) <= 90;
}

PenSample lerp(const PenSample& a, const PenSample& b, double t) {
  const float u = float((t - a.t) / (b.t - a.t));
  PenSample s = a;
  s.t = t;
  s.x += u * (b.x - a.x);
  s.y += u * (b.y - a.y);
  s.pressure += u * (b.pressure - a.pressure);
  s.tilt_x += u * (b.tilt_x - a.tilt_x);
  s.tilt_y += u * (b.tilt_y - a.tilt_y);
  return s;
}

}  // namespace

PenInterface::PenInterface(const InterfaceConfig& config) : config_(config) {
  x_.alpha = y_.alpha = pressure_slow_.alpha = config.filter_alpha;
  pressure_fast_.alpha = config.responsive_alpha;
}

void PenInterface::push(std::span<const PenSample> samples) {
  for (const PenSample& s : samples) {
    if (!finite(s)) {
      ++counts_.non_finite;
    } else if (!in_bounds(s)) {
      ++counts_.out_of_bounds;
    } else if (count_ > 0 && s.t < ring_[(head_ + count_ - 1) % kRing].t) {
      ++counts_.out_of_order;
    } else if (count_ > 0 && s.t == ring_[(head_ + count_ - 1) % kRing].t) {
      ++counts_.duplicate;
    } else {
      ++counts_.accepted;
      if (count_ == kRing) {
        head_ = (head_ + 1) % kRing;
        --count_;
      }
      ring_[(head_ + count_) % kRing] = s;
      ++count_;
      last_sample_time_ = s.t;
    }
  }
}

// The pen at time t: between the two samples around t, or the last one held.
// Past kInputTimeout without samples the pen counts as gone (the figure rests).
PenSample PenInterface::pen_at(double t) const {
  const PenSample* before = &ring_[head_];
  for (int k = 0; k < count_; ++k) {
    const PenSample& s = ring_[(head_ + k) % kRing];
    if (s.t > t) return k == 0 ? s : lerp(*before, s, t);
    before = &s;
  }
  PenSample held = *before;
  if (t - held.t > kInputTimeout) held.in_range = false;
  return held;
}

const PenIntent& PenInterface::update(double now, const CharacterFrame& figure,
                                      ModuleKind current) {
  if (count_ == 0) {
    intent_.module = is_jump(current) ? current : ModuleKind::standing;
    intent_.parameters[int(Parameter::speed)] = 0;
    return intent_;
  }
  if (std::isnan(clock_)) clock_ = ring_[head_].t - kTick;
  advance_clock(now, figure, current);
  // Keep only the samples the next ticks can still need.
  while (count_ > 2 && ring_[(head_ + 1) % kRing].t <= clock_) {
    head_ = (head_ + 1) % kRing;
    --count_;
  }
  return intent_;
}

// Ticks up to `now`, at most kMaxCatchUpTicks per update whatever the time
// stamps: a gap is a gap. Before a longer one the clock jumps, the ticks left
// see the pen gone (past kInputTimeout) and the figure rests. The count also
// ends the loop where clock_ + kTick rounds to clock_ (stamps near 1e14 s).
void PenInterface::advance_clock(double now, const CharacterFrame& figure, ModuleKind current) {
  if (now - clock_ > kMaxCatchUpTicks * kTick) clock_ = now - kMaxCatchUpTicks * kTick;
  for (int k = 0; k < kMaxCatchUpTicks && clock_ + kTick <= now; ++k) {
    clock_ += kTick;
    tick(pen_at(clock_), figure, current);
  }
}

void PenInterface::tick(const PenSample& pen, const CharacterFrame& figure, ModuleKind current) {
  PenIntent& out = intent_;
  // A stroke starts at rest: re-entering range or a gap carries no motion over.
  if (!pen.in_range || !out.in_range) {
    x_.reset(pen.x);
    y_.reset(pen.y);
  } else {
    x_.step(pen.x);
    y_.step(pen.y);
  }
  // The high-pass (responsive minus non-responsive) as the pen is lifted is the jump.
  const float jump_signal = pressure_fast_.value() - pressure_slow_.value();
  const float pressure = pen.in_range ? pen.pressure : 0.0f;
  const bool released = previous_pressure_ > kTouching && pressure <= kTouching;
  previous_pressure_ = pressure;
  pressure_slow_.step(pressure);
  pressure_fast_.step(pressure);

  // Tablet +x is world -X, tablet +y (toward the user) is world -Z (DESIGN §2).
  const Eigen::Vector2f velocity(-x_.last_step() * float(kPenTickRate),
                                 -y_.last_step() * float(kPenTickRate));
  out.in_range = pen.in_range;
  out.pen_speed = velocity.norm();
  if (out.pen_speed > 1e-3f) out.pen_direction_world = velocity / out.pen_speed;
  out.pressure = pressure;
  out.pressure_slow = pressure_slow_.value();
  out.pressure_fast = pressure_fast_.value();
  const float angle = wrapped_degrees(
      std::atan2(out.pen_direction_world.x(), out.pen_direction_world.y()) - figure.yaw);

  // Pen tilt as a lean of the figure: toward its facing bends, sideways tilts.
  const Eigen::Vector2f lean(-pen.tilt_x, -pen.tilt_y);  // world (x, z), degrees
  const Eigen::Vector2f facing(std::sin(figure.yaw), std::cos(figure.yaw));
  const Eigen::Vector2f right(-std::cos(figure.yaw), std::sin(figure.yaw));
  ParameterValues& p = out.parameters;
  const bool leaning = pen.in_range;
  p[int(Parameter::tilt)] = leaning ? config_.tilt_gain * lean.dot(right) : 0.0f;
  p[int(Parameter::bend_stretch)] = leaning ? config_.tilt_gain * lean.dot(facing) : 0.0f;
  p[int(Parameter::duck)] = config_.duck_gain * std::max(0.0f, out.pressure_slow);
  p[int(Parameter::speed)] = config_.speed_gain * out.pen_speed;

  const bool jump = released && jump_signal > config_.jump_threshold;
  if (jump) p[int(Parameter::height)] = config_.jump_gain * jump_signal;
  out.module = choose_module(angle, jump, current);
  const bool locomotion = out.module == ModuleKind::locomotion;
  // Step_back measures its direction in [0, 360), as its examples do (example_parameters.h).
  const bool back = out.module == ModuleKind::step_back;
  p[int(Parameter::angle)] =
      locomotion ? std::clamp(config_.turn_gain * angle, -kMaxTurnRate, kMaxTurnRate)
                 : (back && angle < 0 ? angle + 360 : angle);
  if (out.module == ModuleKind::standing) p[int(Parameter::speed)] = 0;
}

// The paper's transition rules (DESIGN §7).
ModuleKind PenInterface::choose_module(float angle, bool jump, ModuleKind current) {
  const float speed = intent_.pen_speed;
  const bool moving = intent_.in_range && speed > config_.move_threshold;
  if (jump) {
    // Held until the engine takes off: the jump waits for an exit keyframe.
    pending_jump_ =
        current == ModuleKind::locomotion || moving ? ModuleKind::jump : ModuleKind::standing_jump;
    pending_jump_until_ = clock_ + kJumpWait;
  }
  if (is_jump(current)) pending_jump_.reset();
  if (pending_jump_ && clock_ < pending_jump_until_) return *pending_jump_;
  pending_jump_.reset();
  if (is_jump(current))
    return moving ? ModuleKind::locomotion : ModuleKind::standing;  // after landing
  if (!moving) {
    if (intent_.in_range && speed > kSlightForward * config_.move_threshold && std::abs(angle) < 45)
      forward_until_ = clock_ + kTurnWindow;
    return ModuleKind::standing;
  }
  if (current == ModuleKind::locomotion) {
    if (std::abs(angle) <= config_.turn_angle_threshold) return ModuleKind::locomotion;
    return angle > 0 ? ModuleKind::turn_left : ModuleKind::turn_right;
  }
  // A turn goes on until the figure faces the pen.
  if ((current == ModuleKind::turn_left || current == ModuleKind::turn_right) &&
      std::abs(angle) > 45)
    return current;
  if (std::abs(angle) <= 45) return ModuleKind::locomotion;
  if (std::abs(angle) >= 135) return ModuleKind::step_back;
  if (clock_ < forward_until_) return angle > 0 ? ModuleKind::turn_left : ModuleKind::turn_right;
  return angle > 0 ? ModuleKind::step_left : ModuleKind::step_right;
}

}  // namespace penmime
