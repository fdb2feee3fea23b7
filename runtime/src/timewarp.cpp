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

float weighted_segment_duration(const Module& module, int segment, const float* weights) {
  float weighted = 0, shortest = INFINITY;
  for (size_t i = 0; i < module.examples.size(); ++i) {
    const Example& e = module.examples[i];
    const float d = knot_time(e, segment + 1) - knot_time(e, segment);
    weighted += weights[i] * d;
    if (d > 0) shortest = std::min(shortest, d);
  }
  return shortest == INFINITY ? 0.0f : std::max(weighted, 0.5f * shortest);
}

}  // namespace penmime
