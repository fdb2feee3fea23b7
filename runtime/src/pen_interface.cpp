#include "penmime/pen_interface.h"

#include <algorithm>
#include <cmath>

namespace penmime {
namespace {

constexpr double kTick = 1.0 / kPenTickRate;
constexpr double kInputTimeout = 0.25;   // no sample for this long: the pen has stopped
constexpr double kReversal = 0.6;        // s: backward this soon after walking turns around
constexpr float kTouching = 0.02f;       // pressure above which the pen is down
constexpr float kMaxCoordinate = 10000;  // mm: no tablet is 10 m wide
constexpr float kFlickSpeed = 0.3f;      // x move_threshold: the pen moves (a flick's tail counts)
constexpr float kFlickMinimum = 1;       // mm: less forward than this is no flick (tremor, drift)
constexpr float kMaxTurnRate = 180;      // deg/s
constexpr int kMaxCatchUpTicks = int(kPenTickRate);  // 1 s: more than kInputTimeout
constexpr float kSideways = 45;                      // degrees from the facing: beyond, sideways
constexpr float kBackward = 135;                     // degrees from the facing: beyond, backward
constexpr float kAim = 5;  // mm of sideways travel a turn in place is aimed by

bool is_turn(ModuleKind m) {
  return m == ModuleKind::turn_left || m == ModuleKind::turn_right;
}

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

PenInterface::PenInterface(const InterfaceConfig& config, const AbsoluteModeConfig& absolute,
                           const SteeringLimits& limits)
    : config_(config), absolute_(absolute), mode_(absolute.mode) {
  x_.alpha = y_.alpha = pressure_slow_.alpha = config.filter_alpha;
  pressure_fast_.alpha = config.responsive_alpha;
  steering_.set_limits(limits);
  intent_.mode = mode_;
}

void PenInterface::set_mode(PenMode mode) {
  if (mode == mode_) return;
  mode_ = intent_.mode = mode;
  steering_.cancel();
  tip_down_ = false;  // a tip down already starts a trail at the next tick
  intent_.shows_target = intent_.steering = false;
}

void PenInterface::set_intent_filter(bool on) {
  config_.intent_filter = on ? 1 : 0;
  intent_filter_ = {};  // its gates start closed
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

const PenIntent& PenInterface::update(double now, const CharacterFrame& figure, ModuleKind current,
                                      const ExitTiming& exits) {
  exits_ = exits;
  intent_.jump = false;  // one request per release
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
  if (!start_) start_ = figure.ground_position;
  if (barrel_pressed(pen))
    set_mode(mode_ == PenMode::relative ? PenMode::absolute : PenMode::relative);
  if (mode_ == PenMode::absolute) return absolute_tick(pen, figure, current);
  PenIntent& out = intent_;
  const float pressure = step_filters(pen);
  out.recent_speed = recent_speed(pen);
  out.jump = released_jump(pressure) || out.jump;

  // Tablet +x is world -X, tablet +y (toward the user) is world -Z (DESIGN §2).
  const Eigen::Vector2f velocity(-x_.last_step() * float(kPenTickRate),
                                 -y_.last_step() * float(kPenTickRate));
  out.in_range = pen.in_range;
  out.pen_speed = velocity.norm();
  if (out.pen_speed > 1e-3f) out.pen_direction_world = velocity / out.pen_speed;
  out.pressure = pressure;
  out.pressure_slow = pressure_slow_.value();
  out.pressure_fast = pressure_fast_.value();
  const float angle = wrapped_degrees(pen_heading() - figure.yaw);

  ParameterValues& p = out.parameters;
  set_lean(pen, figure.yaw, p);
  p[int(Parameter::duck)] = duck(out.pressure_slow);
  p[int(Parameter::speed)] = config_.speed_gain * out.pen_speed;

  if (out.jump) p[int(Parameter::height)] = out.jump_height;
  figure_yaw_ = figure.yaw;
  track_flick(angle, current);
  out.module = choose_module(angle, current);
  const bool locomotion = out.module == ModuleKind::locomotion;
  // Step_back measures its direction in [0, 360), as its examples do (example_parameters.h).
  const bool back = out.module == ModuleKind::step_back;
  p[int(Parameter::angle)] =
      locomotion            ? std::clamp(config_.turn_gain * angle, -kMaxTurnRate, kMaxTurnRate)
      : is_turn(out.module) ? turn_angle(out.module, figure)
      : back && angle < 0   ? angle + 360
                            : angle;
  if (out.module == ModuleKind::standing) p[int(Parameter::speed)] = 0;
}

// A press of the barrel button (buttons bit 1, DESIGN §2) since the last tick.
bool PenInterface::barrel_pressed(const PenSample& pen) {
  const bool down = pen.in_range && (pen.buttons & 2u);
  const bool pressed = down && !barrel_down_;
  barrel_down_ = down;
  return pressed;
}

// The position and pressure filters, one tick on. A stroke starts at rest:
// re-entering range or a gap carries no motion over. Returns the pressure
// (0 out of range).
float PenInterface::step_filters(const PenSample& pen) {
  if (!pen.in_range || !intent_.in_range) {
    x_.reset(pen.x);
    y_.reset(pen.y);
  } else {
    x_.step(pen.x);
    y_.step(pen.y);
  }
  pen_position_ = {pen.x, pen.y};
  const float pressure = pen.in_range ? pen.pressure : 0.0f;
  pressure_slow_.step(pressure);
  pressure_fast_.step(pressure);
  return pressure;
}

// Pen tilt as a lean of the figure: toward its facing bends, sideways tilts.
void PenInterface::set_lean(const PenSample& pen, float figure_yaw, ParameterValues& p) {
  Eigen::Vector2f tilt(pen.tilt_x, pen.tilt_y);
  if (config_.intent_filter != 0)
    tilt = intent_filter_.tilt(pen.in_range ? tilt : Eigen::Vector2f::Zero(), float(kTick));
  const Eigen::Vector2f lean = -tilt;  // world (x, z), degrees
  const Eigen::Vector2f facing(std::sin(figure_yaw), std::cos(figure_yaw));
  const Eigen::Vector2f right(-std::cos(figure_yaw), std::sin(figure_yaw));
  p[int(Parameter::tilt)] = pen.in_range ? config_.tilt_gain * lean.dot(right) : 0.0f;
  p[int(Parameter::bend_stretch)] = pen.in_range ? config_.tilt_gain * lean.dot(facing) : 0.0f;
}

// Absolute mode: the tip down (its switch, or pressure) draws the trail the
// figure follows to its goal; hovering shows the floor point and moves
// nothing. Pressure is the tip here, so it neither ducks nor jumps; tilt
// still leans, as in relative mode.
void PenInterface::absolute_tick(const PenSample& pen, const CharacterFrame& figure,
                                 ModuleKind current) {
  PenIntent& out = intent_;
  const float pressure = step_filters(pen);
  previous_pressure_ = pressure;  // no jump from a press made in this mode
  out.in_range = pen.in_range;
  out.pen_speed = out.recent_speed = 0;
  out.pressure = pressure;
  out.pressure_slow = pressure_slow_.value();
  out.pressure_fast = pressure_fast_.value();

  const Eigen::Vector2f point = floor_point(absolute_, *start_, pen_position_);
  const bool tip = pen.in_range && (pen.pressure > kTouching || (pen.buttons & 1u));
  if (tip && !tip_down_)
    steering_.press(point, clock_, figure);
  else if (tip)
    steering_.draw(point, clock_);
  else if (tip_down_)
    steering_.lift();
  tip_down_ = tip;
  out.shows_target = pen.in_range;
  out.target = point;

  const SteeringCommand c = steering_.steer(figure, current, exits_);
  out.module = c.module;
  out.steering = steering_.active();
  out.goal = steering_.goal();
  ParameterValues& p = out.parameters;
  set_lean(pen, figure.yaw, p);
  p[int(Parameter::duck)] = 0;
  p[int(Parameter::speed)] = c.speed;
  p[int(Parameter::angle)] = c.angle;
}

// The pelvis drop the slow pressure asks for (m).
float PenInterface::duck(float pressure_slow) {
  const float pressure = std::max(0.0f, pressure_slow);
  if (config_.intent_filter == 0) return config_.duck_gain * pressure;
  return config_.duck_gain * intent_filter_.duck_pressure(pressure, float(kTick));
}

// The pen's speed over the last kStopTicks (mm/s): it falls to nothing
// within 0.1 s of the pen stopping, where the filtered speed takes a
// quarter of a second; a tremor moves it back and forth, so its travel over
// the window stays small.
float PenInterface::recent_speed(const PenSample& pen) {
  constexpr int n = kStopTicks + 1;
  if (!pen.in_range) recent_count_ = 0;
  recent_newest_ = (recent_newest_ + 1) % n;
  recent_[recent_newest_] = pen_position_;
  recent_count_ = std::min(recent_count_ + 1, n);
  const int back = recent_count_ - 1;
  if (back == 0) return 0;
  const Eigen::Vector2f& then = recent_[(recent_newest_ + n - back) % n];
  return (pen_position_ - then).norm() * float(kPenTickRate) / float(back);
}

// Whether the pen was just lifted off a quick press: the high-pass's peak over
// the press (not its value at the release, which a slow release has already
// lowered) above the threshold, within jump_max_press. The height grows with
// the press's peak pressure.
bool PenInterface::released_jump(float pressure) {
  const bool down = pressure > kTouching, was_down = previous_pressure_ > kTouching;
  previous_pressure_ = pressure;
  if (down && !was_down) {
    press_start_ = clock_;
    press_peak_ = press_high_pass_ = 0;
  }
  if (!down && !was_down) return false;
  press_peak_ = std::max(press_peak_, pressure);
  press_high_pass_ = std::max(press_high_pass_, pressure_fast_.value() - pressure_slow_.value());
  if (down) return false;
  const bool quick = clock_ - press_start_ <= config_.jump_max_press;
  if (!quick || press_high_pass_ <= config_.jump_threshold) return false;
  if (config_.intent_filter != 0 && !IntentFilter::deliberate_press(press_peak_)) return false;
  intent_.jump_height = config_.jump_gain * press_peak_;
  return true;
}

// "Slight forward" is a distance (DESIGN §7): a forward motion begun while
// standing that ends within turn_flick_distance lets a sideways motion within
// turn_flick_window turn in place.
void PenInterface::track_flick(float angle, ModuleKind current) {
  const float speed = intent_.pen_speed;
  const bool forward = intent_.in_range && speed > kFlickSpeed * config_.move_threshold &&
                       std::abs(angle) < kSideways;
  if (forward) {
    if (forward_travel_ == 0) forward_from_standing_ = current == ModuleKind::standing;
    forward_travel_ += speed * float(kTick);
    return;
  }
  if (forward_travel_ > 0 && forward_from_standing_ && forward_travel_ >= kFlickMinimum &&
      forward_travel_ <= config_.turn_flick_distance)
    forward_until_ = clock_ + config_.turn_flick_window;
  forward_travel_ = 0;
}

// The world heading of the filtered pen motion (radians, as CharacterFrame::yaw).
float PenInterface::pen_heading() const {
  return std::atan2(intent_.pen_direction_world.x(), intent_.pen_direction_world.y());
}

// The angle a turn is asked for: to its target facing, the whole way round
// on its side.
float PenInterface::turn_angle(ModuleKind turn, const CharacterFrame& figure) const {
  float a = wrapped_degrees(turn_target_ - figure.yaw);
  if (turn == ModuleKind::turn_left && a < 0) a += 360;
  if (turn == ModuleKind::turn_right && a > 0) a -= 360;
  return a;
}

// The paper's transition rules (DESIGN §7).
ModuleKind PenInterface::choose_module(float angle, ModuleKind current) {
  const float speed = intent_.pen_speed;
  // The filtered speed starts the figure; the recent one stops it promptly.
  const bool moving = intent_.in_range && speed > config_.move_threshold &&
                      intent_.recent_speed > config_.move_threshold;
  if (current == ModuleKind::locomotion) walked_until_ = clock_;
  // A turn, once begun, is the engine's until it faces its target; then comes this.
  if (is_jump(current) || is_turn(current)) turn_.reset();
  if (is_jump(current) || is_turn(current) || !moving) {
    if (!moving) turn_.reset();
    return moving ? ModuleKind::locomotion : ModuleKind::standing;
  }
  if (turn_) {  // requested, not yet started: the same turn
    // A reversal's filtered direction is still swinging round when it asks
    // for a turn-around: its target is the pen's way when the turn starts.
    if (turn_follows_pen_) turn_target_ = pen_heading();
    return *turn_;
  }
  const bool flick =
      clock_ < forward_until_ && std::abs(angle) > kSideways && std::abs(angle) < kBackward;
  if (!flick) aim_from_.reset();
  ModuleKind next;
  if (flick) {
    // Tablet +x is world -X, +y world -Z (DESIGN §2).
    if (!aim_from_) aim_from_ = pen_position_;
    const Eigen::Vector2f travel = pen_position_ - *aim_from_;
    if (travel.norm() < kAim) return ModuleKind::standing;
    aim_from_.reset();
    turn_target_ = std::atan2(-travel.x(), -travel.y());
    turn_follows_pen_ = false;
    turn_ = wrapped_degrees(turn_target_ - figure_yaw_) > 0 ? ModuleKind::turn_left
                                                            : ModuleKind::turn_right;
    forward_until_ = -1;
    return *turn_;
  }
  if (current == ModuleKind::locomotion)
    next = std::abs(angle) <= config_.turn_angle_threshold ? ModuleKind::locomotion
           : angle > 0                                     ? ModuleKind::turn_left
                                                           : ModuleKind::turn_right;
  else if (std::abs(angle) <= kSideways)
    next = ModuleKind::locomotion;
  else if (std::abs(angle) >= kBackward)
    // Backward just after walking is a reversal the figure stopped in: it turns around.
    next = clock_ - walked_until_ > kReversal ? ModuleKind::step_back
           : angle > 0                        ? ModuleKind::turn_left
                                              : ModuleKind::turn_right;
  else
    next = angle > 0 ? ModuleKind::step_left : ModuleKind::step_right;
  if (is_turn(next)) {  // turning around: toward the pen
    turn_ = next;
    turn_target_ = pen_heading();
    turn_follows_pen_ = true;
    forward_until_ = -1;
  }
  return next;
}

}  // namespace penmime
