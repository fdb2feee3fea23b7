#include "penmime/pose_blend.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <numeric>
#if defined(__SSE__) || defined(_M_X64)
#include <xmmintrin.h>
#endif

#include "cpu_clones.h"
#include "penmime/root_correction.h"

namespace penmime {
namespace {

// exp_map's series (cos and sin(a)/a to a^12) is exact to float precision
// (error < 1e-8) for half-angles up to pi/2, which covers nearly every blend.
constexpr float kSeriesLimit2 = 2.4674011f;  // (pi/2)^2

// out_i += wa * a_i + wb * b_i for n floats, n a multiple of 16 (a blend
// row's length), out apart from a and b: no tail, no overlap test.
EIGEN_ALWAYS_INLINE void add_weighted(float* __restrict out, const float* __restrict a,
                                      const float* __restrict b, float wa, float wb, size_t n) {
  n = n / 16 * 16;  // tells the compiler so: it drops the scalar tail
  for (size_t i = 0; i < n; ++i) out[i] += wa * a[i] + wb * b[i];
}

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

// Eigen's packet types carry attributes that template arguments drop; harmless here.
#pragma GCC diagnostic ignored "-Wignored-attributes"

// Four lanes of floats in one SIMD register, with Eigen's packet primitives
// (its Array4f select() runs lane by lane, with branches).
namespace simd = Eigen::internal;
using Packet = simd::find_best_packet<float, 4>::type;

// atan_over_x (character_frame.h) on four lanes, x² = `ratio`.
template <typename P>
EIGEN_ALWAYS_INLINE P atan_over_x4(P ratio) {
  using simd::padd, simd::pmul, simd::psub, simd::pset1;
  ratio = simd::pmax(ratio, pset1<P>(1e-12f));
  const P r2 = pmul(ratio, ratio);
  return padd(psub(pset1<P>(0.9998660f), pmul(pset1<P>(0.3302995f), ratio)),
              pmul(r2, padd(psub(pset1<P>(0.1801410f), pmul(pset1<P>(0.0851330f), ratio)),
                            pmul(r2, pset1<P>(0.0208351f)))));
}

// k[0] - a2 (k[1] - a2 (... - a2 k[6])): a series in a², by Horner.
template <typename P>
EIGEN_ALWAYS_INLINE P series(P a2, const float (&k)[7]) {
  P x = simd::pset1<P>(k[6]);
  for (int i = 5; i >= 0; --i) x = simd::psub(simd::pset1<P>(k[i]), simd::pmul(a2, x));
  return x;
}

// cos(a) and sin(a)/a from a² (a float or four lanes): their Taylor series
// to a^12, float-exact for a up to pi/2 (kSeriesLimit2). Below a² = 1e-12
// both are 1 in float; a² is raised to that, as its powers would be denormals.
template <typename P>
EIGEN_ALWAYS_INLINE void cos_sinc(P a2, P& c, P& sinc) {
  static constexpr float kCos[7] = {
      1, 1.0f / 2, 1.0f / 24, 1.0f / 720, 1.0f / 40320, 1.0f / 3628800, 1.0f / 479001600};
  static constexpr float kSinc[7] = {
      1, 1.0f / 6, 1.0f / 120, 1.0f / 5040, 1.0f / 362880, 1.0f / 39916800, 1.0f / 6227020800};
  a2 = simd::pmax(a2, simd::pset1<P>(1e-12f));
  c = series(a2, kCos);
  sinc = series(a2, kSinc);
}

// finish_blend's reference * exp(tangent), normalised, for joints 0..3 of
// the spans; false, and nothing written, when a half-angle is beyond the series.
template <typename P>
EIGEN_ALWAYS_INLINE bool finish4(const float* t, const Eigen::Quaternionf* reference,
                                 Eigen::Quaternionf* out) {
  using simd::padd, simd::pmul, simd::psub, simd::pset1;
  const P tx = simd::pgather<float, P>(t, 3), ty = simd::pgather<float, P>(t + 1, 3),
          tz = simd::pgather<float, P>(t + 2, 3);
  const P a2 = padd(pmul(tx, tx), padd(pmul(ty, ty), pmul(tz, tz)));
  if (simd::predux_any(simd::pcmp_le(pset1<P>(kSeriesLimit2), a2))) return false;
  P c, sinc;
  cos_sinc(a2, c, sinc);
  const P ex = pmul(sinc, tx), ey = pmul(sinc, ty), ez = pmul(sinc, tz);
  simd::PacketBlock<P, 4> r;
  for (int k = 0; k < 4; ++k) r.packet[k] = simd::ploadu<P>(reference[k].coeffs().data());
  simd::ptranspose(r);
  const P rx = r.packet[0], ry = r.packet[1], rz = r.packet[2], rw = r.packet[3];
  // reference * (c, e).
  const P w = psub(pmul(rw, c), padd(pmul(rx, ex), padd(pmul(ry, ey), pmul(rz, ez))));
  const P x = padd(padd(pmul(rw, ex), pmul(rx, c)), psub(pmul(ry, ez), pmul(rz, ey)));
  const P y = padd(padd(pmul(rw, ey), pmul(ry, c)), psub(pmul(rz, ex), pmul(rx, ez)));
  const P z = padd(padd(pmul(rw, ez), pmul(rz, c)), psub(pmul(rx, ey), pmul(ry, ex)));
  const P inverse_norm = simd::pdiv(
      pset1<P>(1), simd::psqrt(padd(padd(pmul(w, w), pmul(x, x)), padd(pmul(y, y), pmul(z, z)))));
  simd::PacketBlock<P, 4> q;
  q.packet[0] = pmul(x, inverse_norm);
  q.packet[1] = pmul(y, inverse_norm);
  q.packet[2] = pmul(z, inverse_norm);
  q.packet[3] = pmul(w, inverse_norm);
  simd::ptranspose(q);
  for (int k = 0; k < 4; ++k) simd::pstoreu(out[k].coeffs().data(), q.packet[k]);
  return true;
}

// tangent_at on four lanes: q (x, y, z, w per lane) about r, likewise.
template <typename P>
EIGEN_ALWAYS_INLINE simd::PacketBlock<P, 4> tangents4(const simd::PacketBlock<P, 4>& r,
                                                      const simd::PacketBlock<P, 4>& q) {
  using simd::padd, simd::pmul, simd::psub, simd::pdiv, simd::pset1, simd::pselect;
  const P rx = r.packet[0], ry = r.packet[1], rz = r.packet[2], rw = r.packet[3];
  const P qx = q.packet[0], qy = q.packet[1], qz = q.packet[2], qw = q.packet[3];
  // conj(r) * q.
  const P w = padd(padd(pmul(rw, qw), pmul(rx, qx)), padd(pmul(ry, qy), pmul(rz, qz)));
  const P x = padd(psub(pmul(rw, qx), pmul(rx, qw)), psub(pmul(rz, qy), pmul(ry, qz)));
  const P y = padd(psub(pmul(rw, qy), pmul(ry, qw)), psub(pmul(rx, qz), pmul(rz, qx)));
  const P z = padd(psub(pmul(rw, qz), pmul(rz, qw)), psub(pmul(ry, qx), pmul(rx, qy)));
  const P s2 = padd(pmul(x, x), padd(pmul(y, y), pmul(z, z))), w2 = pmul(w, w);
  P factor;
  if (!simd::predux_any(simd::pcmp_lt(w2, s2))) {
    // Every lane within 90° of its reference, as nearly always:
    // atan(s/w)/s = atan_over_x(s²/w²) * w/w², one reciprocal.
    const P inverse_w2 = pdiv(pset1<P>(1), w2);
    factor = pmul(atan_over_x4(pmul(s2, inverse_w2)), pmul(w, inverse_w2));
  } else {
    // log_map's two branches, picked per lane; one division serves both
    // ratios: sign(w) (pi/2 - |w|/s atan_over_x(w²/s²)) / s beyond 90°.
    const P atan_x = atan_over_x4(pdiv(simd::pmin(s2, w2), simd::pmax(s2, w2)));
    const P inverse_s = pdiv(pset1<P>(1), simd::psqrt(s2));
    const P large =
        pmul(psub(pset1<P>(1.5707963f), pmul(pmul(simd::pabs(w), inverse_s), atan_x)), inverse_s);
    const P signed_large = pselect(simd::pcmp_lt(w, pset1<P>(0)), simd::pnegate(large), large);
    factor = pselect(simd::pcmp_le(s2, w2), pdiv(atan_x, w), signed_large);
  }
  simd::PacketBlock<P, 4> out;
  out.packet[0] = pmul(factor, x);
  out.packet[1] = pmul(factor, y);
  out.packet[2] = pmul(factor, z);
  out.packet[3] = pset1<P>(0);
  return out;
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
  if constexpr (simd::unpacket_traits<Packet>::size == 4) {
    const int period = joints / std::gcd(joints, 4);
    std::vector<simd::PacketBlock<Packet, 4>> references(period);
    for (int b = 0; b < period; ++b) {
      for (int lane = 0; lane < 4; ++lane)
        references[b].packet[lane] =
            simd::ploadu<Packet>(reference[(4 * b + lane) % joints].coeffs().data());
      simd::ptranspose(references[b]);
    }
    // Each lane's result is stored as four floats, the fourth overwritten by
    // the next lane: the last block stays for the scalar loop.
    for (int b = 0; k + 4 < n; k += 4, b = b + 1 == period ? 0 : b + 1) {
      simd::PacketBlock<Packet, 4> q;
      for (int lane = 0; lane < 4; ++lane)
        q.packet[lane] = simd::ploadu<Packet>(clip.rotations[k + lane].coeffs().data());
      simd::ptranspose(q);
      simd::PacketBlock<Packet, 4> t = tangents4(references[b], q);
      simd::ptranspose(t);
      for (int lane = 0; lane < 4; ++lane) simd::pstoreu(out[k + lane].data(), t.packet[lane]);
    }
  }
  for (; k < n; ++k) out[k] = tangent_at(reference[k % joints], clip.rotations[k]);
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

namespace {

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

void derive_example_frames(const Module& m, BlendTracks& tracks) {
  // The pelvis reference: the mean of the pelvis rotations (every fourth
  // frame), as for the joints.
  RotationMean pelvis;
  for (const std::vector<RootSample>& track : tracks.roots)
    for (size_t f = 0; f < track.size(); f += 4) pelvis.add(track[f].pelvis_rotation);
  tracks.pelvis_reference = pelvis.result();
  tracks.frames.resize(tracks.roots.size());
  tracks.mean_root.resize(tracks.roots.size());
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
    tracks.mean_root[i] = mean_root_motion(out, e.motion.duration());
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

void BlendBuffer::resize(const MotionSet& set) {
  int floats = 0;
  for (const Module& m : set.modules) floats = std::max(floats, m.blend_tracks.layout.floats);
  sums.assign(floats, 0);
  translations.assign(set.skeleton.joint_count(), Eigen::Vector3f::Zero());
}

namespace {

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
  const auto finish_block = [&](int j, const Eigen::Quaternionf* reference,
                                Eigen::Quaternionf* result) {
    if constexpr (simd::unpacket_traits<Packet>::size == 4)
      if (finish4<Packet>(sums + 3 * j, reference, result)) return;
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
