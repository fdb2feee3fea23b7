#pragma once
// Finding the legs of a skeleton by joint names, across CMU ("LeftUpLeg/
// LeftLeg/LeftFoot/LeftToeBase", "LeftHip/LeftKnee/LeftAnkle/LeftToe"),
// Bandai-Namco ("UpperLeg_L/LowerLeg_L/Foot_L/Toes_L") and Blender/glTF
// ("UpperLeg.L/LowerLeg.L/Foot.L") conventions.

#include <array>

#include "penmime/motion_set.h"
#include "penmime/skeleton.h"

namespace penmime {

// Hip, knee, ankle and toe of each leg, indexed by Foot. The toe is the toe
// joint's End Site ("<Toe>_end") when that site has a non-zero offset: it is
// the toe tip, the last point of the foot to leave the ground. Skeletons
// without a toe joint (IK rigs such as RobotExpressive) get toe = -1. The
// ankle need not descend from the knee (IK rigs parent the foot elsewhere).
// Throws std::runtime_error naming the missing joint when a leg is not found.
std::array<Leg, 2> find_legs(const Skeleton& skeleton);

}  // namespace penmime
