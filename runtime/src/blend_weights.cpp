#include "penmime/blend_weights.h"

#include <algorithm>
#include <cassert>
#include <cmath>

#include "cpu_clones.h"

namespace penmime {
namespace {

// Normalised parameters; a dimension with scale 0 is 0.
void normalise(const BlendBasis& basis, const float* params, float* q) {
  for (int k = 0; k < basis.dims; ++k) q[k] = (params[k] - basis.offset[k]) * basis.scale[k];
}

// Clamps q to the box plus margin; returns how far into the margin it was
// (0 inside the examples' box, 1 at or beyond the margin's edge).
float clamp_to_box(int dims, float* q) {
  constexpr float limit = kBlendExampleHalfWidth + kBlendMargin;
  float excess = 0;
  for (int k = 0; k < dims; ++k) {
    q[k] = std::clamp(q[k], -limit, limit);
    excess = std::max(excess, std::abs(q[k]) - kBlendExampleHalfWidth);
  }
  return excess / kBlendMargin;
}

// The B-spline has support 2 (in radii): only the examples near q have a
// radial term, so only their columns of the radial coefficients are read.
// The dimension is a constant here so that the loops over it unroll: with
// the count read at run time they were three quarters of the cost.
// The coefficients are example-minor: each term is added to all the weights
// in one loop.
template <int dims>
[[gnu::always_inline]] inline void cardinal_weights(const BlendBasis& basis, const float* q,
                                                    float* __restrict weights_out) {
  const size_t n = basis.examples;
  const float* constant = &basis.linear[dims * n];
  for (size_t i = 0; i < n; ++i) weights_out[i] = constant[i];
  for (int k = 0; k < dims; ++k) {
    const float* linear = &basis.linear[k * n];
    for (size_t i = 0; i < n; ++i) weights_out[i] += linear[i] * q[k];
  }
  float distance2[kMaxBlendExamples];
  std::fill_n(distance2, n, 0.0f);
  for (int k = 0; k < dims; ++k) {
    const float* coordinate = &basis.points[k * n];
    for (size_t j = 0; j < n; ++j) distance2[j] += (q[k] - coordinate[j]) * (q[k] - coordinate[j]);
  }
  for (size_t j = 0; j < n; ++j) {
    const float radius = basis.radius[j];
    if (!(distance2[j] < 4 * radius * radius)) continue;
    const float radial = cubic_bspline(std::sqrt(distance2[j]) / radius);
    const float* coefficients = &basis.radial[j * n];
    for (size_t i = 0; i < n; ++i) weights_out[i] += coefficients[i] * radial;
  }
}

PENMIME_CPU_CLONES void cardinal_weights(const BlendBasis& basis, const float* q,
                                         float* weights_out) {
  static_assert(kMaxBlendDims == 8);
  switch (basis.dims) {
    case 0:
      return cardinal_weights<0>(basis, q, weights_out);
    case 1:
      return cardinal_weights<1>(basis, q, weights_out);
    case 2:
      return cardinal_weights<2>(basis, q, weights_out);
    case 3:
      return cardinal_weights<3>(basis, q, weights_out);
    case 4:
      return cardinal_weights<4>(basis, q, weights_out);
    case 5:
      return cardinal_weights<5>(basis, q, weights_out);
    case 6:
      return cardinal_weights<6>(basis, q, weights_out);
    case 7:
      return cardinal_weights<7>(basis, q, weights_out);
    case 8:
      return cardinal_weights<8>(basis, q, weights_out);
  }
}

// weights := (1 - t) * weights + t * convex(weights).
void fade_to_convex(int n, float t, float* weights) {
  float positive = 0;
  for (int i = 0; i < n; ++i) positive += std::max(weights[i], 0.0f);
  // The weights sum to 1, so the positive ones sum to at least ~1; only a
  // degenerate basis has nothing positive, and then all examples count alike.
  for (int i = 0; i < n; ++i) {
    const float convex = positive > 0 ? std::max(weights[i], 0.0f) / positive : 1.0f / n;
    weights[i] += t * (convex - weights[i]);
  }
}

}  // namespace

void blend_weights_unclamped(const BlendBasis& basis, const float* params, float* weights_out) {
  assert(basis.dims <= kMaxBlendDims && basis.examples <= kMaxBlendExamples);
  float q[kMaxBlendDims] = {};
  normalise(basis, params, q);
  cardinal_weights(basis, q, weights_out);
}

PENMIME_CPU_CLONES void blend_weights(const BlendBasis& basis, const float* params,
                                      float* weights_out) {
  assert(basis.dims <= kMaxBlendDims && basis.examples <= kMaxBlendExamples);
  float q[kMaxBlendDims] = {};
  normalise(basis, params, q);
  const float fade = clamp_to_box(basis.dims, q);
  cardinal_weights(basis, q, weights_out);
  if (fade > 0) fade_to_convex(basis.examples, fade, weights_out);
}

}  // namespace penmime
