#pragma once
// Pens for people without a tablet (DESIGN §7 "Devices"): the mouse and a
// gamepad turned into PenSamples, in tablet units (DESIGN §2). The viewport's
// default camera looks along +Z from behind the figure, so screen right is
// tablet +x and screen down is tablet +y (toward the user): a mouse drag on
// screen is the same motion of a pen on the tablet. No window or widget code
// here, so the mappings are tested without a display.

#include <Eigen/Core>
#include <optional>

#include "penmime/pen_sample.h"

namespace penmime::editor {

// Where a pen starts each stroke: the middle of a 300 x 300 mm tablet, as the traces do.
inline constexpr float kTabletCentre = 150;

// The mouse as a pen:
// - the pen is in range (touching the tablet) while a button is held in the
//   viewport, and starts every stroke at the tablet's centre;
// - left drag moves it (drag = move),
// - right drag (left button up) tilts it: right leans the pen top right (+tilt_x),
//   down leans it toward the user (+tilt_y); the tilt stays for the stroke,
// - the wheel sets the pressure level held under the left or right button
//   (a held pressure ducks), and the middle button held presses at full
//   pressure: a quick middle click is a quick press-release, a jump.
struct MouseMapping {
  float mm_per_pixel = 0.25f;            // a 260 px/s drag = 65 mm/s = a 1.3 m/s walk
  float tilt_degrees_per_pixel = 0.25f;  // 120 px = 30 degrees
  float max_tilt = 60;                   // degrees
  float wheel_pressure_step = 0.05f;     // per wheel notch
};

struct MouseInput {
  bool left = false, middle = false, right = false;  // held, in a gesture begun in the viewport
  float dx = 0, dy = 0;                              // pixels moved since the last sample
  float wheel = 0;                                   // notches since the last sample
  // Absolute mode: the tablet point (mm) over the floor under the pointer,
  // while it is over the view; the left button puts the tip down there.
  std::optional<Eigen::Vector2f> aim;
};

class MousePen {
 public:
  explicit MousePen(const MouseMapping& mapping = {}) : mapping_(mapping) {}
  // The pen at time `t` (seconds, the editor's clock) after `input`.
  PenSample update(double t, const MouseInput& input);
  float pressure_level() const { return pressure_level_; }
  const MouseMapping& mapping() const { return mapping_; }

 private:
  MouseMapping mapping_;
  float x_ = kTabletCentre, y_ = kTabletCentre, tilt_x_ = 0, tilt_y_ = 0;
  float pressure_level_ = 0;
};

// GLFW's gamepad axes: sticks -1..1 (y down), triggers -1 at rest to 1 squeezed.
struct GamepadInput {
  float left_x = 0, left_y = 0, right_x = 0, right_y = 0;
  float left_trigger = -1, right_trigger = -1;
};

// A gamepad as a pen that is always in range: the left stick is the pen's
// velocity (up = away from the user = forward), the right stick its tilt,
// the harder squeezed trigger its pressure, so a quick squeeze-release jumps.
struct GamepadMapping {
  float speed = 100;        // pen mm/s at full deflection (2 m/s at the default gain)
  float max_tilt = 45;      // degrees at full deflection
  float dead_zone = 0.15f;  // stick and trigger travel ignored around rest
};

class GamepadPen {
 public:
  explicit GamepadPen(const GamepadMapping& mapping = {}) : mapping_(mapping) {}
  // Integrates the stick velocity over the `dt` seconds that led to time `t`.
  PenSample update(double t, double dt, const GamepadInput& input);
  const GamepadMapping& mapping() const { return mapping_; }

 private:
  GamepadMapping mapping_;
  double x_ = kTabletCentre, y_ = kTabletCentre;
  double wrap_until_ = -1;  // out of range until then while the pen is brought back
};

// `value` with the dead zone around 0 removed and the rest rescaled to reach 1.
float without_dead_zone(float value, float dead_zone);

}  // namespace penmime::editor
