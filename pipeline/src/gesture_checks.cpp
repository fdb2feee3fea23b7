// The gesture families' success rules and reactions (gesture_checks.h).

#include "penmime/pipeline/gesture_checks.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <optional>

#include "penmime/figure.h"
#include "penmime/pipeline/joint_roles.h"

namespace penmime::gestures {
namespace {

constexpr double kDegree = M_PI / 180;
constexpr double kRest = 0.3;             // s: every trace hovers still until at least 0.5 s
constexpr double kSettle = 0.5;           // s a held input is given before it must hold still
constexpr double kHeldPelvis = 0.015;     // m: a held input's pelvis height, off where it holds
constexpr double kHeldLean = 3;           // degrees: a held input's trunk lean, off where it holds
constexpr double kUnintendedLean = 3;     // degrees: unintended tilt, ignored
constexpr double kUnintendedDrop = 0.01;  // m: light pressure, ignored
constexpr double kFacing = 15;            // degrees: facing the way asked
constexpr double kFacingWindow = 0.5;     // s a step's facing is averaged over
constexpr double kStill = 0.025;          // m of character-frame travel per kStillWindow: at rest
constexpr double kStillWindow = 0.25;     // s
constexpr double kTurnAroundTime = 1.5;   // s from the reversal to facing the new way
constexpr double kWalkBackTime = 2.0;     // s from the reversal to walking the new way
constexpr double kStopTime = 1.5;         // s from the pen at rest to the figure at rest
// m per m of hip height a turn in place may travel: 1 m at the studio's 0.97 m hips.
constexpr double kWalkOffPerHipHeight = 1.0 / 0.97;

double wrapped_degrees(double radians) {
  return std::remainder(radians, 2 * M_PI) / kDegree;
}
double heading_of(const Eigen::Vector2f& direction) {
  return std::atan2(direction.x(), direction.y());
}
bool is_turn(ModuleKind m) {
  return m == ModuleKind::turn_left || m == ModuleKind::turn_right;
}
bool is_step(ModuleKind m) {
  return m == ModuleKind::step_left || m == ModuleKind::step_right || m == ModuleKind::step_back;
}

struct Spread {
  double range = 0, mean = NAN, high = NAN;
};

// The frames of a run, read by time.
class Timeline {
 public:
  explicit Timeline(const GestureRun& run) : run_(run) {}

  // The first frame at or after t (frames are kGestureFps apart from 1 / kGestureFps).
  const FigureState& at(double t) const {
    const auto& frames = run_.frames;
    const int n = static_cast<int>(frames.size());
    int k = std::clamp(static_cast<int>(std::ceil(t * kGestureFps - 1e-6)) - 1, 0, n - 1);
    while (k + 1 < n && frames[k].t < t) ++k;
    while (k > 0 && frames[k - 1].t >= t) --k;
    return frames[k];
  }
  const FigureState& last() const { return run_.frames.back(); }
  // The first frame at or after `from` where `holds` is true.
  std::optional<double> first(double from,
                              const std::function<bool(const FigureState&)>& holds) const {
    for (const FigureState& f : run_.frames)
      if (f.t >= from && holds(f)) return f.t;
    return std::nullopt;
  }
  // Over [from, to]: the range of a value, its mean.
  Spread spread(double from, double to,
                const std::function<double(const FigureState&)>& value) const {
    double low = INFINITY, high = -INFINITY, sum = 0;
    int n = 0;
    for (const FigureState& f : run_.frames)
      if (f.t >= from && f.t <= to) {
        const double v = value(f);
        low = std::min(low, v);
        high = std::max(high, v);
        sum += v;
        ++n;
      }
    return n ? Spread{high - low, sum / n, high} : Spread{};
  }
  // The range, over the frames, of `value`'s mean over the `window` s centred
  // on each (the frames within it, as spread takes them): running sums, one
  // pass.
  double centred_mean_range(double window,
                            const std::function<double(const FigureState&)>& value) const {
    const auto& frames = run_.frames;
    std::vector<double> sum(frames.size() + 1, 0.0);  // sum[k]: of the frames before k
    for (size_t k = 0; k < frames.size(); ++k) sum[k + 1] = sum[k] + value(frames[k]);
    double low = INFINITY, high = -INFINITY;
    size_t first = 0, end = 0;  // the window's frames: [first, end)
    for (const FigureState& f : frames) {
      while (first < frames.size() && frames[first].t < f.t - window / 2) ++first;
      while (end < frames.size() && frames[end].t <= f.t + window / 2) ++end;
      const double mean = (sum[end] - sum[first]) / double(end - first);
      low = std::min(low, mean);
      high = std::max(high, mean);
    }
    return frames.empty() ? 0 : high - low;
  }
  double highest_pelvis(double from, double to) const {
    double top = -INFINITY;
    for (const FigureState& f : run_.frames)
      if (f.t >= from && f.t <= to) top = std::max(top, double(f.pelvis.y()));
    return top;
  }
  bool entered(ModuleKind m, double from = -1) const {
    return std::any_of(run_.events.begin(), run_.events.end(), [&](const MotionEvent& e) {
      return e.kind == MotionEvent::Kind::transition && e.to == m && e.time >= from;
    });
  }
  bool entered_any(const std::function<bool(ModuleKind)>& which) const {
    return std::any_of(run_.events.begin(), run_.events.end(), [&](const MotionEvent& e) {
      return e.kind == MotionEvent::Kind::transition && which(e.to);
    });
  }
  std::vector<double> takeoffs(double from, double to) const {
    std::vector<double> out;
    for (const MotionEvent& e : run_.events)
      if (e.kind == MotionEvent::Kind::takeoff && e.time >= from && e.time <= to)
        out.push_back(e.time);
    return out;
  }
  // No take-off and no jump module, from the start to after the last frame.
  bool never_jumped() const {
    return takeoffs(0, last().t + 1).empty() &&
           !entered_any([](ModuleKind m) { return is_jump(m); });
  }
  // Character-frame travel over the kStillWindow before t.
  double recent_travel(double t) const {
    return (at(t).ground - at(t - kStillWindow).ground).norm();
  }
  // When the figure first stood still after `from`: not walking or in
  // flight, its character frame (nearly) still over the last kStillWindow.
  std::optional<double> settled(double from) const {
    return first(from, [&](const FigureState& f) {
      return f.module != ModuleKind::locomotion && !is_jump(f.module) &&
             recent_travel(f.t) <= kStill;
    });
  }

