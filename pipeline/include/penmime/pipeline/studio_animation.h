#pragma once
// The animator's tools for the studio motions: keyed curves, the path the
// figure travels, feet planted at spots and swung between them, and the
// pelvis kept low enough for the legs to reach their feet.

#include <functional>
#include <utility>
#include <vector>

#include "penmime/pipeline/studio_rig.h"

namespace penmime::studio {

inline constexpr double kGravity = 9.81;  // m/s², for every flight
// 30 fps, as games ship animation: the runtime interpolates between frames, and
// half the frames halve the package and its load time.
inline constexpr double kFps = 30.0;

double smoothstep(double x);  // 0 at x <= 0, 1 at x >= 1, flat at both ends

// A curve through keys (time, value), cubic Hermite between them. A key's
// slope is given (a take-off's vertical speed) or Catmull-Rom from its
// neighbours, flat at peaks, troughs and holds so that it never overshoots;
// the first and last keys ease in and out, and the curve holds their values
// beyond them.
class Curve {
 public:
  Curve() = default;
  Curve(std::initializer_list<std::pair<double, double>> keys);
  Curve& key(double t, double value);
  Curve& key(double t, double value, double slope);
  double operator()(double t) const;
  double slope(double t) const;

 private:
  struct Key {
    double t, value, slope;
    bool given;
  };
  double tangent(size_t i) const;
  std::vector<Key> keys_;
};

// Channels keyed at the poses of the right foot's step (contact, down,
// passing, up, as fractions of the whole cycle); the left foot's step repeats
// them half a cycle later, negated when `mirrored` (sway, hip turn, arm
// swing), unchanged otherwise (pelvis height).
struct StepKeys {
  std::array<double, 4> phase;   // in [0, 0.5)
  std::array<double, 4> values;  // at those phases
  bool mirrored = true;
  double operator()(double cycle_phase) const;
};

// Where the figure's character frame goes: a circular arc (or a straight
// line) at constant speed from the origin facing +Z.
struct Path {
  double speed = 0;                          // m/s
  double turn_rate = 0;                      // degrees per second, > 0 turns left
  Eigen::Vector2f position(double t) const;  // world (x, z)
  float facing(double t) const;              // degrees
  // World (x, z) of a point `local` (x to the figure's left, z forward) of the frame at t.
  Eigen::Vector2f at(double t, const Eigen::Vector2f& local) const;
  // The inverse: `world` (x, z) in the frame at t.
  Eigen::Vector2f local(double t, const Eigen::Vector2f& world) const;
};

// A foot on the ground from `down` to `up`, flat over `spot` or rolled by
// `pitch` degrees (heel-strike < 0, toe-off > 0: rolled_foot()).
struct Plant {
  Eigen::Vector2f spot;
  float yaw = 0;
  double down = 0, up = 0;
  Curve pitch;
  double over = 0;  // when the hip passes over the spot, on the track's path
};

// One foot through a motion: its plants in time order, and how it swings
// between them: up by `lift` at the swing's `peak` (fraction of the swing), out
// to the side by `bulge` so that it clears the other leg.
struct FootTrack {
  Foot side = Foot::left;
  std::vector<Plant> plants;
  double lift = 0.1, peak = 0.45, bulge = 0.02;
  // How high the body carries the foot above its path while airborne (a jump's flight).
  std::function<double(double)> carry;
  // Set for a gait: the foot swings along the figure's path (around a curve,
  // not across it onto the other foot's line) rather than straight.
  const Path* path = nullptr;
  FootPose operator()(double t) const;

 private:
  FootPose swing(const Plant& from, const Plant& to, double t) const;
};

// Pelvis height such that both legs reach their (grounded) feet with the knee
// bent at least a little: the animator's "the leg can't stretch that far".
// A smooth minimum, so the pelvis dips without a kink.
void keep_feet_in_reach(BodyPose& body);

}  // namespace penmime::studio
