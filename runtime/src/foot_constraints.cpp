#include "penmime/foot_constraints.h"

#include <algorithm>

#include "cpu_clones.h"
#include "engine_state.h"
#include "penmime/leg_ik.h"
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

// The engine's use of the above, each update after the blended pose is placed.

// Whether the leg reaches `ankle`, or nearly: a foot
// pulled up to 2% of the leg's length (the IK straightens the leg, the foot
// gives a little) is still held.
bool MotionEngine::State::within_reach(const LegChain& leg, const Eigen::Vector3f& ankle) const {
  const Eigen::Vector3f hip = world[leg.leg.hip].translation(),
                        knee = world[leg.leg.knee].translation();
  const float length = (knee - hip).norm() + (shin_end(leg, world) - knee).norm();
  return (ankle - hip).norm() <= 1.02f * length;
}

// Each foot's contact point goes where the blend drew it before the duck
// lowered the pelvis, on the terrain under it; held while in contact, let go
// when the leg cannot reach it.
PENMIME_CPU_CLONES void MotionEngine::State::plant_feet(float duck, float dt) {
  const float ground_here = ground(frame.ground_position.x(), frame.ground_position.y());
  const Eigen::Vector3f bend_axis = frame.facing().cross(Eigen::Vector3f::UnitY());
  for (int f = 0; f < 2; ++f) {
    if (!legs[f]) continue;
    const LegChain& leg = *legs[f];
    const Eigen::Vector3f point = world[contact_joint[f]].translation();
    // The ankle where the contact point goes to `to`.
    const auto ankle_at = [&](const Eigen::Vector3f& to) -> Eigen::Vector3f {
      return to - (point - world[leg.leg.ankle].translation());
    };
    Eigen::Vector3f drawn = point;
    drawn.y() += duck + ground(point.x(), point.z()) - ground_here;
    Eigen::Vector3f target = drawn;
    FootLock& lock = locks[f];
    if (!contacts[f]) lock.overreached = false;
    if (options.foot_constraints) {
      target = foot_target(lock, contacts[f] && !lock.overreached, drawn, dt);
      if (lock.held && !within_reach(leg, ankle_at(target))) {
        lock.overreached = true;
        target = foot_target(lock, false, drawn, 0);
      }
      contacts[f] = contacts[f] && !lock.overreached;
    } else {
      lock = {};
    }
    // A detached ankle is solved every frame it can reach: the blend
    // interpolates it and the shin apart, and the solve keeps it on the
    // shin's end. Beyond reach it stays where the rig's animation put it.
    const bool detached = leg.ankle_in_knee && within_reach(leg, ankle_at(target));
    if (!detached && (target - point).squaredNorm() < 1e-10f) continue;
    solve_leg_ik(set->skeleton, leg, ankle_at(target), bend_axis, pose, world);
  }
}

}  // namespace penmime
