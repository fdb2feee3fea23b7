#pragma once
// Absolute pen mode (DESIGN §7; the paper's §7 names the need): the tablet's
// area is a floor rectangle around the figure's start, and with the pen's tip
// down the figure goes to the floor point under the pen, along the trail the
// pen draws. The steering's maths: the floor point under the pen, pure
// pursuit along the trail, the speed from the remaining distance, and the
// stop timed to an exit keyframe so that the figure stands on its goal.

#include <Eigen/Core>
#include <cstdint>

#include "penmime/character_frame.h"
#include "penmime/motion_engine.h"
#include "penmime/motion_set.h"
#include "penmime/pen_path.h"

namespace penmime {

enum class PenMode : uint8_t { relative, absolute };

struct AbsoluteModeConfig {
  PenMode mode = PenMode::relative;  // the mode a figure starts in
  float metres_per_mm = 0.02f;       // floor metres per tablet mm
  // The tablet point (mm) over the figure's start: by default the centre of
  // a medium tablet's 216 x 135 mm area, which then spans 4.3 x 2.7 m.
  Eigen::Vector2f start_on_tablet{108, 67.5f};
};

struct SteeringLimits {
  float slowest = 0, fastest = 0;  // m/s: the set's locomotion examples' speeds
  float max_turn_rate = 180;       // deg/s, as the relative mode's
};
// The speed range of the set's locomotion examples; {0, 0} without them.
SteeringLimits steering_limits(const MotionSet& set);

// The floor point (world x, z) under the pen at tablet `pen_mm`: tablet +x is
// world -X and +y world -Z (DESIGN §2), scaled about the figure's start:
//   floor = start - metres_per_mm (pen_mm - start_on_tablet).
Eigen::Vector2f floor_point(const AbsoluteModeConfig& config, const Eigen::Vector2f& start,
                            const Eigen::Vector2f& pen_mm);
// The tablet point (mm) over the floor point `floor`: floor_point's inverse.
Eigen::Vector2f tablet_point(const AbsoluteModeConfig& config, const Eigen::Vector2f& start,
                             const Eigen::Vector2f& floor);
// The signed angle (radians, positive = to the left) from the figure's
// facing to the direction of `aim`.
float heading_error(const CharacterFrame& figure, const Eigen::Vector2f& aim);
// Pure pursuit: the arc through the figure, tangent to its facing, that
// reaches a point `distance` away at `error` has curvature 2 sin(error) /
// distance; at `speed` that is a turning rate (deg/s), within the limit.
float pursuit_turn_rate(float error, float distance, float speed, float max_turn_rate);
// A target's speed from its distance: reached in about kReachTime, within
// the set's range (a near one walks, a far one runs).
float distance_speed(float distance, const SteeringLimits& limits);
// The fastest speed from which a steady braking stops within `remaining`:
// v = sqrt(2 a d).
float braking_speed(float remaining);

// A stop starts at an exit keyframe, and the figure then stands about where
// it was then: exit k comes at t_k = next + k interval, and the speed that
// lands it on the goal is remaining / t_k.
struct StopPlan {
  bool stop_now = false;  // stand at the next exit
  float speed = 0;        // m/s until then
};
StopPlan plan_stop(float remaining, float cap, const ExitTiming& exits,
                   const SteeringLimits& limits);

struct SteeringCommand {
  ModuleKind module = ModuleKind::standing;
  float speed = 0;  // m/s
  float angle = 0;  // locomotion: deg/s; a turn: degrees
};

// A goal and the trail to it, and the figure's progress along the trail.
class PenTargetSteering {
 public:
  void set_limits(const SteeringLimits& limits) { limits_ = limits; }
  // The tip went down at floor point p: a new trail, from the figure there.
  void press(const Eigen::Vector2f& p, double t, const CharacterFrame& figure);
  // The tip is down at p: the trail goes on to it.
  void draw(const Eigen::Vector2f& p, double t) {
    path_.extend(p, t);
    now_ = t;
  }
  // The tip is up: the figure finishes the trail and stays.
  void lift() { down_ = false; }
  // Whether the goal can still move: the tip down, the pen moving lately.
  bool goal_moving() const;
  void cancel() { active_ = down_ = false; }
  // What the figure should do next, doing `current` at `figure`.
  SteeringCommand steer(const CharacterFrame& figure, ModuleKind current, const ExitTiming& exits);

  bool active() const { return active_; }
  Eigen::Vector2f goal() const {
    return path_.empty() ? Eigen::Vector2f::Zero() : path_.end_point();
  }

 private:
  float cruise_speed() const;

  SteeringLimits limits_;
  PenPath path_;
  float progress_ = 0;     // arc length of the trail's point nearest the figure
  float press_speed_ = 0;  // distance_speed of the goal when the tip went down
  double now_ = 0;         // the time of the last draw
  bool active_ = false, down_ = false;
};

}  // namespace penmime
