#pragma once
// What penmime measures about its own motion (DESIGN §10), on a loaded
// package: foot slide while in contact, achieved against requested speed and
// turning rate, leave-one-out blend error per module, transition latency and
// smoothness, and frames whose pose is broken (NaN, bones changing length).
// `penmime metrics` prints these; the tests assert them.

#include <array>
#include <cmath>
#include <span>
#include <vector>

#include "penmime/motion_engine.h"
#include "penmime/motion_set.h"
#include "penmime/pen_sample.h"

namespace penmime {

inline constexpr double kMetricsFps = 60;  // animation frames per second of every measured run

struct MeanMax {
  double mean = NAN, max = NAN;
};

struct MedianMax {
  double median = NAN, max = NAN;
};

// Locomotion held at one point of the speed / turning-rate grid.
struct TrackingPoint {
  float speed = 0, turn_rate = 0;                         // requested: m/s, deg/s
  double achieved_speed = NAN, achieved_turn_rate = NAN;  // measured after settling
};

// Relative errors over the grid: |achieved - requested| / max(|requested|, floor),
// the floor being 10% of the largest |value| among the locomotion examples
// (so that a request of 0 deg/s is not divided by zero).
struct TrackingErrors {
  MeanMax speed, turn_rate;
  std::vector<TrackingPoint> points;  // empty without a locomotion module
};

// One animation frame of a measured run, for the report's plots.
struct TimelineFrame {
  float t = 0;
  ModuleKind module = ModuleKind::standing;
  float requested_speed = 0, achieved_speed = 0;  // m/s; achieved: the character frame's
  std::vector<float> weights;                     // of the current module's examples
  std::array<float, 2> foot_height{};             // contact point above y = 0, metres (by Foot)
  std::array<bool, 2> contact{};
};

struct TimelineTransition {
  float t = 0;
  ModuleKind from = ModuleKind::standing, to = ModuleKind::standing;
};

// What one run (a pen trace or the built-in sweep) shows.
struct RunMeasures {
  int frames = 0;
  // Per contact (a foot's uninterrupted time in contact): the horizontal
  // path of its contact point (toe, or ankle) in cm, with the foot
  // constraints on and with them off (EngineOptions::foot_constraints).
  int contacts = 0;
  MeanMax foot_slide_cm, foot_slide_cm_unconstrained;
  // Requested transitions (the wanted module differs from the current one):
  // seconds from the request to the transition's start, and to the first
  // frame whose pose is closer to the new motion alone (the same run without
  // the transition's fade) than to the posture the figure left.
  int transitions = 0;
  MedianMax latency_s, visible_latency_s;
  // Largest joint angular velocity (local rotations, rad/s) inside the
  // transitions' fade windows, and inside the examples' own frames; there a
  // joint turning more than 90° from one frame to the next is a flip of the
  // data, counted in example_flips (joint and frame pairs) and left out.
  double transition_angular_velocity = NAN, example_angular_velocity = NAN;
  double spike_ratio = NAN;  // the first over the second
  int example_flips = 0;
  int nan_frames = 0;  // a non-finite world transform
  // A bone (joint to parent, below the pelvis) outside the lengths the examples give it ± 1 mm.
  int bone_length_changes = 0;
  std::vector<TimelineFrame> timeline;
  std::vector<TimelineTransition> transition_log;
};

struct ModuleBlendError {
  ModuleKind module = ModuleKind::locomotion;
  double error_m = NAN;  // mean over the examples of leave_one_out_errors; NaN below 3 examples
};

struct MotionMetrics {
  RunMeasures run;
  TrackingErrors tracking;               // TrackingPosture::examples
  TrackingErrors tracking_zero_posture;  // TrackingPosture::zero
  std::vector<ModuleBlendError> leave_one_out;
};

// The built-in deterministic sweep through the engine's API: standing and its
// posture, locomotion at several speeds and curves, then every other module
// the set has (walking jump, steps, turns, standing jump), each entered from
// the module a pen would enter it from and left again.
RunMeasures measure_sweep(const MotionSet& set);

// A pen trace replayed through a Figure as `penmime run` does (kMetricsFps,
// then one second for the figure to come to rest).
RunMeasures measure_pen_trace(const MotionSet& set, std::span<const PenSample> trace);

// What the tracking grid asks of locomotion's other parameters.
enum class TrackingPosture {
  examples,  // the posture the examples have there: per parameter (tilt, bend_stretch, duck),
             // the least-squares plane through the examples' values over (speed, turning rate)
  zero,      // upright (0, 0, 0): what a pen held without tilt asks for
};

// Locomotion held at each point of a grid over the (speed, turning rate) box
// of the locomotion examples that lies inside their convex hull: two cycles
// to settle, then the pelvis's speed (chord per cycle over its duration, as
// example parameters are measured) and its facing's yaw rate over two cycles,
// both from the figure's world transforms. Examples that all travel slower
// than 0.2 m/s (in place) are asked for walking speeds, 0.5-1.5 m/s at no
// turn: a figure that stays where it is shows 100 % speed error.
TrackingErrors measure_tracking(const MotionSet& set,
                                TrackingPosture posture = TrackingPosture::examples,
                                const EngineOptions& options = {});

// Per module, in the set's order.
std::vector<ModuleBlendError> leave_one_out_by_module(const MotionSet& set);

// All of the above; the run replays `trace`, or the sweep when it is empty.
// Throws std::invalid_argument for a set the engine refuses.
MotionMetrics measure_motion(const MotionSet& set, std::span<const PenSample> trace = {});

}  // namespace penmime