 private:
  const GestureRun& run_;
};

float facing_error(const FigureState& f, const Eigen::Vector2f& direction) {
  return float(std::abs(wrapped_degrees(f.yaw - heading_of(direction))));
}

double along(const Eigen::Vector3f& from, const Eigen::Vector3f& to, const Eigen::Vector2f& d) {
  return (to.x() - from.x()) * d.x() + (to.z() - from.z()) * d.y();
}

bool is_held(Family f) {
  switch (f) {
    case Family::held_duck:
    case Family::held_tilt_left:
    case Family::held_tilt_right:
    case Family::held_bend:
    case Family::held_stretch:
      return true;
    default:
      return false;
  }
}

struct Judge {
  const GestureInstance& g;
  const Timeline& line;
  const Timeline& intended;  // the run of the trace's intended_only
  const Timeline& still;     // the figure standing as long, no pen: its own sway
  GestureOutcome out;

  void fail(std::string why) {
    if (out.failure.empty()) out.failure = std::move(why);
  }
  void require(bool ok, const char* why) {
    if (!ok) fail(why);
  }
  double rest_height() const { return line.at(kRest).pelvis.y(); }
  // How far the pelvis is below where it is at that moment standing still:
  // a duck, apart from the idle's own bob.
  double ducked(const FigureState& f) const { return still.at(f.t).pelvis.y() - f.pelvis.y(); }
  // From the pen event to the pelvis 5 cm on along the pen's direction.
  void time_departure() {
    const Eigen::Vector3f start = line.at(g.event).pelvis;
    if (auto t = line.first(g.event, [&](const FigureState& f) {
          return along(start, f.pelvis, g.direction) >= 0.05;
        }))
      out.latency = *t - g.event;
  }
  void walked(double min_distance) {
    const FigureState &a = line.at(g.event), &b = line.at(g.event_end);
    const Eigen::Vector2f travel = b.ground - a.ground;
    require(travel.dot(g.direction) >= min_distance, "did not walk along the pen");
    if (travel.norm() > 0.1)
      require(std::abs(wrapped_degrees(heading_of(travel) - heading_of(g.direction))) <= 25,
              "walked off the pen's direction");
  }
  // After kSettle, the pelvis height and the trunk lean stay within
  // kHeldPelvis and kHeldLean of where they hold (their mean over the hold's
  // last half second), beyond the sway the figure has standing still (a
  // breathing idle: RobotExpressive's hips bob 7.7 cm); and the lean (or
  // duck) is at least `min_lean`.
  void held(const std::function<double(const FigureState&)>& lean, double min_lean,
            const char* lean_name) {
    const double from = g.event + kSettle, to = g.event_end;
    const auto off = [&](const Timeline& t,
                         const std::function<double(const FigureState&)>& value) {
      const double holds = t.spread(to - 0.5, to, value).mean;
      return t.spread(from, to, [&](const FigureState& f) { return std::abs(value(f) - holds); })
          .high;
    };
    const auto held_as_still = [&](const std::function<double(const FigureState&)>& value,
                                   double tolerance) {
      return off(line, value) <= tolerance + off(still, value);
    };
    require(held_as_still([](const FigureState& f) { return f.pelvis.y(); }, kHeldPelvis),
            "pelvis height not held");
    require(held_as_still([](const FigureState& f) { return f.lean_forward; }, kHeldLean) &&
                held_as_still([](const FigureState& f) { return f.lean_right; }, kHeldLean),
            "trunk lean not held");
    require(line.spread(from, to, lean).mean >= min_lean, lean_name);
  }

