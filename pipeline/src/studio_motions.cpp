// The studio set (issue 7; DESIGN §4 counts): what each example is, in the
// numbers an animator is given. The builders turn them into key poses.

#include "penmime/pipeline/studio_builders.h"

namespace penmime::studio {

std::vector<StudioExample> studio_examples() {
  std::vector<StudioExample> out;
  // Standing first: its symmetric opening pose gives the set its facing.
  for (const StandingSpec& s : std::initializer_list<StandingSpec>{
           {"stand", 0, 0, 0},
           {"stand_tilt_left", -15, 0, 0},
           {"stand_tilt_right", 15, 0, 0},
           {"stand_bend", 0, 35, 0},
           {"stand_stretch", 0, -15, 0},
           {"stand_duck", 0, 0, 0.25},
       })
    out.push_back(standing(s));

  //                                      speed  turn   run   tilt bend duck
  for (const LocomotionSpec& s : std::initializer_list<LocomotionSpec>{
           {"walk_slow", 0.6, 0, false},
           {"walk", 1.3, 0, false},
           {"walk_fast", 1.8, 0, false},
           {"walk_curve_left", 1.2, 35, false},
           {"walk_curve_right", 1.2, -35, false},
           {"walk_tilt_left", 1.2, 0, false, -12, 0, 0},
           {"walk_tilt_right", 1.2, 0, false, 12, 0, 0},
           {"walk_bend", 1.0, 0, false, 0, 18, 0},
           {"walk_stretch", 1.0, 0, false, 0, -10, 0},
           {"walk_duck", 0.9, 0, false, 0, 0, 0.18},
           {"run", 2.5, 0, true},
           {"run_fast", 4.5, 0, true},
           {"run_curve_left", 3.5, 50, true},
           {"run_curve_right", 3.5, -50, true},
       })
    out.push_back(locomotion(s));

  out.push_back(walking_jump("walk_jump_slow_low", 1.0, 0.15));
  out.push_back(walking_jump("walk_jump_slow_high", 1.0, 0.35));
  out.push_back(walking_jump("walk_jump_fast_low", 1.6, 0.15));
  out.push_back(walking_jump("walk_jump_fast_high", 1.6, 0.35));
  out.push_back(standing_jump("jump_low", 0.15));
  out.push_back(standing_jump("jump_high", 0.4));

  for (double angle : {45, 90, 135, 180}) {
    const std::string degrees = std::to_string(static_cast<int>(angle));
    out.push_back(turn("turn_left_" + degrees, angle));
    out.push_back(turn("turn_right_" + degrees, -angle));
  }

  out.push_back(step("step_left_forward", ModuleKind::step_left, 60));
  out.push_back(step("step_left", ModuleKind::step_left, 90));
  out.push_back(step("step_left_back", ModuleKind::step_left, 120));
  out.push_back(step("step_right_forward", ModuleKind::step_right, -60));
  out.push_back(step("step_right", ModuleKind::step_right, -90));
  out.push_back(step("step_right_back", ModuleKind::step_right, -120));
  out.push_back(step("step_back_left", ModuleKind::step_back, 150));
  out.push_back(step("step_back", ModuleKind::step_back, 180));
  out.push_back(step("step_back_right", ModuleKind::step_back, -150));
  return out;
}

}  // namespace penmime::studio
