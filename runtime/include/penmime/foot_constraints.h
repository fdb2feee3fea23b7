#pragma once
// Foot constraints (DESIGN §6): while a foot is in contact its contact point
// (the toe joint, where the foot pivots, or the ankle without one) keeps the
// ground position it touched down at; after lift-off the correction fades.
//
// Entering contact takes the anchor where the foot is at that moment (drawn
// plus any correction still fading), so the foot never jumps; leaving it
// eases the correction to zero over kFootRelease seconds.

#include <Eigen/Core>

namespace penmime {

inline constexpr float kFootRelease = 0.2f;  // seconds over which a released foot rejoins the blend

struct FootLock {
  bool held = false;
  Eigen::Vector2f anchor = Eigen::Vector2f::Zero();  // world (x, z) of the contact point while held
  Eigen::Vector2f offset = Eigen::Vector2f::Zero();  // (x, z) correction at lift-off, fading
  float since_release = kFootRelease;                // seconds since lift-off
};

// Updates the lock for this frame's contact state and returns where the
// contact point goes. `drawn` is the point as the blend places it (world); its
// height is kept, so the heel-to-toe roll of the examples stays.
Eigen::Vector3f foot_target(FootLock& lock, bool contact, const Eigen::Vector3f& drawn, float dt);

}  // namespace penmime
