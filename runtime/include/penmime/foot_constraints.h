#pragma once
// Foot constraints (DESIGN §6): while a foot is in contact its contact point
// (the toe joint, where the foot pivots, or the ankle without one) keeps the
// ground position it touched down at; after lift-off the correction fades.
//
// Entering contact takes the anchor where the foot is at that moment (drawn
// plus any correction still fading), so the foot never jumps; leaving it
// eases the correction to zero over kFootRelease seconds. A foot whose anchor
// the leg cannot reach any more (the blend carries the body on, as around a
// take-off) is let go the same way and stays free until its contact ends:
// held, the stretched leg would drag it along the ground.

#include <Eigen/Core>

namespace penmime {

inline constexpr float kFootRelease = 0.2f;  // seconds over which a released foot rejoins the blend

struct FootLock {
  bool held = false;
  Eigen::Vector2f anchor = Eigen::Vector2f::Zero();  // world (x, z) of the contact point while held
  Eigen::Vector2f offset = Eigen::Vector2f::Zero();  // (x, z) correction at lift-off, fading
  float since_release = kFootRelease;                // seconds since lift-off
  bool overreached = false;  // let go during this contact: out of the leg's reach
};

// Updates the lock for this frame's contact state and returns where the
// contact point goes. `drawn` is the point as the blend places it (world); its
// height is kept, so the heel-to-toe roll of the examples stays.
Eigen::Vector3f foot_target(FootLock& lock, bool contact, const Eigen::Vector3f& drawn, float dt);

}  // namespace penmime
