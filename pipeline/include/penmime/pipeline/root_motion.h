#pragma once
// Root decomposition of a whole clip (DESIGN §2): per frame, the character
// frame on the ground and the pelvis relative to it. The clip must already be
// in the DESIGN §2 world frame (+Y up).

#include <vector>

#include "penmime/character_frame.h"
#include "penmime/clip.h"

namespace penmime {

struct RootMotion {
  int pelvis = 0;                    // joint whose world transform is decomposed
  Eigen::Vector3f facing_in_pelvis;  // the facing direction in the pelvis's local space
  std::vector<RootDecomposition> frames;
};

// The facing of frame 0 comes from the left/right joint pairs
// ((left - right) x up); without such names the figure is taken to face +Z.
RootMotion decompose_clip_root(const Clip& clip);

// World positions of every joint in every frame, frame-major.
std::vector<Eigen::Vector3f> world_positions(const Clip& clip);

}  // namespace penmime
