#pragma once
// Leave-one-out blend error of a module (DESIGN §10): how well the other
// examples, blended at an example's own parameters, predict that example.

#include <Eigen/Core>
#include <vector>

#include "penmime/motion_set.h"
#include "penmime/skeleton.h"

namespace penmime {

// For each example i: fits the basis on the other examples, evaluates the
// runtime weights (blend_weights, so a hull vertex is predicted by bounded
// extrapolation) at i's parameters, and at phases 0, 1/4, ... of every
// keyframe segment blends the others' poses at their aligned times (keyframe k
// of i maps to keyframe k of each other example, piecewise linear between; all
// examples run over their whole duration instead when some example's keyframes
// do not follow the module's sequence). Rotations blend in the tangent space of
// the highest-weighted example's rotation (hemisphere-aligned log map, weighted
// sum, exp back: the exact blend of DESIGN §6); translations and scales
// linearly. Every pose is first expressed in its own character frame (pelvis
// ground position and yaw, DESIGN §2), which removes global root translation
// and yaw. Returns, per example, the mean joint position error in metres.
// Fewer than 3 examples: NaN for each (leaving one out leaves at most one
// example, which predicts nothing). Throws std::invalid_argument for an example
// without frames of `skeleton`, and what fit_blend_basis throws.
std::vector<double> leave_one_out_errors(
    const Module& module, const Skeleton& skeleton, int pelvis = 0,
    const Eigen::Vector3f& facing_in_pelvis = Eigen::Vector3f::UnitZ());

}  // namespace penmime
