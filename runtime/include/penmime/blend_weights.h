#pragma once
// Evaluation of a fitted BlendBasis (DESIGN §6): the weight of every example
// of a module at a parameter vector. Allocation-free; called every frame.

#include <cmath>

#include "penmime/motion_set.h"

namespace penmime {

// Scratch lives on the stack, so a basis may not exceed these; the package
// reader and fit_blend_basis refuse larger ones.
inline constexpr int kMaxBlendDims = 8;
inline constexpr int kMaxBlendExamples = 128;

// After normalisation the examples span [-0.5, 0.5] in every dimension that
// varies (fit_blend_basis). Beyond that box, over a margin of a quarter of the
// examples' range, the weights fade to convex ones; past the margin q is
// clamped, so nothing extrapolates further.
inline constexpr float kBlendExampleHalfWidth = 0.5f;
inline constexpr float kBlendMargin = 0.25f;

// The cubic B-spline of support 2 scaled so that B(0) = 1 (Park et al. 2002).
template <typename T>
T cubic_bspline(T x) {
  x = std::abs(x);
  if (x >= T(2)) return T(0);
  if (x >= T(1)) return T(0.25) * (T(2) - x) * (T(2) - x) * (T(2) - x);
  return T(1) - T(1.5) * x * x + T(0.75) * x * x * x;
}

// The cardinal basis as fitted, at `params` (basis.dims values): no clamping.
// Reproduces each example exactly at its own parameters (|w - delta| < 1e-5 in
// float) and sums to 1 everywhere, but may be negative or exceed 1.
void blend_weights_unclamped(const BlendBasis& basis, const float* params, float* weights_out);

// The weights the runtime blends with. Inside the examples' box: the cardinal
// weights as they are, which reproduce motion that is linear in the parameters
// exactly (clamping there would not: in a 1-D set at 0, 2, 3, 4 it moves the
// blended parameter by 18% of the range). Outside it, q is clamped to the box
// plus the margin, and the weights fade linearly over the margin (by the
// largest excess over any dimension) to their convex form: negative weights
// set to 0, the rest renormalised to sum 1. So weights always sum to 1, change
// continuously, and beyond the margin are non-negative and constant along the
// way out: a parameter far outside the examples never extrapolates a pose.
// Example parameters give exactly their example. `weights_out` receives
// basis.examples values.
void blend_weights(const BlendBasis& basis, const float* params, float* weights_out);

}  // namespace penmime
