#pragma once
// The `studio` motion set's examples (issue 7), generated the way a keyframe
// animator works: key poses per phase of a gait, feet planted at spots and
// swung between them, the pelvis bobbing and swaying, the shoulders turning
// against the hips, the arms against the legs, anticipation and
// follow-through around jumps whose flight is ballistic (g = 9.81 m/s²).
//
// Deterministic: the same build always writes the same clips.

#include <string>
#include <utility>
#include <vector>

#include "penmime/clip.h"
#include "penmime/motion_set.h"
#include "penmime/pipeline/clip_annotations.h"

namespace penmime::studio {

struct StudioExample {
  std::string name;  // also the BVH file's stem
  ModuleKind module;
  Clip clip;  // centimetres, +Y up, facing +Z, 60 fps
  // The example's frames: one gait cycle (right foot-down to right foot-down)
  // for locomotion, the whole clip otherwise.
  int first_frame = 0, last_frame = 0;
  // Keyframes by construction: where the generator puts the feet down and
  // lifts them (a foot is down from its plant's first frame), takeoff and
  // landing for jumps; in module sequence order.
  std::vector<ClipKeyframe> keyframes;
  // What the generator means, in DESIGN §4 units: speed, angle and height
  // exactly; tilt, bend_stretch and duck as keyed (the lean of the
  // pelvis-to-neck line and the crouch the animator asked for).
  std::vector<std::pair<Parameter, double>> intended;
};

std::vector<StudioExample> studio_examples();

}  // namespace penmime::studio
