#pragma once
// Transitions between modules (DESIGN §6), private to the runtime: the one
// queue of requests waiting for a boundary, and the fade of the previous
// motion's last posture, blended as the (n+1)th example of the next one.
// transitions.cpp has the engine's side: where a module may be left and
// entered (the allowed keyframes), what a boundary starts, and the start.

#include <cmath>

#include "penmime/motion_set.h"
#include "smoothstep.h"

namespace penmime {

inline bool is_turn(ModuleKind kind) {
  return kind == ModuleKind::turn_left || kind == ModuleKind::turn_right;
}

// What MotionEngine::request and request_jump ask for, until a boundary
// takes it: one change of module and one jump, the jump taken first.
struct TransitionRequests {
  static constexpr float kJumpWait = 1.5f;  // s a queued jump waits for a boundary

  bool module_set = false;  // `module` is asked for
  ModuleKind module = ModuleKind::standing;
  bool jump = false;  // a jump of jump_height is asked for, since engine time jump_at
  float jump_height = 0, jump_at = 0;
  float taken_jump_height = NAN;  // the jump's height, from next_module to start

  bool any() const { return module_set || jump; }
  // Drops a jump that has waited longer than kJumpWait by engine time `now`.
  void expire_jump(float now) {
    if (jump && now - jump_at > kJumpWait) jump = false;
  }
};

// The previous motion's last blend (MotionEngine::State::held, held_pose)
// fading out of the blend from a transition's start: a smooth fade, so
// that the pose does not jump where it begins or ends.
struct TransitionFade {
  bool active = false;
  float start = 0;  // engine time

  // Weight of the held posture at engine time `at`, the fade lasting `duration` s.
  float held_share(float at, float duration) const {
    if (!active || !(duration > 0)) return 0;
    return 1 - smoothstep((at - start) / duration);
  }
};

}  // namespace penmime
