#pragma once
// One builder per kind of studio motion, each taking the few numbers an
// animator would be asked for. studio_examples() lists the set with them.

#include <string>

#include "penmime/pipeline/studio_motions.h"

namespace penmime::studio {

struct LocomotionSpec {
  std::string name;
  double speed = 1.3;    // m/s along the path
  double turn_rate = 0;  // degrees per second, > 0 curves left
  bool run = false;
  double tilt = 0, bend = 0;  // degrees of lean held through the cycle (> 0 right / forward)
  double duck = 0;            // metres the pelvis is held lower
};
StudioExample locomotion(const LocomotionSpec& spec);

// A walk at `speed` that leaps off the right foot, flies `height` metres
// above the first frame's pelvis, lands on the left and walks on.
StudioExample walking_jump(const std::string& name, double speed, double height);

struct StandingSpec {
  std::string name;
  double tilt = 0, bend = 0, duck = 0;  // the extreme the figure leans or crouches to
};
StudioExample standing(const StandingSpec& spec);

StudioExample standing_jump(const std::string& name, double height);

// A turn on the spot by `angle` degrees (> 0 left) in four steps, the foot on
// the turning side first.
StudioExample turn(const std::string& name, double angle);

// Two steps (the leading foot, then the other joins it) of 32 cm in the
// direction `angle` degrees from the facing (left +90, right -90, back 180).
StudioExample step(const std::string& name, ModuleKind module, double angle);

}  // namespace penmime::studio
