#pragma once
// Each gesture family's success rule (issue 18), checked on what the figure
// did — its module, pelvis, character frame, events and trunk lean frame by
// frame — never on the parameters the interface asked for; and the latency
// from the pen event to the visible reaction.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <span>
#include <string>
#include <vector>

#include "penmime/motion_engine.h"
#include "penmime/motion_set.h"
#include "penmime/pipeline/gesture_families.h"

namespace penmime::gestures {

inline constexpr double kGestureFps = 60;  // as `penmime run`'s default

// The figure after one animation frame.
struct FigureState {
  double t = 0;
  ModuleKind module = ModuleKind::standing;
  Eigen::Vector3f pelvis = Eigen::Vector3f::Zero();  // world position
  Eigen::Vector2f ground = Eigen::Vector2f::Zero();  // the character frame's (x, z)
  float yaw = 0;                                     // the character frame's, radians
  // The trunk (pelvis to head) from the vertical, degrees:
  // toward the facing, and to the figure's right.
  float lean_forward = 0, lean_right = 0;
};

struct GestureRun {
  std::vector<FigureState> frames;
  std::vector<MotionEvent> events;
};

// Replays the trace as `penmime run` does (a Figure at kGestureFps), and
// `settle` seconds past its last sample.
GestureRun run_gesture(const MotionSet& set, std::span<const PenSample> samples,
                       double settle = 1.5);

struct GestureOutcome {
  bool success = false;
  std::string failure;   // what the figure did wrong
  double latency = NAN;  // s from the pen event to the family's reaction (NAN: none measured)
  double height = NAN;   // a standing jump's: the pelvis's highest rise above rest, m
  // unintended_walk: the most the trunk leaned (degrees) and the pelvis
  // dropped (m) beyond the same walk with the pen upright and hovering.
  double lean = NAN, drop = NAN;
};

// Replays the gesture on `set` (and, for a lean or unintended input, the same
// trace without them: intended_only) and judges what the figure did.
GestureOutcome judge_gesture(const MotionSet& set, const GestureInstance& gesture);

struct FamilyReport {
  Family family = Family::start_walk;
  int count = 0, passed = 0;
  std::vector<double> latencies;  // of the instances that showed the reaction
  std::vector<int> failed;        // instance indices
  std::vector<std::string> failures;
  std::vector<std::array<double, 2>> jump_heights;  // standing jumps: (peak pressure, height)
};

// The median and the largest of some latencies (NAN when there are none).
struct LatencySummary {
  double median = NAN, max = NAN;
};
LatencySummary summarise_latencies(std::vector<double> latencies);

// Runs `count` instances of each family (seeded) and judges them.
std::vector<FamilyReport> run_families(const MotionSet& set, std::span<const Family> families,
                                       uint64_t seed, int count);

}  // namespace penmime::gestures
