// Achieved against requested speed and turning rate (motion_metrics.h:
// measure_tracking) over a grid inside the locomotion examples' hull.

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <numbers>

#include "motion_metrics_parts.h"
#include "penmime/motion_engine.h"
#include "penmime/pipeline/motion_metrics.h"

namespace penmime {
namespace {

constexpr int kGrid = 5;          // cells per dimension; their centres are the grid points
constexpr int kSettleCycles = 2;  // after a change of parameters
constexpr int kMeasureCycles = 2;
constexpr double kPointTimeout = 30;  // s: a point whose cycles never come ends anyway
constexpr double kFloorFraction = 0.1;
constexpr double kDegrees = 180.0 / std::numbers::pi;
// Locomotion whose examples all travel slower than this does not move (an
// in-place clip): it is asked for walking speeds instead, and shows the
// error of a figure that stays where it is.
constexpr float kMovingSpeed = 0.2f;
constexpr float kWalkMin = 0.5f, kWalkMax = 1.5f;

using Point = Eigen::Vector2d;  // (speed, turning rate)

double cross(const Point& o, const Point& a, const Point& b) {
  return (a - o).x() * (b - o).y() - (a - o).y() * (b - o).x();
}

// Counter-clockwise convex hull (Andrew's monotone chain).
std::vector<Point> convex_hull(std::vector<Point> p) {
  std::sort(p.begin(), p.end(), [](const Point& a, const Point& b) {
    return a.x() < b.x() || (a.x() == b.x() && a.y() < b.y());
  });
  if (p.size() < 3) return p;
  std::vector<Point> h(2 * p.size());
  size_t k = 0;
  for (size_t i = 0; i < p.size(); ++i) {
    while (k >= 2 && cross(h[k - 2], h[k - 1], p[i]) <= 0) --k;
    h[k++] = p[i];
  }
  for (size_t i = p.size() - 1, t = k + 1; i > 0; --i) {
    while (k >= t && cross(h[k - 2], h[k - 1], p[i - 1]) <= 0) --k;
    h[k++] = p[i - 1];
  }
  h.resize(k - 1);
  return h;
}

// Inside a counter-clockwise hull of at least three points, or on a
// degenerate one (a segment), whose bounding box the grid already is.
bool inside(const std::vector<Point>& hull, const Point& q) {
  if (hull.size() < 3) return true;
  for (size_t i = 0; i < hull.size(); ++i)
    if (cross(hull[i], hull[(i + 1) % hull.size()], q) < 0) return false;
  return true;
}

double wrap(double radians) {
  return std::remainder(radians, 2 * std::numbers::pi);
}

// A locomotion parameter of every example, in the module's order.
std::vector<double> example_values(const Module& m, Parameter p) {
  std::vector<double> v;
  const auto k = std::find(m.parameters.begin(), m.parameters.end(), p);
  if (k == m.parameters.end()) return v;
  for (const Example& e : m.examples)
    v.push_back(e.parameters[static_cast<size_t>(k - m.parameters.begin())]);
  return v;
}

// The posture (tilt, bend_stretch, duck) the examples have at a (speed,
// turning rate): per parameter, the least-squares plane through the
// examples' values (minimum norm where a direction has no variation).
class PosturePlane {
 public:
  PosturePlane(const Module& loco, const std::vector<Point>& points) {
    Eigen::MatrixXd design(points.size(), 3);
    for (size_t i = 0; i < points.size(); ++i) design.row(i) << 1, points[i].x(), points[i].y();
    const auto solver = design.completeOrthogonalDecomposition();
    for (Parameter p : {Parameter::tilt, Parameter::bend_stretch, Parameter::duck}) {
      const std::vector<double> v = example_values(loco, p);
      if (v.size() == points.size())
        planes_.push_back({p, solver.solve(Eigen::Map<const Eigen::VectorXd>(v.data(), v.size()))});
    }
  }

  void apply(const Point& q, ParameterValues& out) const {
    for (const auto& [p, c] : planes_)
      out[static_cast<int>(p)] = static_cast<float>(c[0] + c[1] * q.x() + c[2] * q.y());
  }

