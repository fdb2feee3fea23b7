#pragma once
// The checks of `penmime set validate` that look at what each example's
// motion does (DESIGN §4): a standing example that walks off, a locomotion
// example that stays put, a step the wrong way, a turn that hardly turns, a
// jump that never leaves the ground, the same frames twice, more examples
// than the blend basis takes. Each problem names the example and its frames,
// the number that is wrong and what to do about it.

#include <vector>

#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/set_validation.h"

namespace penmime {

inline constexpr double kStandingMaxSpeed = 0.15;   // m/s
inline constexpr double kStandingMaxTurnRate = 20;  // deg/s
inline constexpr double kLocomotionMinSpeed = 0.2;  // m/s
inline constexpr double kStepMaxAngleOff = 45;      // degrees from the module's direction
inline constexpr double kTurnMinAngle = 30;         // degrees

std::vector<SetProblem> check_example_motion(MotionSetDb& set);

// The examples of `module`, `count`, beyond what the blend basis takes: the
// problem, or none.
std::vector<SetProblem> check_example_count(ModuleKind module, size_t count);

}  // namespace penmime
