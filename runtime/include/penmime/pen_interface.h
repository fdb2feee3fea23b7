#pragma once
// The pen interface module (DESIGN §7): pen samples in; motion parameters and
// the module the figure should be doing out. Samples are resampled to a fixed
// animation clock (kPenTickRate) and filtered with the paper's Eq. 1; the
// transition rules follow the paper (§3.2.5, §5.3).

#include <array>
#include <cstdint>
#include <limits>
#include <optional>
#include <span>

#include "penmime/character_frame.h"
#include "penmime/intent_filter.h"
#include "penmime/motion_set.h"
#include "penmime/pen_filter.h"
#include "penmime/pen_sample.h"
#include "penmime/pen_target_steering.h"

namespace penmime {

// The clock the filters run on: α is per tick, as in the paper's per-frame filter.
inline constexpr double kPenTickRate = 60.0;

// Why samples were dropped: counted, never passed on (DESIGN §7).
struct PenInputCounts {
  uint64_t accepted = 0;
  uint64_t out_of_order = 0;   // t before the last accepted sample
  uint64_t duplicate = 0;      // the same t as the last accepted sample
  uint64_t non_finite = 0;     // NaN or infinite fields
  uint64_t out_of_bounds = 0;  // |x|, |y| > 10 m, pressure outside 0..1, |tilt| > 90°
};

// What the interface asks of the figure after a tick.
struct PenIntent {
  ParameterValues parameters{};  // indexed by Parameter
  ModuleKind module = ModuleKind::standing;
  float pen_speed = 0;                        // filtered, mm/s
  float recent_speed = 0;                     // over the last 0.1 s, mm/s
  Eigen::Vector2f pen_direction_world{0, 1};  // unit (x, z) of the filtered pen motion
  float pressure = 0, pressure_slow = 0, pressure_fast = 0;  // raw, non-responsive, responsive
  bool in_range = false;
  // A quick press-release asks for one jump of jump_height metres: set by
  // the update that saw the release only (MotionEngine::request_jump queues it).
  bool jump = false;
  float jump_height = 0;
  PenMode mode = PenMode::relative;
  // Absolute mode: the floor point under the pen (world x, z), shown while
  // the pen is in range; and the goal the figure is on its way to.
  bool shows_target = false;
  Eigen::Vector2f target = Eigen::Vector2f::Zero();
  bool steering = false;
  Eigen::Vector2f goal = Eigen::Vector2f::Zero();
};

class PenInterface {
 public:
  // `limits` bound the absolute mode's steering (steering_limits of the set).
  explicit PenInterface(const InterfaceConfig& config, const AbsoluteModeConfig& absolute = {},
                        const SteeringLimits& limits = {});

  // Takes new samples (any order; bad ones are dropped and counted).
  void push(std::span<const PenSample> samples);

  // Runs the filters up to time `now` (seconds, the samples' clock) and
  // returns what the figure should do, given what it is doing now (and, for
  // the absolute mode's stops, when it can next stop).
  const PenIntent& update(double now, const CharacterFrame& figure, ModuleKind current,
                          const ExitTiming& exits = {});
  // Relative or absolute (DESIGN §7); the pen's barrel button toggles it too.
  void set_mode(PenMode mode);
  PenMode mode() const { return mode_; }
  // Absolute mode's floor mapping, and the place it is centred on (the
  // figure's at the first tick; none before it).
  const AbsoluteModeConfig& absolute_config() const { return absolute_; }
  const std::optional<Eigen::Vector2f>& floor_start() const { return start_; }
  // The intent filter (config intent_filter): on for new users.
  void set_intent_filter(bool on);

  const PenIntent& intent() const { return intent_; }
  const PenInputCounts& counts() const { return counts_; }

 private:
  void advance_clock(double now, const CharacterFrame& figure, ModuleKind current);
  void tick(const PenSample& pen, const CharacterFrame& figure, ModuleKind current);
  bool barrel_pressed(const PenSample& pen);
  void absolute_tick(const PenSample& pen, const CharacterFrame& figure, ModuleKind current);
  float step_filters(const PenSample& pen);
  void set_lean(const PenSample& pen, float figure_yaw, ParameterValues& p);
  float duck(float pressure_slow);
  PenSample pen_at(double t) const;
  bool released_jump(float pressure);
  float recent_speed(const PenSample& pen);
  void track_flick(float angle, ModuleKind current);
  ModuleKind choose_module(float angle, ModuleKind current);
  float turn_angle(ModuleKind turn, const CharacterFrame& figure) const;
  float pen_heading() const;

  InterfaceConfig config_;
  PenFilter x_, y_, pressure_slow_, pressure_fast_;
  IntentFilter intent_filter_;  // used when config_.intent_filter is on
  // Accepted samples not yet passed by the clock, oldest first (a ring: no allocation).
  static constexpr int kRing = 256;
  std::array<PenSample, kRing> ring_{};
  int head_ = 0, count_ = 0;
  // Time of the last tick; NaN before the first sample (sample times may be negative).
  double clock_ = std::numeric_limits<double>::quiet_NaN();
  double last_sample_time_ = -1;  // when input last arrived (input stops -> rest)
  float previous_pressure_ = 0;
  // The press under way: when it began, its peak pressure and high-pass.
  double press_start_ = 0;
  float press_peak_ = 0, press_high_pass_ = 0;
  // A forward motion begun while standing: its length so far (mm); and
  // until when a sideways motion after a short one turns in place.
  float forward_travel_ = 0;
  bool forward_from_standing_ = false;
  double forward_until_ = -1;
  // A turn requested and not yet started: its side and target facing
  // (radians); a turn-around's follows the pen until the turn starts.
  std::optional<ModuleKind> turn_;
  float turn_target_ = 0;
  bool turn_follows_pen_ = false;
  double walked_until_ = -std::numeric_limits<double>::infinity();  // the last tick it walked at
  // The pen at the last kStopTicks + 1 ticks (tablet mm), a ring whose
  // newest is at recent_newest_, recent_count_ of them filled: its travel
  // over them tells a stop within 0.1 s.
  static constexpr int kStopTicks = 6;
  std::array<Eigen::Vector2f, kStopTicks + 1> recent_{};
  int recent_newest_ = 0, recent_count_ = 0;
  // The pen where a sideways motion after a flick began (tablet mm): the
  // turn is aimed along the pen's own travel from there, once it is long
  // enough that tremor cannot mislead it.
  std::optional<Eigen::Vector2f> aim_from_;
  Eigen::Vector2f pen_position_ = Eigen::Vector2f::Zero();
  float figure_yaw_ = 0;  // radians, at this tick
  // Absolute mode: the floor's mapping, the figure's start (its place at the
  // first tick), the steering, and the buttons at the last tick.
  AbsoluteModeConfig absolute_;
  PenMode mode_ = PenMode::relative;
  std::optional<Eigen::Vector2f> start_;
  PenTargetSteering steering_;
  ExitTiming exits_;
  bool barrel_down_ = false, tip_down_ = false;
  PenIntent intent_;
  PenInputCounts counts_;
};

}  // namespace penmime