 private:
  std::vector<std::pair<Parameter, Eigen::Vector3d>> planes_;
};

// Where the figure is (unwrapped yaw, ground position) at a time.
struct Travel {
  double time = 0, yaw = 0;
  Eigen::Vector2d position = Eigen::Vector2d::Zero();
};

// The travel at fraction `a` of the step from `from` to `to`.
Travel between(const Travel& from, const Travel& to, double a) {
  return {from.time + a * (to.time - from.time), from.yaw + a * (to.yaw - from.yaw),
          from.position + a * (to.position - from.position)};
}

// Holds `engine` in locomotion at `p` and measures whole cycles of it. A
// cycle runs from one phase wrap to the next, each placed inside its frame
// step by the phase: the pelvis's facing sways by 10-15 degrees in a cycle
// of real capture, so a cycle cut at frame boundaries, a sixtieth of a second
// off, turned by up to 1.5 deg/s more or less than the figure did.
TrackingPoint hold(MotionEngine& engine, const MotionSet& set, const ParameterValues& p) {
  TrackingPoint out{p[static_cast<int>(Parameter::speed)], p[static_cast<int>(Parameter::angle)]};
  const float dt = static_cast<float>(1 / kMetricsFps);
  const auto root = [&] {
    return decompose_root(engine.world_transforms()[set.pelvis], set.facing_in_pelvis).frame;
  };
  CharacterFrame last_frame = root();
  Travel last{0, last_frame.yaw, last_frame.ground_position.cast<double>()}, cycle_start;
  int wraps = 0;
  double speed_sum = 0, turn_sum = 0;
  while (last.time < kPointTimeout && wraps < kSettleCycles + kMeasureCycles) {
    const float phase = engine.phase();
    engine.request(ModuleKind::locomotion);
    engine.set_parameters(p);
    engine.advance(dt);
    const CharacterFrame frame = root();
    const Travel now{last.time + dt, last.yaw + wrap(frame.yaw - last_frame.yaw),
                     frame.ground_position.cast<double>()};
    const float next_phase = engine.phase();
    const Travel previous = last;
    last = now;
    last_frame = frame;
    if (engine.module() != ModuleKind::locomotion || !(next_phase < phase - 0.5f)) continue;
    const Travel wrap_point = between(previous, now, (1 - phase) / (1 - phase + next_phase));
    if (++wraps > kSettleCycles) {
      const double cycle_time = wrap_point.time - cycle_start.time;
      speed_sum += (wrap_point.position - cycle_start.position).norm() / cycle_time;
      turn_sum += (wrap_point.yaw - cycle_start.yaw) * kDegrees / cycle_time;
    }
    cycle_start = wrap_point;
  }
  if (wraps == kSettleCycles + kMeasureCycles) {
    out.achieved_speed = speed_sum / kMeasureCycles;
    out.achieved_turn_rate = turn_sum / kMeasureCycles;
  }
  return out;
}

MeanMax relative_errors(const std::vector<TrackingPoint>& points, bool speed, double floor) {
  MeanMax r{0, 0};
  for (const TrackingPoint& p : points) {
    const double requested = speed ? p.speed : p.turn_rate;
    const double achieved = speed ? p.achieved_speed : p.achieved_turn_rate;
    const double e = std::isfinite(achieved)
                         ? std::abs(achieved - requested) / std::max(std::abs(requested), floor)
                         : INFINITY;  // never settled: as bad as it gets
    r.mean += e / points.size();
    r.max = std::max(r.max, e);
  }
  return r;
}

}  // namespace

TrackingErrors measure_tracking(const MotionSet& set, TrackingPosture posture,
                                const EngineOptions& options) {
  TrackingErrors out;
  const Module* loco = set.find(ModuleKind::locomotion);
  if (!loco) return out;
  const auto speed = metrics::parameter_range(*loco, Parameter::speed);
  const auto turn = metrics::parameter_range(*loco, Parameter::angle);
  if (!speed || !turn) return out;
  const std::vector<double> speeds = example_values(*loco, Parameter::speed),
                            turns = example_values(*loco, Parameter::angle);
  std::vector<Point> examples;
  for (size_t i = 0; i < speeds.size(); ++i) examples.emplace_back(speeds[i], turns[i]);
  const std::vector<Point> hull = convex_hull(examples);
  const PosturePlane plane(*loco, examples);

  std::vector<Point> grid;
  if (speed->max < kMovingSpeed)
    for (int i = 0; i < kGrid; ++i)
      grid.emplace_back(kWalkMin + (i + 0.5) / kGrid * (kWalkMax - kWalkMin), 0.0);
  for (int i = 0; i < kGrid && speed->max >= kMovingSpeed; ++i)
    for (int k = 0; k < kGrid; ++k) {
      // Rows alternate direction, so that each point is a small change from the last.
      const int j = i % 2 ? kGrid - 1 - k : k;
      const Point q(speed->min + (i + 0.5) / kGrid * (speed->max - speed->min),
                    turn->min + (j + 0.5) / kGrid * (turn->max - turn->min));
      if (inside(hull, q)) grid.push_back(q);
    }
  MotionEngine engine(set, options);
  for (const Point& q : grid) {
    ParameterValues p{};
    p[static_cast<int>(Parameter::speed)] = static_cast<float>(q.x());
    p[static_cast<int>(Parameter::angle)] = static_cast<float>(q.y());
    if (posture == TrackingPosture::examples) plane.apply(q, p);
    out.points.push_back(hold(engine, set, p));
  }
  if (out.points.empty()) return out;

  const auto floor = [](const metrics::ParameterRange& r) {
    return std::max(kFloorFraction * std::abs(r.largest_magnitude), 1e-3);
  };
  // Not moving: the requests are walking speeds, the floor theirs.
  const metrics::ParameterRange walking{kWalkMin, kWalkMax, 1.0f, kWalkMax};
  out.speed =
      relative_errors(out.points, true, floor(speed->max < kMovingSpeed ? walking : *speed));
  out.turn_rate = relative_errors(out.points, false, floor(*turn));
  return out;
}

}  // namespace penmime
