#include "pen_emulation.h"

#include <algorithm>
#include <cmath>

namespace penmime::editor {
namespace {

// The pen interface drops samples beyond 10 m (DESIGN §7): a gamepad pen that
// has travelled this far is lifted and put back at the centre. Lifting for a
// few animation ticks makes the interface restart its filters there, so the
// jump back is no motion.
constexpr double kFarthest = 9000;  // mm from the centre
constexpr double kLiftTime = 0.05;  // s

}  // namespace

float without_dead_zone(float value, float dead_zone) {
  const float magnitude = std::abs(value);
  if (magnitude <= dead_zone) return 0;
  return std::copysign(std::min((magnitude - dead_zone) / (1 - dead_zone), 1.0f), value);
}

PenSample MousePen::update(double t, const MouseInput& input) {
  const MouseMapping& m = mapping_;
  pressure_level_ = std::clamp(pressure_level_ + input.wheel * m.wheel_pressure_step, 0.0f, 1.0f);
  PenSample s;
  s.t = t;
  if (input.aim) {
    s.x = input.aim->x();
    s.y = input.aim->y();
    s.in_range = true;
    s.pressure = input.left ? 0.5f : 0.0f;
    s.buttons = input.left ? 1u : 0u;
    return s;
  }
  s.in_range = input.left || input.middle || input.right;
  if (!s.in_range) {
    // Lifted: the next stroke starts upright at the centre.
    x_ = y_ = kTabletCentre;
    tilt_x_ = tilt_y_ = 0;
  } else if (input.left) {
    x_ += input.dx * m.mm_per_pixel;
    y_ += input.dy * m.mm_per_pixel;
  } else if (input.right) {
    tilt_x_ = std::clamp(tilt_x_ + input.dx * m.tilt_degrees_per_pixel, -m.max_tilt, m.max_tilt);
    tilt_y_ = std::clamp(tilt_y_ + input.dy * m.tilt_degrees_per_pixel, -m.max_tilt, m.max_tilt);
  }
  s.x = x_;
  s.y = y_;
  s.tilt_x = tilt_x_;
  s.tilt_y = tilt_y_;
  s.pressure = !s.in_range ? 0.0f : input.middle ? 1.0f : pressure_level_;
  s.buttons = s.pressure > 0 ? 1u : 0u;
  return s;
}

PenSample GamepadPen::update(double t, double dt, const GamepadInput& input) {
  const GamepadMapping& m = mapping_;
  const float vx = without_dead_zone(input.left_x, m.dead_zone) * m.speed;
  const float vy = without_dead_zone(input.left_y, m.dead_zone) * m.speed;
  x_ += vx * dt;
  y_ += vy * dt;
  if (std::max(std::abs(x_ - kTabletCentre), std::abs(y_ - kTabletCentre)) > kFarthest) {
    x_ = y_ = kTabletCentre;
    wrap_until_ = t + kLiftTime;
  }
  // Triggers rest at -1: 0..1 of travel, the dead zone taken off at rest.
  auto travel = [&](float axis) {
    return std::max(without_dead_zone((axis + 1) / 2, m.dead_zone), 0.0f);
  };
  PenSample s;
  s.t = t;
  s.x = float(x_);
  s.y = float(y_);
  s.tilt_x = without_dead_zone(input.right_x, m.dead_zone) * m.max_tilt;
  s.tilt_y = without_dead_zone(input.right_y, m.dead_zone) * m.max_tilt;
  s.pressure = std::max(travel(input.left_trigger), travel(input.right_trigger));
  s.buttons = s.pressure > 0 ? 1u : 0u;
  s.in_range = t >= wrap_until_;
  return s;
}

}  // namespace penmime::editor
