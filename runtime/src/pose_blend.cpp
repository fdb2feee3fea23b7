// The per-frame blend: the examples' rows summed, the sums turned back into
// a pose, and the root's motion between two times of an example. The tracks
// it reads are prepared at load time (blend_tracks.cpp).

#include "penmime/pose_blend.h"

#include <algorithm>
#include <array>
#include <cmath>

#include "cpu_clones.h"
#include "quat_simd.h"

namespace penmime {

using quat_simd::cos_sinc, quat_simd::kSeriesLimit2;

namespace {

// out_i += wa * a_i + wb * b_i for n floats, n a multiple of 16 (a blend
// row's length), out apart from a and b: no tail, no overlap test.
EIGEN_ALWAYS_INLINE void add_weighted(float* __restrict out, const float* __restrict a,
                                      const float* __restrict b, float wa, float wb, size_t n) {
  n = n / 16 * 16;  // tells the compiler so: it drops the scalar tail
  for (size_t i = 0; i < n; ++i) out[i] += wa * a[i] + wb * b[i];
}

// add_to_blend of one example; inlined into the loop over many.
EIGEN_ALWAYS_INLINE void add_example(const Module& m, int example, FrameSample at, float weight,
                                     BlendBuffer& buffer) {
  const size_t floats = m.blend_tracks.layout.floats;
  const float* rows = m.blend_tracks.rows[example].data();
  const int next = next_frame(m.examples[example].motion, at);
  add_weighted(buffer.sums.data(), rows + at.frame * floats, rows + next * floats,
               weight * (1 - at.u), weight * at.u, floats);
  buffer.track_weight += weight;
}

}  // namespace

Eigen::Quaternionf exp_map(const Eigen::Vector3f& v) {
  const float a2 = v.squaredNorm();
  if (a2 < kSeriesLimit2) {
    float c, sinc;
    cos_sinc(a2, c, sinc);
    return {c, sinc * v.x(), sinc * v.y(), sinc * v.z()};
  }
  const float angle = std::sqrt(a2);
  const Eigen::Vector3f axis = std::sin(angle) / angle * v;
  return {std::cos(angle), axis.x(), axis.y(), axis.z()};
}

PENMIME_CPU_CLONES RootStep root_step_between(const Clip& clip,
                                              const std::vector<ExampleFrame>& frames,
                                              FrameSample t0, FrameSample t1) {
  const ExampleFrame &a = frames[t0.frame], &a_next = frames[next_frame(clip, t0)];
  const ExampleFrame &b = frames[t1.frame], &b_next = frames[next_frame(clip, t1)];
  const Eigen::Vector2f d = b.ground_position +
                            t1.u * (b_next.ground_position - b.ground_position) -
                            a.ground_position - t0.u * (a_next.ground_position - a.ground_position);
  // t0's facing (sin, cos): frame a's turned on by `turn`, a few degrees.
  const float turn = t0.u * (a_next.yaw - a.yaw);
  float c, s;
  if (turn * turn < kSeriesLimit2) {
    float sinc;
    cos_sinc(turn * turn, c, sinc);
    s = sinc * turn;
  } else {
    c = std::cos(turn), s = std::sin(turn);
  }
  const float sin0 = a.facing.x() * c + a.facing.y() * s;
  const float cos0 = a.facing.y() * c - a.facing.x() * s;
  RootStep out;
  out.offset = {cos0 * d.x() - sin0 * d.y(), sin0 * d.x() + cos0 * d.y()};
  out.yaw = b.yaw + t1.u * (b_next.yaw - b.yaw) - a.yaw - turn;
  return out;
}

void BlendBuffer::resize(const MotionSet& set) {
  int floats = 0;
  for (const Module& m : set.modules) floats = std::max(floats, m.blend_tracks.layout.floats);
  sums.assign(floats, 0);
  translations.assign(set.skeleton.joint_count(), Eigen::Vector3f::Zero());
}

PENMIME_CPU_CLONES void add_to_blend(const Module& m, int example, FrameSample at, float weight,
                                     BlendBuffer& buffer) {
  add_example(m, example, at, weight, buffer);
}

PENMIME_CPU_CLONES void add_to_blend(const Module& m, std::span<const ActiveExample> examples,
                                     BlendBuffer& buffer) {
  for (const ActiveExample& e : examples) add_example(m, e.example, e.at, e.weight, buffer);
}

void add_to_blend(const Pose& pose, const Eigen::Quaternionf& pelvis_rotation,
                  const Eigen::Vector3f& pelvis_offset, const BlendTracks& tracks, float weight,
                  BlendBuffer& buffer) {
  float* sums = buffer.sums.data();
  for (size_t j = 0; j < tracks.reference.size(); ++j)
    Eigen::Map<Eigen::Vector3f>(sums + 3 * j) +=
        weight * tangent_at(tracks.reference[j], pose.rotations[j]);
  Eigen::Map<Eigen::Vector3f>(sums + tracks.layout.pelvis_tangent) +=
      weight * tangent_at(tracks.pelvis_reference, pelvis_rotation);
  Eigen::Map<Eigen::Vector3f>(sums + tracks.layout.pelvis_offset) += weight * pelvis_offset;
  for (size_t j = 0; j < buffer.translations.size(); ++j)
    buffer.translations[j] += weight * pose.translations[j];
  buffer.posture_weight += weight;
}

PENMIME_CPU_CLONES PelvisBlend finish_blend(BlendBuffer& buffer, const BlendTracks& tracks,
                                            Pose& out) {
  const BlendRowLayout& layout = tracks.layout;
  float* sums = buffer.sums.data();
  // reference * exp(tangent) for the tangents j .. j + 3: four lanes at once,
  // or one by one where a half-angle is beyond the series.
  // or one by one where a half-angle is beyond the series.
  const auto finish_block = [&](int j, const Eigen::Quaternionf* reference,
                                Eigen::Quaternionf* result) {
    if constexpr (quat_simd::kFourLanes)
      if (quat_simd::exp_about4(sums + 3 * j, reference, result)) return;
    for (int k = 0; k < 4; ++k)
      result[k] = (reference[k] * exp_map(Eigen::Map<const Eigen::Vector3f>(sums + 3 * (j + k))))
                      .normalized();
  };
  const int joints = static_cast<int>(tracks.reference.size());
  int j = 0;
  for (; j + 4 <= joints; j += 4) finish_block(j, &tracks.reference[j], &out.rotations[j]);
  // The last block: the joints left and the pelvis, padded with identities.
  std::array<Eigen::Quaternionf, 4> reference, result;
  for (int k = 0; k < 4; ++k)
    reference[k] = j + k < joints    ? tracks.reference[j + k]
                   : j + k == joints ? tracks.pelvis_reference
                                     : Eigen::Quaternionf::Identity();
  finish_block(j, reference.data(), result.data());
  std::copy(result.begin(), result.begin() + (joints - j), out.rotations.begin() + j);
  const PelvisBlend pelvis{result[joints - j],
                           Eigen::Map<const Eigen::Vector3f>(sums + layout.pelvis_offset)};

  for (int k = 0; k < joints; ++k)
    out.translations[k] = buffer.track_weight * tracks.fixed_translation[k];
  if (buffer.posture_weight > 0) {
    for (int k = 0; k < joints; ++k) out.translations[k] += buffer.translations[k];
    std::fill(buffer.translations.begin(), buffer.translations.end(), Eigen::Vector3f::Zero());
  }
  const float* moving = sums + layout.translations;
  for (const JointRun& r : tracks.moving_translations)
    for (int k = r.first; k < r.first + r.count; ++k, moving += 3)
      out.translations[k] += Eigen::Map<const Eigen::Vector3f>(moving);
  std::fill_n(sums, layout.floats, 0.0f);
  buffer.posture_weight = 0;
  buffer.track_weight = 0;
  return pelvis;
}

Eigen::Quaternionf blend_rotations_exact(std::span<const Eigen::Quaternionf> q,
                                         const float* weights,
                                         const Eigen::Quaternionf& reference) {
  Eigen::Vector3f tangent = Eigen::Vector3f::Zero();
  for (size_t i = 0; i < q.size(); ++i) {
    Eigen::Quaternionf d = reference.conjugate() * q[i];
    if (d.w() < 0) d.coeffs() = -d.coeffs();
    const float s = d.vec().norm();
    if (s > 1e-9f) tangent += weights[i] * std::atan2(s, d.w()) / s * d.vec();
  }
  return (reference * exp_map(tangent)).normalized();
}

}  // namespace penmime
