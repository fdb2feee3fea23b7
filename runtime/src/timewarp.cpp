#include "penmime/timewarp.h"

#include <algorithm>
#include <cmath>

namespace penmime {

float knot_time(const Example& example, int knot) {
  const float duration = static_cast<float>(example.motion.duration());
  if (knot <= 0) return 0;
  if (knot > static_cast<int>(example.keyframes.size())) return duration;
  return std::clamp(example.keyframes[knot - 1].time, 0.0f, duration);
}

float example_time(const Example& example, double g) {
  const int segment = std::max(0, static_cast<int>(std::floor(g)));
  const float u = static_cast<float>(g - segment);
  const float t0 = knot_time(example, segment), t1 = knot_time(example, segment + 1);
  return t0 + u * (t1 - t0);
}

void KnotTable::reserve(int examples, int segments) {
  times_.reserve(static_cast<size_t>(examples) * (segments + 2));
}

void KnotTable::fill(const Module& module) {
  examples_ = static_cast<int>(module.examples.size());
  // Knot segments + 1 repeats the last: example_time reads knot s + 1 for g up to segments.
  stride_ = segment_count(module) + 2;
  times_.resize(static_cast<size_t>(examples_) * stride_);
  for (int i = 0; i < examples_; ++i)
    for (int k = 0; k < stride_; ++k)
      times_[static_cast<size_t>(i) * stride_ + k] = knot_time(module.examples[i], k);
}

float KnotTable::weighted_segment_duration(int segment, const float* weights) const {
  float weighted = 0, shortest = INFINITY;
  for (int i = 0; i < examples_; ++i) {
    const float* knots = &times_[static_cast<size_t>(i) * stride_ + segment];
    const float d = knots[1] - knots[0];
    weighted += weights[i] * d;
    if (d > 0) shortest = std::min(shortest, d);
  }
  return shortest == INFINITY ? 0.0f : std::max(weighted, 0.5f * shortest);
}

}  // namespace penmime
