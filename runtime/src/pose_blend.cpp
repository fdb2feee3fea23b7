#include "penmime/pose_blend.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace penmime {
namespace {

// (1 - u) a + u b with b on a's hemisphere.
Eigen::Quaternionf lerp_aligned(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b, float u) {
  const float s = a.coeffs().dot(b.coeffs()) < 0 ? -u : u;
  return Eigen::Quaternionf(Eigen::Vector4f((1 - u) * a.coeffs() + s * b.coeffs()));
}

// exp_map's Taylor series is exact to float precision below 0.25 rad (squared here).
constexpr float kSeriesLimit2 = 0.0625f;

// Eigen's packet types carry attributes that template arguments drop; harmless here.
#pragma GCC diagnostic ignored "-Wignored-attributes"

// Four lanes of floats in one SIMD register, with Eigen's packet primitives
// (its Array4f select() runs lane by lane, with branches); plain float where
// Eigen has no four-lane packet.
namespace simd = Eigen::internal;
using Packet = simd::find_best_packet<float, 4>::type;

// Four quaternions, one per lane.
template <typename P>
struct Quaternion4 {
  P x, y, z, w;
};

// Joints first .. first + 3 of `q`, transposed into lanes; past the last
// joint the last one repeats (its lanes are never written back).
template <typename P>
EIGEN_ALWAYS_INLINE Quaternion4<P> load4(const Eigen::Quaternionf* q, int first, int joints) {
  simd::PacketBlock<P, 4> block;
  for (int k = 0; k < 4; ++k)
    block.packet[k] = simd::ploadu<P>(q[std::min(first + k, joints - 1)].coeffs().data());
  simd::ptranspose(block);
  return {block.packet[0], block.packet[1], block.packet[2], block.packet[3]};
}

template <typename P>
EIGEN_ALWAYS_INLINE P madd4(P a, P b, P c, P d, P e, P f, P g, P h) {
  using simd::padd, simd::pmul;
  return padd(padd(pmul(a, b), pmul(c, d)), padd(pmul(e, f), pmul(g, h)));
}

// lerp_aligned on four lanes.
template <typename P>
EIGEN_ALWAYS_INLINE Quaternion4<P> lerp_aligned4(const Quaternion4<P>& a, const Quaternion4<P>& b,
                                                 float u) {
  using simd::padd, simd::pmul;
  const P dot = madd4(a.x, b.x, a.y, b.y, a.z, b.z, a.w, b.w);
  const P pu = simd::pset1<P>(u), v = simd::pset1<P>(1 - u);
  const P s = simd::pselect(simd::pcmp_lt(dot, simd::pset1<P>(0)), simd::pnegate(pu), pu);
  return {padd(pmul(v, a.x), pmul(s, b.x)), padd(pmul(v, a.y), pmul(s, b.y)),
          padd(pmul(v, a.z), pmul(s, b.z)), padd(pmul(v, a.w), pmul(s, b.w))};
}

// atan_over_x (character_frame.h) on four lanes, x² = `ratio`.
template <typename P>
EIGEN_ALWAYS_INLINE P atan_over_x4(P ratio) {
  using simd::padd, simd::pmul, simd::psub, simd::pset1;
  const P r2 = pmul(ratio, ratio);
  return padd(psub(pset1<P>(0.9998660f), pmul(pset1<P>(0.3302995f), ratio)),
              pmul(r2, padd(psub(pset1<P>(0.1801410f), pmul(pset1<P>(0.0851330f), ratio)),
                            pmul(r2, pset1<P>(0.0208351f)))));
}

// RotationBlend::add on four lanes. A blend's examples lie within 90° of its
// reference (the last blend) nearly always: then one reciprocal serves, as
// atan(s/w)/s = atan_over_x(s²/w²) * w/w². Otherwise log_map's two branches
// are computed for all lanes and the right one picked per lane.
template <typename P>
EIGEN_ALWAYS_INLINE void add4(RotationBlend4& b, const Quaternion4<P>& q, P weight) {
  using simd::padd, simd::pmul, simd::psub, simd::pdiv, simd::pset1, simd::pselect;
  const P rx = simd::ploadu<P>(b.x.data()), ry = simd::ploadu<P>(b.y.data()),
          rz = simd::ploadu<P>(b.z.data()), rw = simd::ploadu<P>(b.w.data());
  // conj(reference) * q.
  const P w = madd4(rw, q.w, rx, q.x, ry, q.y, rz, q.z);
  const P x = padd(psub(pmul(rw, q.x), pmul(rx, q.w)), psub(pmul(rz, q.y), pmul(ry, q.z)));
  const P y = padd(psub(pmul(rw, q.y), pmul(ry, q.w)), psub(pmul(rx, q.z), pmul(rz, q.x)));
  const P z = padd(psub(pmul(rw, q.z), pmul(rz, q.w)), psub(pmul(ry, q.x), pmul(rx, q.y)));
  const P s2 = padd(pmul(x, x), padd(pmul(y, y), pmul(z, z))), w2 = pmul(w, w);
  P factor;
  if (!simd::predux_any(simd::pcmp_lt(w2, s2))) {
    const P inverse_w2 = pdiv(pset1<P>(1), w2);
    factor = pmul(pmul(weight, atan_over_x4(pmul(s2, inverse_w2))), pmul(w, inverse_w2));
  } else {
    // Beyond 45°: sign(w) (pi/2 - |w|/s atan_over_x(w²/s²)) / s. One division serves both ratios.
    const P atan_x = atan_over_x4(pdiv(simd::pmin(s2, w2), simd::pmax(s2, w2)));
    const P inverse_s = pdiv(pset1<P>(1), simd::psqrt(s2));
    const P large =
        pmul(psub(pset1<P>(1.5707963f), pmul(pmul(simd::pabs(w), inverse_s), atan_x)), inverse_s);
    const P signed_large = pselect(simd::pcmp_lt(w, pset1<P>(0)), simd::pnegate(large), large);
    factor = pmul(weight, pselect(simd::pcmp_le(s2, w2), pdiv(atan_x, w), signed_large));
  }
  simd::pstoreu(b.tx.data(), padd(simd::ploadu<P>(b.tx.data()), pmul(factor, x)));
  simd::pstoreu(b.ty.data(), padd(simd::ploadu<P>(b.ty.data()), pmul(factor, y)));
  simd::pstoreu(b.tz.data(), padd(simd::ploadu<P>(b.tz.data()), pmul(factor, z)));
}

// RotationBlend::restart on four lanes when every correction is below
// 0.25 rad (exp_map's Taylor branch; between frames it nearly always is);
// false, and nothing changed, otherwise.
template <typename P>
EIGEN_ALWAYS_INLINE bool finish4(RotationBlend4& b) {
  using simd::padd, simd::pmul, simd::psub, simd::pset1;
  if constexpr (simd::unpacket_traits<P>::size != 4) {
    return false;
  } else {
    const P tx = simd::ploadu<P>(b.tx.data()), ty = simd::ploadu<P>(b.ty.data()),
            tz = simd::ploadu<P>(b.tz.data());
    const P a2 = padd(pmul(tx, tx), padd(pmul(ty, ty), pmul(tz, tz)));
    if (simd::predux_any(simd::pcmp_le(pset1<P>(kSeriesLimit2), a2))) return false;
    const P one = pset1<P>(1);
    // exp_map's series: e = (c, sinc * t).
    const P c = psub(
        one, pmul(a2, psub(pset1<P>(0.5f),
                           pmul(a2, psub(pset1<P>(1.0f / 24), pmul(a2, pset1<P>(1.0f / 720)))))));
    const P sinc = psub(
        one, pmul(a2, psub(pset1<P>(1.0f / 6),
                           pmul(a2, psub(pset1<P>(1.0f / 120), pmul(a2, pset1<P>(1.0f / 5040)))))));
    const P ex = pmul(sinc, tx), ey = pmul(sinc, ty), ez = pmul(sinc, tz);
    const P rx = simd::ploadu<P>(b.x.data()), ry = simd::ploadu<P>(b.y.data()),
            rz = simd::ploadu<P>(b.z.data()), rw = simd::ploadu<P>(b.w.data());
    // reference * e, normalised.
    const P w = psub(pmul(rw, c), padd(pmul(rx, ex), padd(pmul(ry, ey), pmul(rz, ez))));
    const P x = padd(padd(pmul(rw, ex), pmul(rx, c)), psub(pmul(ry, ez), pmul(rz, ey)));
    const P y = padd(padd(pmul(rw, ey), pmul(ry, c)), psub(pmul(rz, ex), pmul(rx, ez)));
    const P z = padd(padd(pmul(rw, ez), pmul(rz, c)), psub(pmul(rx, ey), pmul(ry, ex)));
    const P inverse_norm = simd::pdiv(one, simd::psqrt(madd4(w, w, x, x, y, y, z, z)));
    simd::pstoreu(b.x.data(), pmul(x, inverse_norm));
    simd::pstoreu(b.y.data(), pmul(y, inverse_norm));
    simd::pstoreu(b.z.data(), pmul(z, inverse_norm));
    simd::pstoreu(b.w.data(), pmul(w, inverse_norm));
    return true;
  }
}

// Adds the rotations lerped from frames a and b, u of the way.
template <typename P>
void add_rotations(BlendBuffer& buffer, const Eigen::Quaternionf* qa, const Eigen::Quaternionf* qb,
                   float u, float weight) {
  const int joints = buffer.joints;
  if constexpr (simd::unpacket_traits<P>::size == 4) {
    const P w = simd::pset1<P>(weight);
    for (size_t g = 0; g < buffer.rotations.size(); ++g) {
      const int first = static_cast<int>(4 * g);
      add4(buffer.rotations[g],
           lerp_aligned4(load4<P>(qa, first, joints), load4<P>(qb, first, joints), u), w);
    }
  } else {
    for (int j = 0; j < joints; ++j) {
      RotationBlend4& g = buffer.rotations[j / 4];
      const int k = j % 4;
      RotationBlend blend{Eigen::Quaternionf(g.w[k], g.x[k], g.y[k], g.z[k]),
                          Eigen::Vector3f(g.tx[k], g.ty[k], g.tz[k])};
      blend.add(lerp_aligned(qa[j], qb[j], u), weight);
      g.tx[k] = blend.tangent.x();
      g.ty[k] = blend.tangent.y();
      g.tz[k] = blend.tangent.z();
    }
  }
}

// translations += wa * a + wb * b over every joint: one contiguous run of floats.
void add_translations(BlendBuffer& buffer, const Eigen::Vector3f* a, const Eigen::Vector3f* b,
                      float wa, float wb) {
  static_assert(sizeof(Eigen::Vector3f) == 3 * sizeof(float));
  float* out = buffer.translations.data()->data();
  const float *pa = a->data(), *pb = b->data();
  for (int i = 0; i < 3 * buffer.joints; ++i) out[i] += wa * pa[i] + wb * pb[i];
}

}  // namespace

