#pragma once
// The joint that carries the body (DESIGN §3): the pelvis, where both legs
// (hip to foot) and the spine meet, whatever static joints sit above it
// (Bandai's `joint_Root`, a glTF armature's scene nodes). The character
// frame, the log's `root` and the metrics follow it.

#include <string>
#include <vector>

#include "penmime/clip.h"
#include "penmime/skeleton.h"

namespace penmime {

struct BodyRoot {
  int joint = 0;
  std::string reason;  // which joints decided it, for `penmime inspect`
};

// The lowest joint that is one of `joints` or above each of them (the rule
// of the body root, and of the pelvis of a joint map); joints of -1 are left
// out; -1 when none is left.
int lowest_common_ancestor(const Skeleton& skeleton, const std::vector<int>& joints);

// The lowest joint whose subtree holds both legs (hip, knee, ankle and toe:
// IK rigs parent the feet away from the thighs) and the spine. Without legs
// found by name: the first joint with two or more children, else joint 0.
BodyRoot find_body_root(const Skeleton& skeleton);

// The joints above `joint` (root first) that move in `clip`: their local
// transform changes by more than 1 mm or 0.1°. Static ones are scaffolding.
std::vector<int> moving_joints_above(const Clip& clip, int joint);

}  // namespace penmime
