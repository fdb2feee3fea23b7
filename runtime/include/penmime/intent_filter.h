#pragma once
// The intent filter for new users (DESIGN §7): the paper saw them "tilt or
// press [the pen] on the tablet unconsciously" while walking. With config
// `intent_filter` on, tilt and ducking are ignored until they pass what a
// hand does unawares, and only a firm press jumps:
//
//   tilt:  engaged once it is held: its mean over about kTiltHold (a
//          low-pass) passes kTiltEngage, released below kTiltRelease
//          (hysteresis), and faded in and out over kFade. A hand's
//          unaware wobble swings to and fro (1-3 Hz) and averages out;
//   duck:  the same on the slow pressure, kDuckEngage / kDuckRelease;
//   jump:  the press's peak pressure must reach kDeliberatePress.
//
// Held inputs beyond the thresholds pass in full, so a deliberate lean or
// duck is as deep as without the filter.

#include <Eigen/Core>

namespace penmime {

class IntentFilter {
 public:
  static constexpr float kTiltEngage = 5, kTiltRelease = 3;  // degrees from upright
  static constexpr float kTiltHold = 0.4f;                   // s: the low-pass's time constant
  static constexpr float kDuckEngage = 0.3f, kDuckRelease = 0.2f;  // slow pressure
  static constexpr float kDeliberatePress = 0.3f;  // peak pressure of a jump's press
  static constexpr float kFade = 0.2f;             // s to fade an input in or out

  // One tick of `dt` seconds: the tilt (degrees, tablet x and y) and the
  // slow pressure as they should reach the figure.
  Eigen::Vector2f tilt(const Eigen::Vector2f& tilt, float dt);
  float duck_pressure(float pressure_slow, float dt);
  static bool deliberate_press(float peak_pressure) { return peak_pressure >= kDeliberatePress; }

 private:
  // An input engaged past `engage` until it falls below `release`; its
  // weight follows at 1 / kFade per second.
  struct Gate {
    bool engaged = false;
    float weight = 0;
    float step(float size, float engage, float release, float dt);
  };
  Gate tilt_, duck_;
  Eigen::Vector2f held_tilt_ = Eigen::Vector2f::Zero();  // the low-passed tilt
};

}  // namespace penmime