FrameSample locate_frame(const Clip& clip, float t) {
  if (clip.frame_count <= 1) return {0, 0};
  const float position =
      std::clamp(t / static_cast<float>(clip.frame_time), 0.0f, float(clip.frame_count - 1));
  const int frame = std::min(static_cast<int>(position), clip.frame_count - 2);
  return {frame, position - frame};
}

RootSample sample_root(const Clip& clip, const Eigen::Quaternionf& parent_rotation,
                       std::span<const int> chain, const Eigen::Vector3f& facing_in_pelvis,
                       float t) {
  const FrameSample s = locate_frame(clip, t);
  const int next = std::min(s.frame + 1, clip.frame_count - 1);
  // The pelvis's world transform as a rotation and a position, down the chain.
  Eigen::Quaternionf rotation = parent_rotation;
  Eigen::Vector3f position = clip.root_parent.translation();
  for (int j : chain) {
    position +=
        rotation * ((1 - s.u) * clip.translation(s.frame, j) + s.u * clip.translation(next, j));
    rotation = rotation * lerp_aligned(clip.rotation(s.frame, j), clip.rotation(next, j), s.u);
  }
  rotation.normalize();
  // decompose_root, written for this case: the frame sits under the pelvis,
  // so the pelvis is straight above it.
  RootSample out;
  out.frame.ground_position = {position.x(), position.z()};
  const Eigen::Vector3f facing = rotation * facing_in_pelvis;
  out.frame.yaw = yaw_of(facing);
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
  // A blend's correction about its reference is mostly small: Taylor series
  // of cos and sin(a)/a, exact to float precision (error < 1e-9) below a = 0.25.
  if (a2 < kSeriesLimit2) {
    const float c = 1 - a2 * (0.5f - a2 * (1.0f / 24 - a2 * (1.0f / 720)));
    const float sinc = 1 - a2 * (1.0f / 6 - a2 * (1.0f / 120 - a2 * (1.0f / 5040)));
    return {c, sinc * v.x(), sinc * v.y(), sinc * v.z()};
  }
  const float angle = std::sqrt(a2);
  const Eigen::Vector3f axis = std::sin(angle) / angle * v;
  return {std::cos(angle), axis.x(), axis.y(), axis.z()};
}

