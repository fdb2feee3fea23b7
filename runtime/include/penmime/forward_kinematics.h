#pragma once
// Forward kinematics: the one function that turns local joint transforms into
// world transforms (DESIGN §3). Used by the runtime, the pipeline and the editor.

#include <Eigen/Geometry>
#include <span>

#include "penmime/pose.h"
#include "penmime/skeleton.h"

namespace penmime {

// world[j] = world[parent(j)] * T(translation_j) * R(rotation_j) * S(scale_j),
// with world[parent(root)] = root_parent. `world` must hold joint_count() entries.
void forward_kinematics(const Skeleton& skeleton, const Pose& pose,
                        const Eigen::Affine3f& root_parent, std::span<Eigen::Affine3f> world);

}  // namespace penmime
