#pragma once
// What a fuzz target does with a package the loader accepts: a second of a
// pen stroke with a press and a release (locomotion, a jump) through a
// figure, whose joint transforms must stay finite.

#include "fuzz_checks.h"
#include "penmime/figure.h"

namespace penmime::fuzz {

inline void drive_figure(const MotionSet& set) {
  Figure figure(set);
  for (int frame = 0; frame < 60; ++frame) {
    const double t = frame / 60.0;
    const PenSample pen{t, float(100 + 80 * t),  100, frame < 40 ? 0.5f : 0.0f, 0,
                        0, frame < 40 ? 1u : 0u, true};
    figure.update(1 / 60.0, {&pen, 1});
    for (const Eigen::Affine3f& m : figure.world_transforms())
      check(m.matrix().allFinite(), "a joint transform that is not finite");
  }
}

}  // namespace penmime::fuzz