void BlendBuffer::resize(int count) {
  joints = count;
  const Eigen::Array4f zero = Eigen::Array4f::Zero(), one = Eigen::Array4f::Ones();
  rotations.assign((count + 3) / 4, RotationBlend4{zero, zero, zero, one, zero, zero, zero});
  translations.assign(count, Eigen::Vector3f::Zero());
}

void add_to_blend(const Clip& clip, float t, float weight, BlendBuffer& buffer) {
  const FrameSample s = locate_frame(clip, t);
  const int joints = clip.joint_count();
  const size_t a = static_cast<size_t>(s.frame) * joints;
  const size_t b = static_cast<size_t>(std::min(s.frame + 1, clip.frame_count - 1)) * joints;
  add_rotations<Packet>(buffer, &clip.rotations[a], &clip.rotations[b], s.u, weight);
  add_translations(buffer, &clip.translations[a], &clip.translations[b], weight * (1 - s.u),
                   weight * s.u);
}

void add_to_blend(const Pose& pose, float weight, BlendBuffer& buffer) {
  // Both frames the same pose: lerp_aligned of a quaternion with itself is itself.
  add_rotations<Packet>(buffer, pose.rotations.data(), pose.rotations.data(), 0, weight);
  add_translations(buffer, pose.translations.data(), pose.translations.data(), weight, 0);
}

