#include "penmime/pipeline/studio_animation.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace penmime::studio {
namespace {

constexpr double kPi = std::numbers::pi;

double lerp(double a, double b, double s) {
  return a + (b - a) * s;
}

// Cubic Hermite from (0, v0, slope m0) to (h, v1, m1), at s in [0, 1].
double hermite(double v0, double m0, double v1, double m1, double h, double s) {
  const double s2 = s * s, s3 = s2 * s;
  return (2 * s3 - 3 * s2 + 1) * v0 + (s3 - 2 * s2 + s) * h * m0 + (-2 * s3 + 3 * s2) * v1 +
         (s3 - s2) * h * m1;
}

double hermite_slope(double v0, double m0, double v1, double m1, double h, double s) {
  const double s2 = s * s;
  return ((6 * s2 - 6 * s) * v0 + (3 * s2 - 4 * s + 1) * h * m0 + (-6 * s2 + 6 * s) * v1 +
          (3 * s2 - 2 * s) * h * m1) /
         h;
}

// Catmull-Rom's slope at a key between two others, flattened where the key
// is a peak, a trough or a hold (an animator's "auto clamped" handles): the
// curve never overshoots its keys.
double clamped_tangent(double t0, double v0, double v1, double t2, double v2) {
  if ((v1 - v0) * (v2 - v1) <= 0) return 0;
  return (v2 - v0) / (t2 - t0);
}

double smooth_min(double a, double b, double width) {
  const double h = std::max(width - std::abs(a - b), 0.0) / width;
  return std::min(a, b) - h * h * width / 4;
}

}  // namespace

double smoothstep(double x) {
  x = std::clamp(x, 0.0, 1.0);
  return x * x * (3 - 2 * x);
}

Curve::Curve(std::initializer_list<std::pair<double, double>> keys) {
  for (const auto& [t, v] : keys) key(t, v);
}

Curve& Curve::key(double t, double value) {
  keys_.push_back({t, value, 0, false});
  return *this;
}

Curve& Curve::key(double t, double value, double slope) {
  keys_.push_back({t, value, slope, true});
  return *this;
}

double Curve::tangent(size_t i) const {
  if (keys_[i].given) return keys_[i].slope;
  if (i == 0 || i + 1 == keys_.size()) return 0;
  const Key &a = keys_[i - 1], &b = keys_[i], &c = keys_[i + 1];
  return clamped_tangent(a.t, a.value, b.value, c.t, c.value);
}

double Curve::operator()(double t) const {
  if (keys_.empty()) return 0;
  if (t <= keys_.front().t) return keys_.front().value;
  if (t >= keys_.back().t) return keys_.back().value;
  size_t i = 0;
  while (keys_[i + 1].t < t) ++i;
  const Key &a = keys_[i], &b = keys_[i + 1];
  const double h = b.t - a.t;
  return hermite(a.value, tangent(i), b.value, tangent(i + 1), h, (t - a.t) / h);
}

double Curve::slope(double t) const {
  if (keys_.size() < 2 || t <= keys_.front().t || t >= keys_.back().t) return 0;
  size_t i = 0;
  while (keys_[i + 1].t < t) ++i;
  const Key &a = keys_[i], &b = keys_[i + 1];
  const double h = b.t - a.t;
  return hermite_slope(a.value, tangent(i), b.value, tangent(i + 1), h, (t - a.t) / h);
}

double StepKeys::operator()(double cycle_phase) const {
  // Eight keys around the cycle, the tangents wrapping around.
  std::array<double, 8> t, v;
  for (int k = 0; k < 4; ++k) {
    t[k] = phase[k];
    v[k] = values[k];
    t[k + 4] = phase[k] + 0.5;
    v[k + 4] = mirrored ? -values[k] : values[k];
  }
  const auto time = [&t](int k) { return t[(k + 8) % 8] + std::floor((k + 0.0) / 8.0); };
  const auto value = [&v](int k) { return v[(k + 8) % 8]; };
  const auto tangent = [&](int k) {
    return clamped_tangent(time(k - 1), value(k - 1), value(k), time(k + 1), value(k + 1));
  };
  double p = cycle_phase - std::floor(cycle_phase);
  if (p < t[0]) p += 1;
  int k = 0;
  while (k < 7 && time(k + 1) <= p) ++k;
  const double h = time(k + 1) - time(k);
  return hermite(value(k), tangent(k), value(k + 1), tangent(k + 1), h, (p - time(k)) / h);
}

