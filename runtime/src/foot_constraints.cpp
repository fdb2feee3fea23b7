#include "penmime/foot_constraints.h"

#include <algorithm>

#include "smoothstep.h"

namespace penmime {
namespace {

Eigen::Vector2f fading_offset(const FootLock& lock) {
  return (1 - smoothstep(lock.since_release / kFootRelease)) * lock.offset;
}

}  // namespace

Eigen::Vector3f foot_target(FootLock& lock, bool contact, const Eigen::Vector3f& drawn, float dt) {
  const Eigen::Vector2f ground(drawn.x(), drawn.z());
  if (contact && !lock.held) {
    lock.anchor = ground + fading_offset(lock);
    lock.held = true;
  } else if (!contact && lock.held) {
    lock.offset = lock.anchor - ground;
    lock.since_release = 0;
    lock.held = false;
  } else if (!contact) {
    lock.since_release += dt;
  }
  const Eigen::Vector2f at =
      lock.held ? lock.anchor : Eigen::Vector2f(ground + fading_offset(lock));
  return {at.x(), drawn.y(), at.y()};
}

}  // namespace penmime
