#pragma once
// The blend's packet maths: rotations four at a time, one SIMD register per
// quaternion component, on Eigen's packet primitives (its Array4f select()
// runs lane by lane, with branches). The one place the runtime uses
// Eigen::internal.

#include <Eigen/Geometry>

namespace penmime::quat_simd {

namespace simd = Eigen::internal;
using Packet = simd::find_best_packet<float, 4>::type;

// Whether Packet holds four floats (SSE, NEON): else the callers' scalar loops do all.
inline constexpr bool kFourLanes = simd::unpacket_traits<Packet>::size == 4;

// cos_sinc's series (cos and sin(a)/a to a^12) is exact to float precision
// (error < 1e-8) for half-angles up to pi/2, which covers nearly every blend.
constexpr float kSeriesLimit2 = 2.4674011f;  // (pi/2)^2

// Four quaternions, transposed: x, y, z and w of lane k in packet 0..3.
struct Quaternions4 {
  simd::PacketBlock<Packet, 4> lanes;
};

// a, b, c and d, transposed.
EIGEN_ALWAYS_INLINE Quaternions4 transpose4(const Eigen::Quaternionf& a,
                                            const Eigen::Quaternionf& b,
                                            const Eigen::Quaternionf& c,
                                            const Eigen::Quaternionf& d) {
  Quaternions4 out;
  out.lanes.packet[0] = simd::ploadu<Packet>(a.coeffs().data());
  out.lanes.packet[1] = simd::ploadu<Packet>(b.coeffs().data());
  out.lanes.packet[2] = simd::ploadu<Packet>(c.coeffs().data());
  out.lanes.packet[3] = simd::ploadu<Packet>(d.coeffs().data());
  simd::ptranspose(out.lanes);
  return out;
}

// atan_over_x (character_frame.h) on four lanes, x² = `ratio`.
EIGEN_ALWAYS_INLINE Packet atan_over_x4(Packet ratio) {
  using simd::padd, simd::pmul, simd::psub, simd::pset1;
  ratio = simd::pmax(ratio, pset1<Packet>(1e-12f));
  const Packet r2 = pmul(ratio, ratio);
  return padd(psub(pset1<Packet>(0.9998660f), pmul(pset1<Packet>(0.3302995f), ratio)),
              pmul(r2, padd(psub(pset1<Packet>(0.1801410f), pmul(pset1<Packet>(0.0851330f), ratio)),
                            pmul(r2, pset1<Packet>(0.0208351f)))));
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

// reference_k * exp(tangent_k), normalised, for k = 0..3: the tangents as
// twelve floats from t, the references and the results four quaternions
// each; false, and nothing written, when a half-angle is beyond the series.
EIGEN_ALWAYS_INLINE bool exp_about4(const float* t, const Eigen::Quaternionf* reference,
                                    Eigen::Quaternionf* out) {
  using simd::padd, simd::pmul, simd::psub, simd::pset1;
  const Packet tx = simd::pgather<float, Packet>(t, 3), ty = simd::pgather<float, Packet>(t + 1, 3),
               tz = simd::pgather<float, Packet>(t + 2, 3);
  const Packet a2 = padd(pmul(tx, tx), padd(pmul(ty, ty), pmul(tz, tz)));
  if (simd::predux_any(simd::pcmp_le(pset1<Packet>(kSeriesLimit2), a2))) return false;
  Packet c, sinc;
  cos_sinc(a2, c, sinc);
  const Packet ex = pmul(sinc, tx), ey = pmul(sinc, ty), ez = pmul(sinc, tz);
  const Quaternions4 r = transpose4(reference[0], reference[1], reference[2], reference[3]);
  const Packet rx = r.lanes.packet[0], ry = r.lanes.packet[1], rz = r.lanes.packet[2],
               rw = r.lanes.packet[3];
  // reference * (c, e).
  const Packet w = psub(pmul(rw, c), padd(pmul(rx, ex), padd(pmul(ry, ey), pmul(rz, ez))));
  const Packet x = padd(padd(pmul(rw, ex), pmul(rx, c)), psub(pmul(ry, ez), pmul(rz, ey)));
  const Packet y = padd(padd(pmul(rw, ey), pmul(ry, c)), psub(pmul(rz, ex), pmul(rx, ez)));
  const Packet z = padd(padd(pmul(rw, ez), pmul(rz, c)), psub(pmul(rx, ey), pmul(ry, ex)));
  const Packet inverse_norm =
      simd::pdiv(pset1<Packet>(1),
                 simd::psqrt(padd(padd(pmul(w, w), pmul(x, x)), padd(pmul(y, y), pmul(z, z)))));
  simd::PacketBlock<Packet, 4> q;
  q.packet[0] = pmul(x, inverse_norm);
  q.packet[1] = pmul(y, inverse_norm);
  q.packet[2] = pmul(z, inverse_norm);
  q.packet[3] = pmul(w, inverse_norm);
  simd::ptranspose(q);
  for (int k = 0; k < 4; ++k) simd::pstoreu(out[k].coeffs().data(), q.packet[k]);
  return true;
}

// tangent_at (pose_blend.h) of each lane of q about the same lane of r,
// stored as out[0..3], each as four floats: the fourth lands on out[k + 1]
// (out[4] must exist, and is overwritten by its first float).
EIGEN_ALWAYS_INLINE void store_tangents4(const Quaternions4& r, const Quaternions4& q,
                                         Eigen::Vector3f* out) {
  using simd::padd, simd::pmul, simd::psub, simd::pdiv, simd::pset1, simd::pselect;
  const Packet rx = r.lanes.packet[0], ry = r.lanes.packet[1], rz = r.lanes.packet[2],
               rw = r.lanes.packet[3];
  const Packet qx = q.lanes.packet[0], qy = q.lanes.packet[1], qz = q.lanes.packet[2],
               qw = q.lanes.packet[3];
  // conj(r) * q.
  const Packet w = padd(padd(pmul(rw, qw), pmul(rx, qx)), padd(pmul(ry, qy), pmul(rz, qz)));
  const Packet x = padd(psub(pmul(rw, qx), pmul(rx, qw)), psub(pmul(rz, qy), pmul(ry, qz)));
  const Packet y = padd(psub(pmul(rw, qy), pmul(ry, qw)), psub(pmul(rx, qz), pmul(rz, qx)));
  const Packet z = padd(psub(pmul(rw, qz), pmul(rz, qw)), psub(pmul(ry, qx), pmul(rx, qy)));
  const Packet s2 = padd(pmul(x, x), padd(pmul(y, y), pmul(z, z))), w2 = pmul(w, w);
  Packet factor;
  if (!simd::predux_any(simd::pcmp_lt(w2, s2))) {
    // Every lane within 90° of its reference, as nearly always:
    // atan(s/w)/s = atan_over_x(s²/w²) * w/w², one reciprocal.
    const Packet inverse_w2 = pdiv(pset1<Packet>(1), w2);
    factor = pmul(atan_over_x4(pmul(s2, inverse_w2)), pmul(w, inverse_w2));
  } else {
    // log_map's two branches, picked per lane; one division serves both
    // ratios: sign(w) (pi/2 - |w|/s atan_over_x(w²/s²)) / s beyond 90°.
    const Packet atan_x = atan_over_x4(pdiv(simd::pmin(s2, w2), simd::pmax(s2, w2)));
    const Packet inverse_s = pdiv(pset1<Packet>(1), simd::psqrt(s2));
    const Packet large = pmul(
        psub(pset1<Packet>(1.5707963f), pmul(pmul(simd::pabs(w), inverse_s), atan_x)), inverse_s);
    const Packet signed_large =
        pselect(simd::pcmp_lt(w, pset1<Packet>(0)), simd::pnegate(large), large);
    factor = pselect(simd::pcmp_le(s2, w2), pdiv(atan_x, w), signed_large);
  }
  simd::PacketBlock<Packet, 4> t;
  t.packet[0] = pmul(factor, x);
  t.packet[1] = pmul(factor, y);
  t.packet[2] = pmul(factor, z);
  t.packet[3] = pset1<Packet>(0);
  simd::ptranspose(t);
  for (int k = 0; k < 4; ++k) simd::pstoreu(out[k].data(), t.packet[k]);
}

}  // namespace penmime::quat_simd
