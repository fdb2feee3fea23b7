#include "penmime/pipeline/blend_basis_fit.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "penmime/blend_weights.h"
#include "penmime/posture_layer.h"

namespace penmime {
namespace {

void check_input(const std::vector<std::vector<float>>& vectors) {
  if (vectors.empty()) throw std::invalid_argument("fit_blend_basis: no examples");
  const size_t dims = vectors.front().size();
  if (vectors.size() > static_cast<size_t>(kMaxBlendExamples))
    throw std::invalid_argument("fit_blend_basis: " + std::to_string(vectors.size()) +
                                " examples, at most " + std::to_string(kMaxBlendExamples));
  if (dims > static_cast<size_t>(kMaxBlendDims))
    throw std::invalid_argument("fit_blend_basis: " + std::to_string(dims) +
                                " parameters, at most " + std::to_string(kMaxBlendDims));
  for (size_t i = 0; i < vectors.size(); ++i) {
    if (vectors[i].size() != dims)
      throw std::invalid_argument("fit_blend_basis: example " + std::to_string(i) + " has " +
                                  std::to_string(vectors[i].size()) +
                                  " parameters, example 0 has " + std::to_string(dims));
    for (float v : vectors[i])
      if (!std::isfinite(v))
        throw std::invalid_argument("fit_blend_basis: example " + std::to_string(i) +
                                    " has a non-finite parameter");
  }
}

// Examples that differ in a parameter by less than this (degrees, m/s,
// metres) do not vary in it: two straight walks' angles differ by 1e-7
// from float noise, and 1 / that would be a scale no package may hold.
constexpr float kNoVariation = 1e-4f;

void fit_normalisation(const std::vector<std::vector<float>>& vectors, BlendBasis& basis) {
  basis.offset.assign(basis.dims, 0.0f);
  basis.scale.assign(basis.dims, 0.0f);
  for (int k = 0; k < basis.dims; ++k) {
    float lo = vectors[0][k], hi = lo;
    for (const auto& v : vectors) lo = std::min(lo, v[k]), hi = std::max(hi, v[k]);
    basis.offset[k] = 0.5f * (lo + hi);
    if (hi - lo > kNoVariation) basis.scale[k] = 1.0f / (hi - lo);
  }
}

// Normalised points, one row per example, in double for the fit.
Eigen::MatrixXd normalised_points(const std::vector<std::vector<float>>& vectors,
                                  BlendBasis& basis) {
  Eigen::MatrixXd points(basis.examples, basis.dims);
  basis.points.resize(static_cast<size_t>(basis.examples) * basis.dims);
  for (int j = 0; j < basis.examples; ++j)
    for (int k = 0; k < basis.dims; ++k) {
      const float q = (vectors[j][k] - basis.offset[k]) * basis.scale[k];
      basis.points[static_cast<size_t>(k) * basis.examples + j] = q;
      points(j, k) = q;  // the float value, as evaluation will see it
    }
  return points;
}

void fit_radii(const Eigen::MatrixXd& points, BlendBasis& basis) {
  basis.radius.assign(basis.examples, 1.0f);
  for (int j = 0; j < basis.examples; ++j) {
    double nearest = std::numeric_limits<double>::infinity();
    for (int i = 0; i < basis.examples; ++i) {
      if (i == j) continue;
      const double d = (points.row(i) - points.row(j)).norm();
      if (d < kDuplicateDistance)
        throw std::invalid_argument("fit_blend_basis: examples " + std::to_string(std::min(i, j)) +
                                    " and " + std::to_string(std::max(i, j)) +
                                    " have the same parameters");
      nearest = std::min(nearest, d);
    }
    if (std::isfinite(nearest)) basis.radius[j] = static_cast<float>(kBlendRadiusFactor * nearest);
  }
}

// Linear part: row i holds the coefficients of w_i over [q;1]. Fitted on q
// centred at the examples' mean (then folded back into the constant term) so
// that the minimum-norm solution of a rank-deficient fit still sums to 1.
Eigen::MatrixXd fit_linear(const Eigen::MatrixXd& points) {
  const int n = static_cast<int>(points.rows()), d = static_cast<int>(points.cols());
  const Eigen::RowVectorXd mean = points.colwise().mean();
  Eigen::MatrixXd design(n, d + 1);
  design.leftCols(d) = points.rowwise() - mean;
  design.col(d).setOnes();
  const Eigen::MatrixXd centred =
      design.completeOrthogonalDecomposition().solve(Eigen::MatrixXd::Identity(n, n)).transpose();
  Eigen::MatrixXd linear = centred;
  linear.col(d) -= centred.leftCols(d) * mean.transpose();
  return linear;
}

Eigen::MatrixXd radial_design(const Eigen::MatrixXd& points, const BlendBasis& basis) {
  const int n = basis.examples;
  Eigen::MatrixXd phi(n, n);  // phi(a, j) = B_j at example a
  for (int a = 0; a < n; ++a)
    for (int j = 0; j < n; ++j)
      phi(a, j) = cubic_bspline((points.row(a) - points.row(j)).norm() / double(basis.radius[j]));
  return phi;
}

void store(const Eigen::MatrixXd& m, std::vector<float>& out) {
  out.resize(static_cast<size_t>(m.size()));
  for (int r = 0; r < m.rows(); ++r)
    for (int c = 0; c < m.cols(); ++c) out[static_cast<size_t>(r) * m.cols() + c] = float(m(r, c));
}

}  // namespace

BlendBasis fit_blend_basis(const std::vector<std::vector<float>>& parameter_vectors) {
  check_input(parameter_vectors);
  BlendBasis basis;
  basis.examples = static_cast<int>(parameter_vectors.size());
  basis.dims = static_cast<int>(parameter_vectors.front().size());
  fit_normalisation(parameter_vectors, basis);
  const Eigen::MatrixXd points = normalised_points(parameter_vectors, basis);
  fit_radii(points, basis);

  const int n = basis.examples, d = basis.dims;
  const Eigen::MatrixXd linear = fit_linear(points);
  Eigen::MatrixXd design(n, d + 1);
  design.leftCols(d) = points;
  design.col(d).setOnes();
  // residual(a, i): what w_i still misses at example a after the linear part.
  const Eigen::MatrixXd residual = Eigen::MatrixXd::Identity(n, n) - design * linear.transpose();
  const Eigen::MatrixXd radial =
      radial_design(points, basis).colPivHouseholderQr().solve(residual).transpose();
  store(linear.transpose(), basis.linear);
  store(radial.transpose(), basis.radial);
  return basis;
}

namespace {

// How far a posture dimension of the examples varies apart from their other
// parameters: the spread of its residuals from the least-squares plane over
// those (a run that leans more than a walk leans with its speed, not by
// intent). Where the examples are no more than that plane needs, nothing is
// left over.
float spread_apart_from_others(const std::vector<std::vector<float>>& parameters,
                               const std::vector<bool>& posture, size_t k) {
  const size_t n = parameters.size();
  size_t others = 0;
  for (size_t c = 0; c < posture.size(); ++c) others += !posture[c];
  Eigen::MatrixXd design(n, others + 1);
  Eigen::VectorXd values(n);
  for (size_t e = 0; e < n; ++e) {
    int column = 0;
    for (size_t c = 0; c < posture.size(); ++c)
      if (!posture[c]) design(e, column++) = parameters[e][c];
    design(e, column) = 1;
    values(e) = parameters[e][k];
  }
  const Eigen::VectorXd residuals =
      values - design * design.completeOrthogonalDecomposition().solve(values);
  return static_cast<float>(residuals.maxCoeff() - residuals.minCoeff());
}

}  // namespace

BlendBasis fit_module_basis(ModuleKind kind, const std::vector<std::vector<float>>& parameters) {
  check_input(parameters);
  const std::vector<Parameter>& names = module_parameters(kind);
  std::vector<bool> posture(parameters.front().size(), false);
  for (size_t k = 0; k < names.size() && k < posture.size(); ++k)
    posture[k] = std::find(kPostureParameters.begin(), kPostureParameters.end(), names[k]) !=
                 kPostureParameters.end();
  std::vector<std::vector<float>> blended = parameters;
  for (size_t k = 0; k < posture.size() && !layer_holds_posture(kind); ++k) {
    if (!posture[k]) continue;
    float lo = INFINITY, hi = -INFINITY;
    for (const auto& v : parameters) lo = std::min(lo, v[k]), hi = std::max(hi, v[k]);
    if (posture_spread_is_deliberate(names[k], hi - lo) &&
        posture_spread_is_deliberate(names[k], spread_apart_from_others(parameters, posture, k)))
      continue;
    for (auto& v : blended) v[k] = 0.5f * (lo + hi);
  }
  return fit_blend_basis(blended);
}

}  // namespace penmime