void finish_blend(BlendBuffer& buffer, Pose& out) {
  for (size_t g = 0; g < buffer.rotations.size(); ++g) {
    RotationBlend4& b = buffer.rotations[g];
    const int first = static_cast<int>(4 * g), lanes = std::min(4, buffer.joints - first);
    if (!finish4<Packet>(b)) {
      for (int k = 0; k < 4; ++k) {  // padding lanes too, so they settle like the rest
        RotationBlend blend{Eigen::Quaternionf(b.w[k], b.x[k], b.y[k], b.z[k]),
                            Eigen::Vector3f(b.tx[k], b.ty[k], b.tz[k])};
        blend.restart();
        const Eigen::Quaternionf& r = blend.reference;
        b.x[k] = r.x();
        b.y[k] = r.y();
        b.z[k] = r.z();
        b.w[k] = r.w();
      }
    }
    b.tx = b.ty = b.tz = Eigen::Array4f::Zero();
    for (int k = 0; k < lanes; ++k) out.rotations[first + k] = {b.w[k], b.x[k], b.y[k], b.z[k]};
  }
  std::copy(buffer.translations.begin(), buffer.translations.end(), out.translations.begin());
  std::fill(buffer.translations.begin(), buffer.translations.end(), Eigen::Vector3f::Zero());
}

Eigen::Quaternionf blend_rotations(std::span<const Eigen::Quaternionf> q, const float* weights,
                                   const Eigen::Quaternionf& reference) {
  RotationBlend blend{reference};
  for (size_t i = 0; i < q.size(); ++i) blend.add(q[i], weights[i]);
  return blend.result();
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
