#pragma once
// Offline fit of the cardinal radial basis a module blends its examples with
// (DESIGN §6; Rose et al. 1998 with Park et al. 2002's cubic B-spline).

#include <vector>

#include "penmime/motion_set.h"

namespace penmime {

// Radius of example j's radial function: this factor times the distance to its
// nearest other example (normalised units), so that its support (2 radii)
// just covers its neighbourhood. Wider supports make the cardinal weights
// oscillate more between examples (1-D set at 0, 2, 3, 4: the most negative
// weight is -0.15 with 1, -0.50 with 1.5, -0.79 with 2).
inline constexpr double kBlendRadiusFactor = 1.0;

// Two examples closer than this (normalised units) have the same parameters.
inline constexpr double kDuplicateDistance = 1e-6;

// Fits the basis for one parameter vector per example (all of one size):
// - each dimension is normalised by its range: offset = the midpoint, scale =
//   1 / (max - min), so the examples span [-0.5, 0.5]; a dimension without
//   variation gets scale 0 and plays no part;
// - the linear part is the minimum-norm least-squares fit of w_i(p_j) = delta_ij
//   over [q;1] (centred, so the linear parts alone already sum to 1);
// - the radial part solves the residual exactly (ColPivHouseholderQR).
// One example gets w = 1 everywhere. Throws std::invalid_argument for no
// examples, vectors of different sizes, non-finite values, or more than
// kMaxBlendDims / kMaxBlendExamples; and for two examples with the same
// parameters ("examples 2 and 5 have the same parameters"), which would make
// the exact fit impossible: the author removes one or changes a parameter.
BlendBasis fit_blend_basis(const std::vector<std::vector<float>>& parameter_vectors);

// The basis a module of `kind` blends its examples with: fit_blend_basis over
// `parameters` (module_parameters(kind) order), with the posture dimensions
// the posture layer does left out (posture_layer.h): those the examples do not
// vary in deliberately, overall or apart from their other parameters (a run
// that leans more than a walk). Kept in, a lean or a duck the examples happen
// to have, which the engine asks for as 0, moved the weights of the other
// dimensions: a Bandai walk asked for its dash's speed and turning blended
// half the walk, and a walk asked to lean left blended the dash.
BlendBasis fit_module_basis(ModuleKind kind, const std::vector<std::vector<float>>& parameters);

}  // namespace penmime
