#pragma once
// The cubic ease 3x^2 - 2x^3 on [0, 1], clamped outside: the engine's fades
// (examples entering the blend, a transition's held posture, a released foot)
// start and end with zero slope, so no pose jumps where one begins or ends.

#include <algorithm>

namespace penmime {

inline float smoothstep(float x) {
  x = std::clamp(x, 0.0f, 1.0f);
  return x * x * (3 - 2 * x);
}

}  // namespace penmime
