// Load-time preparation of a module's blend tracks (pose_blend.h): the
// reference rotations, the fixed translations, each example's rows of
// tangents and its root path, after loading or assembling a set. The
// per-frame blend that reads them is pose_blend.cpp.

#include "penmime/pose_blend.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <numeric>
#if defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#endif

#include "cpu_clones.h"
#include "penmime/root_correction.h"
#include "penmime/timewarp.h"
#include "quat_simd.h"

namespace penmime {
namespace {

// A reference orientation: the normalised sum of the rotations added, each
// put on the first one's hemisphere; the first itself if they cancel out
// (identity if none was added).
struct RotationMean {
  Eigen::Vector4f sum = Eigen::Vector4f::Zero();
  Eigen::Quaternionf first = Eigen::Quaternionf::Identity();
  bool empty = true;

  void add(const Eigen::Quaternionf& q) {
    if (empty) first = q, empty = false;
    sum += q.coeffs().dot(first.coeffs()) < 0 ? Eigen::Vector4f(-q.coeffs()) : q.coeffs();
  }
  Eigen::Quaternionf result() const {
    const float norm = sum.norm();
    return norm > 1e-6f ? Eigen::Quaternionf(Eigen::Vector4f(sum / norm)) : first;
  }
};

// Per joint, the mean of its rotations over the module's examples (every
// fourth frame: adjacent frames are close).
std::vector<Eigen::Quaternionf> mean_rotations(const Module& m, int joints) {
  std::vector<RotationMean> mean(joints);
  for (const Example& e : m.examples)
    for (int f = 0; f < e.motion.frame_count; f += 4) {
      const Eigen::Quaternionf* q = &e.motion.rotations[static_cast<size_t>(f) * joints];
      for (int j = 0; j < joints; ++j) mean[j].add(q[j]);
    }
  std::vector<Eigen::Quaternionf> out(joints);
  for (int j = 0; j < joints; ++j) out[j] = mean[j].result();
  return out;
}

// Flushes denormal floats to zero while it lives (SSE's FTZ and DAZ, on
// this thread). Rotations stored from matrices carry components like 1e-24,
// whose products are denormals, each a hundred cycles: they doubled the
// time to load the studio set.
struct DenormalsAsZero {
#if defined(__SSE__) || defined(_M_X64)
  unsigned int saved = _mm_getcsr();
  DenormalsAsZero() {
    _mm_setcsr(saved | 0x8040);
  }
  ~DenormalsAsZero() {
    _mm_setcsr(saved);
  }
#endif
};

// Translations closer than this (metres) are the same: a BVH's constant
// offsets, parsed from text, scaled and turned, differ in their last bits
// (the Bandai data: 19 of 27 joints "moved" by an ulp).
constexpr float kSameTranslation = 1e-5f;

// The joints whose translation is not the same in every frame of every
// example, in runs of consecutive joints, and the translation of the others.
void fixed_translations(const Module& m, int joints, BlendTracks& out) {
  const std::vector<Eigen::Vector3f>& first = m.examples.front().motion.translations;
  std::vector<bool> moving(joints, false);
  for (const Example& e : m.examples)
    for (size_t k = 0; k < e.motion.translations.size(); ++k)
      if (!((e.motion.translations[k] - first[k % joints]).cwiseAbs().maxCoeff() <=
            kSameTranslation))
        moving[k % joints] = true;
  out.fixed_translation.assign(joints, Eigen::Vector3f::Zero());
  for (int j = 0; j < joints; ++j) {
    if (!moving[j]) {
      out.fixed_translation[j] = first[j];
    } else if (!out.moving_translations.empty() &&
               out.moving_translations.back().first + out.moving_translations.back().count == j) {
      ++out.moving_translations.back().count;
    } else {
      out.moving_translations.push_back({j, 1});
    }
  }
  // Many short runs cost more than one long one (the loop's set-up per run).
  if (out.moving_translations.size() > 2) {
    out.moving_translations = {{0, joints}};
    out.fixed_translation.assign(joints, Eigen::Vector3f::Zero());
  }
}

// A clip's rotations as tangents about `reference` (one per joint), four
// consecutive rotations of the frame-major array at a time. Block b's
// references repeat with period joints / gcd(joints, 4), so they are
// transposed once per clip.
PENMIME_CPU_CLONES void clip_tangents(const Clip& clip,
                                      const std::vector<Eigen::Quaternionf>& reference,
                                      std::vector<Eigen::Vector3f>& out) {
  const int joints = clip.joint_count();
  const size_t n = clip.rotations.size();
  out.resize(n);
  size_t k = 0;
  if constexpr (quat_simd::kFourLanes) {
    const int period = joints / std::gcd(joints, 4);
    std::vector<quat_simd::Quaternions4> references(period);
    const auto joint_reference = [&](int b, int lane) -> const Eigen::Quaternionf& {
      return reference[(4 * b + lane) % joints];
    };
    for (int b = 0; b < period; ++b)
      references[b] = quat_simd::transpose4(joint_reference(b, 0), joint_reference(b, 1),
                                            joint_reference(b, 2), joint_reference(b, 3));
    // Each lane's tangent is stored as four floats, the fourth overwritten by
    // the next lane: the last block stays for the scalar loop.
    for (int b = 0; k + 4 < n; k += 4, b = b + 1 == period ? 0 : b + 1) {
      const Eigen::Quaternionf* q = &clip.rotations[k];
      quat_simd::store_tangents4(references[b], quat_simd::transpose4(q[0], q[1], q[2], q[3]),
                                 &out[k]);
    }
  }
  for (; k < n; ++k) out[k] = tangent_at(reference[k % joints], clip.rotations[k]);
}

// Frame f's row after its joint tangents: the pelvis's tangent and offset
// and the moving joints' translations.
void fill_row_root(const BlendTracks& tracks, const Clip& clip, int f, const RootSample& root,
                   float* row) {
  const BlendRowLayout& layout = tracks.layout;
  Eigen::Map<Eigen::Vector3f>(row + layout.pelvis_tangent) =
      tangent_at(tracks.pelvis_reference, root.pelvis_rotation);
  Eigen::Map<Eigen::Vector3f>(row + layout.pelvis_offset) = root.pelvis_offset;
  float* translation = row + layout.translations;
  for (const JointRun& r : tracks.moving_translations)
    for (int j = r.first; j < r.first + r.count; ++j, translation += 3)
      Eigen::Map<Eigen::Vector3f>{translation} = clip.translation(f, j);
}

}  // namespace

std::vector<int> root_chain(const MotionSet& set) {
  std::vector<int> chain;
  for (int j = set.pelvis; j >= 0; j = set.skeleton.parents[j]) chain.push_back(j);
  std::reverse(chain.begin(), chain.end());
  return chain;
}

RootSample frame_root(const Clip& clip, const Eigen::Quaternionf& parent_rotation,
                      std::span<const int> chain, const Eigen::Vector3f& facing_in_pelvis,
                      int frame) {
  // The pelvis's world transform as a rotation and a position, down the chain.
  Eigen::Quaternionf rotation = parent_rotation;
  Eigen::Vector3f position = clip.root_parent.translation();
  for (int j : chain) {
    position += rotation * clip.translation(frame, j);
    rotation = rotation * clip.rotation(frame, j);
  }
  rotation.normalize();
  // decompose_root's frame; the pelvis in it from the facing (the frame sits
  // under the pelvis, so the pelvis is straight above it) as a quaternion.
  RootSample out;
  const Eigen::Vector3f facing = rotation * facing_in_pelvis;
  out.frame = frame_under(position, facing);
  // The rotation by -yaw about y from the facing's direction (cos, sin of
  // the yaw) by the half-angle formulas, instead of a sin and a cos.
  const float horizontal = std::sqrt(facing.x() * facing.x() + facing.z() * facing.z());
  out.facing = horizontal > 0 ? Eigen::Vector2f(facing.x() / horizontal, facing.z() / horizontal)
                              : Eigen::Vector2f(0, 1);
  const float cos_yaw = out.facing.y();
  const float cos_half = std::sqrt(std::max(0.0f, 0.5f * (1 + cos_yaw)));
  const float sin_half = std::copysign(std::sqrt(std::max(0.0f, 0.5f * (1 - cos_yaw))), facing.x());
  const Eigen::Quaternionf unyaw(cos_half, 0, -sin_half, 0);
  out.pelvis_rotation = unyaw * rotation;
  out.pelvis_offset = {0, position.y(), 0};
  return out;
}

RootStep root_step(const RootSample& from, const RootSample& to) {
  const CharacterFrame &a = from.frame, &b = to.frame;
  const Eigen::Vector2f d = b.ground_position - a.ground_position;  // world (x, z)
  const float c = from.facing.y(), s = from.facing.x();
  // World (x, z) = x * (cos, -sin) + z * (sin, cos) for frame-local (x, z).
  RootStep out;
  out.offset = {c * d.x() - s * d.y(), s * d.x() + c * d.y()};
  // std::remainder is slow and the change between two samples is mostly small.
  const float yaw = b.yaw - a.yaw;
  out.yaw = std::abs(yaw) <= std::numbers::pi_v<float>
                ? yaw
                : std::remainder(yaw, 2 * std::numbers::pi_v<float>);
  return out;
}

void derive_example_frames(const Module& m, BlendTracks& tracks) {
  // The pelvis reference: the mean of the pelvis rotations (every fourth
  // frame), as for the joints.
  RotationMean pelvis;
  for (const std::vector<RootSample>& track : tracks.roots)
    for (size_t f = 0; f < track.size(); f += 4) pelvis.add(track[f].pelvis_rotation);
  tracks.pelvis_reference = pelvis.result();
  tracks.frames.resize(tracks.roots.size());
  tracks.segment_root.assign(tracks.roots.size(), std::vector<SegmentRoot>(segment_count(m)));
  for (size_t i = 0; i < tracks.roots.size(); ++i) {
    const std::vector<RootSample>& track = tracks.roots[i];
    const Example& e = m.examples[i];
    const float frame_time = static_cast<float>(e.motion.frame_time);
    std::vector<ExampleFrame>& out = tracks.frames[i];
    out.resize(track.size());
    if (track.empty()) continue;
    for (size_t f = 0; f < track.size(); ++f) {
      out[f].ground_position = track[f].frame.ground_position;
      out[f].facing = track[f].facing;
      out[f].yaw =
          f == 0 ? track[0].frame.yaw : out[f - 1].yaw + root_step(track[f - 1], track[f]).yaw;
      fill_row_root(tracks, e.motion, static_cast<int>(f), track[f],
                    &tracks.rows[i][f * tracks.layout.floats]);
    }
    tracks.segment_root[i] = segment_roots(m, e, out);
    // Each contact's frames: those near it (a frame's margin either way, in
    // double, so that no rounding leaves one out), each then tested exactly.
    const double last_frame = static_cast<double>(track.size()) - 1;
    for (const ContactInterval& c : e.contacts) {
      const double half = 0.5 * e.motion.frame_time;
      const int first =
          static_cast<int>(std::clamp((c.start - half) / e.motion.frame_time - 1, 0.0, last_frame));
      const int last =
          static_cast<int>(std::clamp((c.end + half) / e.motion.frame_time + 1, 0.0, last_frame));
      for (int f = first; f <= last; ++f) {
        const float t = static_cast<float>(f) * frame_time;
        out[f].down[static_cast<int>(c.foot)] |=
            t >= c.start - 0.5f * frame_time && t <= c.end + 0.5f * frame_time;
      }
    }
  }
  tracks.fastest_speed = fastest_speed(tracks.segment_root);
}

BlendTracks make_blend_tracks(const MotionSet& set, const Module& m) {
  const DenormalsAsZero scope;
  const int joints = set.skeleton.joint_count();
  BlendTracks out;
  bool fits = !m.examples.empty();
  for (const Example& e : m.examples)
    fits = fits && e.motion.joint_count() == joints && e.motion.frame_count > 0;
  if (!fits) return out;
  const std::vector<int> chain = root_chain(set);
  out.reference = mean_rotations(m, joints);
  fixed_translations(m, joints, out);
  out.layout = blend_row_layout(joints, out.moving_translations);
  out.rows.resize(m.examples.size());
  out.roots.resize(m.examples.size());
  std::vector<Eigen::Vector3f> tangents;
  for (size_t i = 0; i < m.examples.size(); ++i) {
    const Clip& clip = m.examples[i].motion;
    clip_tangents(clip, out.reference, tangents);
    out.rows[i].assign(static_cast<size_t>(clip.frame_count) * out.layout.floats, 0);
    for (int f = 0; f < clip.frame_count; ++f)
      std::copy_n(tangents[static_cast<size_t>(f) * joints].data(), 3 * joints,
                  &out.rows[i][static_cast<size_t>(f) * out.layout.floats]);
    const Eigen::Quaternionf parent_rotation(clip.root_parent.linear());
    out.roots[i].reserve(clip.frame_count);
    for (int f = 0; f < clip.frame_count; ++f)
      out.roots[i].push_back(frame_root(clip, parent_rotation, chain, set.facing_in_pelvis, f));
  }
  derive_example_frames(m, out);
  return out;
}

void prepare_blending(MotionSet& set) {
  for (Module& m : set.modules) m.blend_tracks = make_blend_tracks(set, m);
}

}  // namespace penmime
