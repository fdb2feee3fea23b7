#pragma once
// In-place clips (DESIGN §3): game assets whose feet cycle while the root
// stays on the spot get their travel from the planted feet: the stance foot's
// backward slide becomes the root's forward motion, so that the foot stays
// where it was put down.

#include <array>
#include <optional>
#include <string_view>
#include <vector>

#include "penmime/clip.h"
#include "penmime/motion_set.h"
#include "penmime/pipeline/clip_annotations.h"

namespace penmime {

// `set add --root-motion` / a recipe's "root_motion".
enum class RootMotionMode {
  automatic,  // from the feet for an in-place clip of a travelling module, with a warning
  keep,       // as recorded
  from_feet,  // from the feet, whatever the root does
};
std::optional<RootMotionMode> parse_root_motion(std::string_view text);  // auto|keep|from-feet

struct InPlaceMeasure {
  double root_speed = 0;  // m/s: the body root's chord over the clip's duration
  double foot_speed = 0;  // m/s: the planted feet's mean horizontal slide
  bool in_place() const;  // the feet slide, the root stays
};
// `contacts`: the stances, found by height alone (an in-place stance foot
// slides back fast enough to fail a speed threshold).
InPlaceMeasure measure_in_place(const Clip& clip, const std::vector<FootContact>& contacts,
                                const std::array<Leg, 2>& legs);

// Adds to the clip's top joint the travel that holds its planted feet still
// (in flight: the last stance's velocity); returns the mean speed added, m/s.
double add_travel_from_feet(Clip& clip, const std::vector<FootContact>& contacts,
                            const std::array<Leg, 2>& legs);

}  // namespace penmime
