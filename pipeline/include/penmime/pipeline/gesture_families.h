#pragma once
// Families of pen gestures as hands make them (issue 18, DESIGN §7, §10):
// each instance varies the speed (±40 %), direction (±10°), timing, sample
// rate (100, 133, 200, 240 Hz), pressure curve (eased or linear), with a
// 0.3 mm tremor, 2 % dropped samples and minimum-jerk velocity profiles.
// Seeded and deterministic: the same (family, seed, index) gives the same trace
// on every platform (own uniform numbers, no std distributions).

#include <Eigen/Core>
#include <cstdint>
#include <optional>
#include <span>
#include <string_view>
#include <vector>

#include "penmime/pen_sample.h"

namespace penmime::gestures {

enum class Family : uint8_t {
  start_walk,
  stop,
  run,
  curve_left,
  curve_right,
  turn_around,
  turn_in_place_left,
  turn_in_place_right,
  forward_stroke,
  step_left,
  step_right,
  step_back,
  standing_jump,
  walking_jump,
  slow_press,
  held_duck,
  held_tilt_left,
  held_tilt_right,
  held_bend,
  held_stretch,
  lean_walk,
  leave_range,
  // Not a gesture but its absence (issue 23): a walk with the small tilt and
  // light pressure new users make unawares, which the intent filter
  // (intent_filter.h) ignores. Run by name, not among all_families().
  unintended_walk,
};

// The paper's gestures, each of which a set should do.
std::span<const Family> all_families();
std::string_view family_name(Family f);
std::optional<Family> parse_family(std::string_view name);

// One generated gesture: the trace (clock from 0) and what its rule needs to
// know of the input, never of the figure's response.
struct GestureInstance {
  Family family = Family::start_walk;
  uint64_t seed = 0;
  int index = 0;
  double rate_hz = 0;
  std::vector<PenSample> samples;
  double event = 0;         // the pen event reactions are timed from: stroke start, stop, reversal,
                            // release, the end of a ramp into a held input
  double event_end = 0;     // the end of what follows it: the stroke, the hold
  float peak_pressure = 0;  // presses
  Eigen::Vector2f direction{0, 1};  // world (x, z) the pen moves in after the event
  float pen_speed = 0;              // mm/s of the stroke's cruise
  float tilt = 0;                   // lean_walk: the pen's tilt_x held, degrees
};

// The trace with the pen upright (lean_walk) and, for unintended_walk,
// hovering with no pressure: what the figure should do if it ignores them.
std::vector<PenSample> intended_only(const GestureInstance& gesture);

GestureInstance make_gesture(Family family, uint64_t seed, int index);

}  // namespace penmime::gestures
