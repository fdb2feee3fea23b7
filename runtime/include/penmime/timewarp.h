#pragma once
// Incremental timewarping (DESIGN §6) over a module's keyframe sequence.
//
// Generic time g runs over the knots 0..S of a cycle: knot 0 is each example's
// first frame, knot k + 1 its keyframe k, knot S its last frame, so a module
// with m keyframes has S = m + 1 segments (a segment is empty when an example
// is cut at a keyframe). In segment s = floor(g) example e is at
//   t_e = knot_e(s) + (g - s) * (knot_e(s + 1) - knot_e(s)),
// and g advances by dt over the weighted duration of segment s at this frame's
// weights, so a change of weights changes the pace, never the phase.

#include <algorithm>
#include <vector>

#include "penmime/motion_set.h"

namespace penmime {

inline int segment_count(const Module& module) {
  return static_cast<int>(module.keyframe_sequence.size()) + 1;
}

// Seconds from the example's first frame to knot `knot` (clamped to its duration).
float knot_time(const Example& example, int knot);

// Time of `example` at generic time `g` in [0, segment_count].
float example_time(const Example& example, double g);

// knot_time of every example of one module at every knot: what an engine
// reads each frame instead of the examples' keyframes. The same results as
// the functions above.
class KnotTable {
 public:
  // Allocates for modules of up to `examples` examples and `segments` segments.
  void reserve(int examples, int segments);
  // Fills the table for `module`; allocates nothing within the reserved size.
  void fill(const Module& module);
  // Where generic time g falls: its segment and how far into it. The cast
  // truncates toward zero, which the clamp at 0 makes floor (std::floor is a
  // libm call here).
  struct Position {
    int segment = 0;
    float u = 0;
  };
  Position position(double g) const {
    const int segment = std::clamp(static_cast<int>(g), 0, stride_ - 2);
    return {segment, static_cast<float>(g - segment)};
  }
  // Inline: three calls per example and update, one position for all.
  float example_time(int example, Position at) const {
    const float* knots = &times_[static_cast<size_t>(example) * stride_ + at.segment];
    return knots[0] + at.u * (knots[1] - knots[0]);
  }
  // Sum over examples of weight * segment duration. Negative weights could
  // make it vanish or turn negative, so it is kept at least half the shortest
  // non-empty duration of that segment among the examples; 0 only when it is
  // empty in all.
  float weighted_segment_duration(int segment, const float* weights) const;

 private:
  int examples_ = 0, stride_ = 0;  // stride: knots 0 .. segments + 1 per example
  std::vector<float> times_;
};

}  // namespace penmime
