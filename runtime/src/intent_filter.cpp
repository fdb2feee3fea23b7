#include "penmime/intent_filter.h"

#include <algorithm>
#include <cmath>

namespace penmime {

float IntentFilter::Gate::step(float size, float engage, float release, float dt) {
  if (size > engage) engaged = true;
  if (size < release) engaged = false;
  const float rate = dt / kFade;
  weight = std::clamp(weight + (engaged ? rate : -rate), 0.0f, 1.0f);
  return weight;
}

Eigen::Vector2f IntentFilter::tilt(const Eigen::Vector2f& tilt, float dt) {
  held_tilt_ += (1 - std::exp(-dt / kTiltHold)) * (tilt - held_tilt_);
  return tilt_.step(held_tilt_.norm(), kTiltEngage, kTiltRelease, dt) * tilt;
}

float IntentFilter::duck_pressure(float pressure_slow, float dt) {
  return duck_.step(pressure_slow, kDuckEngage, kDuckRelease, dt) * pressure_slow;
}

}  // namespace penmime
