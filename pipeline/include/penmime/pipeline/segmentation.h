#pragma once
// Cutting a long locomotion clip into examples of one gait cycle each.

#include <optional>
#include <vector>

#include "penmime/pipeline/clip_annotations.h"

namespace penmime {

struct FrameRange {
  int first = 0, last = 0;  // inclusive clip frames
};

// Cycles from a down of `foot` to that foot's next down, in order. Successive
// cycles share their boundary frame (the end of one is the start of the
// next) and never overlap otherwise. A cycle counts only when the other foot
// lands exactly once inside it, which rejects standing pauses and shuffles.
// Without `foot`, the foot that lands first is used. A contact starting at
// frame 0 is not a landing (it began before the recording).
std::vector<FrameRange> segment_cycles(const std::vector<FootContact>& contacts,
                                       std::optional<Foot> foot = std::nullopt);

}  // namespace penmime
