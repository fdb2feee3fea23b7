#pragma once
// What analysis and authors attach to a clip, in clip frames: foot contacts
// and keyframes. The database stores these; analysis proposes them.

#include "penmime/motion_set.h"

namespace penmime {

// A foot is planted from `first_frame` to `last_frame` (inclusive clip frames).
struct FootContact {
  Foot foot = Foot::left;
  int first_frame = 0, last_frame = 0;
};

// A keyframe of an example, at a (possibly fractional) clip frame.
struct ClipKeyframe {
  double frame = 0;
  KeyframeKind kind = KeyframeKind::left_down;
};

}  // namespace penmime