Eigen::Vector2f Path::position(double t) const {
  const double w = turn_rate * kPi / 180;
  if (std::abs(w) < 1e-9) return {0.0f, static_cast<float>(speed * t)};
  return {static_cast<float>(speed / w * (1 - std::cos(w * t))),
          static_cast<float>(speed / w * std::sin(w * t))};
}

float Path::facing(double t) const {
  return static_cast<float>(turn_rate * t);
}

Eigen::Vector2f Path::at(double t, const Eigen::Vector2f& local) const {
  const double yaw = facing(t) * kPi / 180, c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2f p = position(t);
  return {static_cast<float>(p.x() + local.x() * c + local.y() * s),
          static_cast<float>(p.y() - local.x() * s + local.y() * c)};
}

Eigen::Vector2f Path::local(double t, const Eigen::Vector2f& world) const {
  const double yaw = facing(t) * kPi / 180, c = std::cos(yaw), s = std::sin(yaw);
  const Eigen::Vector2f d = world - position(t);
  return {static_cast<float>(d.x() * c - d.y() * s), static_cast<float>(d.x() * s + d.y() * c)};
}

FootPose FootTrack::operator()(double t) const {
  const auto on_ground = [t](const Plant& p) {
    return rolled_foot(p.spot, p.yaw, static_cast<float>(p.pitch(t)));
  };
  if (t <= plants.front().up) return on_ground(plants.front());
  for (size_t i = 0; i + 1 < plants.size(); ++i) {
    if (t < plants[i + 1].down) return swing(plants[i], plants[i + 1], t);
    if (t <= plants[i + 1].up) return on_ground(plants[i + 1]);
  }
  return on_ground(plants.back());
}

// The swing: the toe leaves the ground going up before it goes forward, and
// the heel comes down from above onto its spot, so neither drags.
FootPose FootTrack::swing(const Plant& from, const Plant& to, double t) const {
  const FootPose a = rolled_foot(from.spot, from.yaw, static_cast<float>(from.pitch(from.up)));
  const FootPose b = rolled_foot(to.spot, to.yaw, static_cast<float>(to.pitch(to.down)));
  const double u = (t - from.up) / (to.down - from.up);
  const double travel = smoothstep((u - 0.08) / 0.84);
  const double rise = std::sin(kPi * std::pow(u, std::log(0.5) / std::log(peak)));
  FootPose foot;
  foot.yaw = static_cast<float>(lerp(a.yaw, b.yaw, travel));
  const float outward =
      (side == Foot::left ? 1.0f : -1.0f) * static_cast<float>(bulge * std::sin(kPi * travel));
  const float yaw = foot.yaw * static_cast<float>(kPi / 180);
  foot.ankle = a.ankle + static_cast<float>(travel) * (b.ankle - a.ankle);
  if (path) {
    const double when = lerp(from.over, to.over, travel);
    const Eigen::Vector2f start = path->local(from.over, {a.ankle.x(), a.ankle.z()});
    const Eigen::Vector2f end = path->local(to.over, {b.ankle.x(), b.ankle.z()});
    const Eigen::Vector2f along =
        path->at(when, start + static_cast<float>(travel) * (end - start));
    foot.ankle.x() = along.x();
    foot.ankle.z() = along.y();
  }
  foot.ankle += outward * Eigen::Vector3f(std::cos(yaw), 0, -std::sin(yaw));
  foot.ankle.y() += static_cast<float>(lift * rise);
  if (carry) {
    const double c = carry(t);
    foot.ankle.y() += static_cast<float>(c);
    foot.airborne = c > 0;
  }
  foot.pitch = static_cast<float>(lerp(a.pitch, b.pitch, smoothstep(u)));
  foot.toe = static_cast<float>(lerp(a.toe, b.toe, smoothstep(u / 0.4)));
  return foot;
}

void keep_feet_in_reach(BodyPose& body) {
  const double reach = 0.997 * kBody.leg();  // the knee never locks straight
  for (Foot side : {Foot::left, Foot::right}) {
    const FootPose& foot = body.feet[static_cast<int>(side)];
    if (foot.airborne) continue;
    const Eigen::Vector3f hip = hip_joint(body, side);
    const double across =
        Eigen::Vector2f(hip.x() - foot.ankle.x(), hip.z() - foot.ankle.z()).norm();
    if (across >= reach) continue;
    const double highest_hip = foot.ankle.y() + std::sqrt(reach * reach - across * across);
    const double limit = highest_hip - (hip.y() - body.pelvis.y());
    body.pelvis.y() = static_cast<float>(smooth_min(body.pelvis.y(), limit, 0.02));
  }
}

}  // namespace penmime::studio
