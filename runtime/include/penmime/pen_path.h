#pragma once
// The trail a stroke leaves on the floor in absolute mode (DESIGN §7): the
// floor points under the pen while its tip is down, kSpacing apart, each with
// its arc length from the stroke's start and the time the pen passed it. A
// fixed ring: extending it allocates nothing; past kCapacity points the
// oldest go (the figure has long passed them).

#include <Eigen/Core>
#include <array>

namespace penmime {

class PenPath {
 public:
  static constexpr int kCapacity = 1024;
  static constexpr float kSpacing = 0.02f;  // m: finer than a figure can follow

  // A new trail, starting at `p` (world x, z) at time t (seconds).
  void start(const Eigen::Vector2f& p, double t);
  // The pen at `p` at time t: a new point once it is kSpacing from the last.
  void extend(const Eigen::Vector2f& p, double t);

  bool empty() const { return count_ == 0; }
  // Arc lengths of the oldest point kept and of the newest (m).
  float begin() const { return point(0).s; }
  float length() const { return point(count_ - 1).s; }
  Eigen::Vector2f end_point() const { return point(count_ - 1).p; }
  double end_time() const { return point(count_ - 1).t; }  // when the newest point was drawn
  // The point at arc length s, clamped to the trail.
  Eigen::Vector2f at(float s) const;
  // The arc length, within [from, to], of the trail's point nearest to q.
  float nearest(const Eigen::Vector2f& q, float from, float to) const;
  // How fast the pen drew the trail around arc length s (m/s): its travel
  // over the points drawn within kSpeedWindow of the one at s; 0 where it
  // has not moved.
  float drawn_speed(float s) const;

 private:
  static constexpr double kSpeedWindow = 0.25;  // s either side
  struct Point {
    Eigen::Vector2f p = Eigen::Vector2f::Zero();
    float s = 0;
    double t = 0;
  };
  const Point& point(int k) const { return ring_[(head_ + k) % kCapacity]; }
  // The last point at or before arc length s (0 before the first).
  int index_at(float s) const;

  std::array<Point, kCapacity> ring_{};
  int head_ = 0, count_ = 0;
};

}  // namespace penmime