  void judge() {
    const FigureState& rest = line.at(kRest);
    switch (g.family) {
      case Family::start_walk:
        time_departure();
        require(line.entered(ModuleKind::locomotion), "never walked");
        walked(0.5);
        break;
      case Family::stop:
        if (auto t = line.settled(g.event)) out.latency = *t - g.event;
        require(out.latency <= kStopTime, "did not come to rest");
        require(line.last().module == ModuleKind::standing, "not standing at the end");
        break;
      case Family::run: {
        const double t1 = g.event_end - 0.25, t0 = t1 - 1.0;
        const double speed = (line.at(t1).ground - line.at(t0).ground).norm() / (t1 - t0);
        require(speed >= 2.0, "did not run (under 2 m/s)");
        break;
      }
      case Family::curve_left:
      case Family::curve_right: {
        const double turned =
            wrapped_degrees(line.at(g.event_end + 0.5).yaw - line.at(g.event).yaw);
        require((g.family == Family::curve_left ? turned : -turned) >= 45,
                "did not curve the pen's way");
        require(!line.entered_any([](ModuleKind m) { return is_turn(m) || is_step(m); }),
                "turned or stepped instead of curving");
        break;
      }
      case Family::turn_around: {
        if (auto t = line.first(g.event, [&](const FigureState& f) {
              return facing_error(f, g.direction) <= kFacing;
            }))
          out.latency = *t - g.event;
        require(out.latency <= kTurnAroundTime, "not facing the new way within 1.5 s");
        const auto walking = line.first(g.event, [&](const FigureState& f) {
          return f.module == ModuleKind::locomotion &&
                 (f.ground - line.at(f.t - 0.2).ground).dot(g.direction) / 0.2 >= 0.3;
        });
        require(walking && *walking - g.event <= kWalkBackTime,
                "not walking the new way within 2 s");
        require(facing_error(line.at(g.event_end), g.direction) <= kFacing,
                "not facing the new way at the stroke's end");
        break;
      }
      case Family::turn_in_place_left:
      case Family::turn_in_place_right: {
        const ModuleKind turn =
            g.family == Family::turn_in_place_left ? ModuleKind::turn_left : ModuleKind::turn_right;
        if (auto t = line.first(g.event, [&](const FigureState& f) {
              return facing_error(f, g.direction) <= kFacing;
            }))
          out.latency = *t - g.event;
        require(line.entered(turn), "did not turn in place");
        require(facing_error(line.last(), g.direction) <= kFacing, "does not face the pen's way");
        // The flick may start a step or two; walking off (2.7 m before issue 18) is not a turn.
        // Steps are as long as the legs: the studio's 1 m grows with the hips' height.
        require((line.last().ground - rest.ground).norm() <= kWalkOffPerHipHeight * rest_height(),
                "walked away instead of turning in place");
        break;
      }
      case Family::forward_stroke:
        require(!line.entered_any([](ModuleKind m) { return is_turn(m) || is_step(m); }),
                "turned or stepped on a forward stroke");
        walked(0.3);
        break;
      case Family::step_left:
      case Family::step_right:
      case Family::step_back: {
        const ModuleKind step = g.family == Family::step_left    ? ModuleKind::step_left
                                : g.family == Family::step_right ? ModuleKind::step_right
                                                                 : ModuleKind::step_back;
        time_departure();
        require(line.entered(step), "did not step");
        require(!line.entered_any(is_turn), "turned instead of stepping");
        // The facing is the yaw over kFacingWindow: a real pelvis twists
        // within each step (Bandai's active style: +-9.5 degrees in a back
        // step), which turns no one.
        const auto yaw = [&](const FigureState& f) { return wrapped_degrees(f.yaw - rest.yaw); };
        const double yaw_range = line.centred_mean_range(kFacingWindow, yaw);
        require(yaw_range < kFacing, "did not keep its facing");
        require((line.last().ground - rest.ground).dot(g.direction) >= 0.1,
                "did not move the pen's way");
        break;
      }
      case Family::standing_jump: {
        const double base = rest_height();
        if (auto t = line.first(g.event,
                                [&](const FigureState& f) { return f.pelvis.y() >= base + 0.03; }))
          out.latency = *t - g.event;
        require(line.takeoffs(g.event, g.event + 1.5).size() == 1, "did not jump once");
        require(line.entered(ModuleKind::standing_jump), "no standing jump");
        out.height = line.highest_pelvis(g.event, g.event + 2.0) - base;
        require(out.height >= 0.05, "the pelvis did not rise 5 cm");
        break;
      }
      case Family::walking_jump: {
        const auto takeoffs = line.takeoffs(g.event, g.event + 2.0);
        if (!takeoffs.empty()) out.latency = takeoffs.front() - g.event;
        require(takeoffs.size() == 1, "did not jump once");
        require(line.entered(ModuleKind::jump), "no walking jump");
        require(line.at(g.event_end - 0.4).module == ModuleKind::locomotion,
                "did not walk on after it");
        break;
      }
      case Family::slow_press: {
        require(line.never_jumped(), "jumped on a slow press");
        const double depth = line.spread(g.event_end - 0.2, g.event_end,
                                         [&](const FigureState& f) { return ducked(f); })
                                 .mean;
        require(depth >= 0.04, "did not duck");
        break;
      }
      case Family::held_duck:
        held([&](const FigureState& f) { return ducked(f); }, 0.03, "did not duck 3 cm");
        break;
      case Family::held_tilt_left:
        held([&](const FigureState& f) { return rest.lean_right - f.lean_right; }, 4,
             "did not lean left 4 degrees");
        break;
      case Family::held_tilt_right:
        held([&](const FigureState& f) { return f.lean_right - rest.lean_right; }, 4,
             "did not lean right 4 degrees");
        break;
      case Family::held_bend:
        held([&](const FigureState& f) { return f.lean_forward - rest.lean_forward; }, 4,
             "did not bend 4 degrees");
        break;
      case Family::held_stretch:
        held([&](const FigureState& f) { return rest.lean_forward - f.lean_forward; }, 3,
             "did not stretch 3 degrees");
        break;
      case Family::lean_walk: {
        // Against the same walk upright: a figure may walk leaning 15 degrees
        // otherwise than it stands (Bandai's old style).
        const double side = g.tilt > 0 ? 1 : -1;
        const double from = g.event + 1.0, to = g.event_end;
        require(line.at(from).module == ModuleKind::locomotion, "not walking");
        const double lean =
            line.spread(from, to,
                        [&](const FigureState& f) {
                          return side * (f.lean_right - intended.at(f.t).lean_right);
                        })
                .mean;
        require(lean >= 3, "did not lean while walking");
        break;
      }
      case Family::unintended_walk: {
        const double from = g.event, to = g.event_end + 0.5;
        out.lean = line.spread(from, to,
                               [&](const FigureState& f) {
                                 const FigureState& u = intended.at(f.t);
                                 return std::hypot(f.lean_forward - u.lean_forward,
                                                   f.lean_right - u.lean_right);
                               })
                       .high;
        out.drop = line.spread(from, to,
                               [&](const FigureState& f) {
                                 return intended.at(f.t).pelvis.y() - f.pelvis.y();
                               })
                       .high;
        require(line.never_jumped(), "jumped on a light touch");
        require(out.lean <= kUnintendedLean, "leaned with the unintended tilt");
        require(out.drop <= kUnintendedDrop, "ducked under the light pressure");
        break;
      }
      case Family::leave_range:
        if (auto t = line.settled(g.event)) out.latency = *t - g.event;
        require(out.latency <= 2.0, "did not come to rest after the pen left");
        break;
    }
    out.success = out.failure.empty();
  }
};

// The joints the checks follow, by their roles in the first pose: the
// pelvis (the hips, which an IK rig's body root, holding the feet too,
// stays below: RobotExpressive's Bone never leaves the ground) and the top
// of the trunk, the head (neck, chest), else the highest joint. Not simply
// the highest: a standing example that waves (Bandai's `bye`) raises a hand
// above the head.
struct TrunkJoints {
  int pelvis = 0, top = 0;
};

TrunkJoints trunk_joints(const Figure& figure) {
  const auto world = figure.world_transforms();
  std::vector<Eigen::Vector3f> standing;
  for (const Eigen::Affine3f& w : world) standing.push_back(w.translation());
  const RoleMap roles = find_roles(figure.motion_set().skeleton, standing);
  TrunkJoints out;
  out.pelvis = roles.pelvis >= 0 ? roles.pelvis : figure.motion_set().pelvis;
  for (int j : {roles.chest, roles.neck, roles.head})
    if (j >= 0) out.top = j;
  if (out.top > 0) return out;
  for (int j = 1; j < int(world.size()); ++j)
    if (world[j].translation().y() > world[out.top].translation().y()) out.top = j;
  return out;
}

FigureState state_of(const Figure& figure, const TrunkJoints& trunk) {
  FigureState s;
  s.t = figure.time();
  s.module = figure.module();
  const auto world = figure.world_transforms();
  s.pelvis = world[trunk.pelvis].translation();
  const CharacterFrame frame = figure.character_frame();
  s.ground = frame.ground_position;
  s.yaw = frame.yaw;
  const Eigen::Vector3f trunk_line = world[trunk.top].translation() - s.pelvis;
  const Eigen::Vector3f facing = frame.facing();
  const Eigen::Vector3f right(-std::cos(frame.yaw), 0, std::sin(frame.yaw));
  s.lean_forward = float(std::atan2(trunk_line.dot(facing), trunk_line.y()) / kDegree);
  s.lean_right = float(std::atan2(trunk_line.dot(right), trunk_line.y()) / kDegree);
  return s;
}

}  // namespace

GestureRun run_gesture(const MotionSet& set, std::span<const PenSample> samples, double settle) {
  Figure figure(set);
  const TrunkJoints trunk = trunk_joints(figure);
  const double dt = 1 / kGestureFps;
  const double end = samples.empty() ? 0 : samples.back().t;
  const int frames = int(std::ceil((end + settle) * kGestureFps));
  GestureRun run;
  run.frames.reserve(frames);
  size_t next = 0;
  for (int k = 0; k < frames; ++k) {
    const double now = (k + 1) * dt;
    const size_t first = next;
    while (next < samples.size() && samples[next].t <= now) ++next;
    figure.update(dt, samples.subspan(first, next - first));
    run.events.insert(run.events.end(), figure.events().begin(), figure.events().end());
    run.frames.push_back(state_of(figure, trunk));
  }
  return run;
}

GestureOutcome judge_gesture(const MotionSet& set, const GestureInstance& gesture) {
  const GestureRun run = run_gesture(set, gesture.samples);
  if (run.frames.empty()) return {false, "no frames", NAN};
  const bool against_intended =
      gesture.family == Family::lean_walk || gesture.family == Family::unintended_walk;
  const GestureRun intended_run = against_intended ? run_gesture(set, intended_only(gesture)) : run;
  const bool ducks = is_held(gesture.family) || gesture.family == Family::slow_press;
  const GestureRun still_run = ducks ? run_gesture(set, {}, run.frames.back().t) : run;
  const Timeline line(run), intended(intended_run), still(still_run);
  Judge j{gesture, line, intended, still, {}};
  j.judge();
  return j.out;
}

LatencySummary summarise_latencies(std::vector<double> v) {
  if (v.empty()) return {};
  std::sort(v.begin(), v.end());
  const size_t n = v.size();
  return {n % 2 ? v[n / 2] : 0.5 * (v[n / 2 - 1] + v[n / 2]), v.back()};
}

std::vector<FamilyReport> run_families(const MotionSet& set, std::span<const Family> families,
                                       uint64_t seed, int count) {
  std::vector<FamilyReport> out;
  for (Family family : families) {
    FamilyReport r;
    r.family = family;
    for (int i = 0; i < count; ++i) {
      const GestureInstance g = make_gesture(family, seed, i);
      const GestureOutcome o = judge_gesture(set, g);
      ++r.count;
      if (std::isfinite(o.latency)) r.latencies.push_back(o.latency);
      if (std::isfinite(o.height)) r.jump_heights.push_back({g.peak_pressure, o.height});
      if (o.success) {
        ++r.passed;
      } else {
        r.failed.push_back(i);
        r.failures.push_back(o.failure);
      }
    }
    out.push_back(std::move(r));
  }
  return out;
}

}  // namespace penmime::gestures
