#pragma once
// The motion generator of one figure (DESIGN §6): blends the examples of the
// current module at the requested parameters with incremental timewarping,
// carries out queued transitions at the modules' exit keyframes, keeps the
// feet planted with two-joint leg IK and applies the posture layer.
//
// Many engines share one immutable MotionSet; an engine holds only its own
// state, allocated once in the constructor: advance() allocates nothing and
// touches no global state, so figures can be advanced on several threads.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <limits>
#include <memory>
#include <span>

#include "penmime/character_frame.h"
#include "penmime/motion_set.h"
#include "penmime/pose.h"

namespace penmime {

// Height of the ground under world (x, z); `user` is EngineOptions::ground_user.
using GroundHeight = float (*)(const void* user, float x, float z);

struct EngineOptions {
  bool foot_constraints = true;  // off: raw blended feet (to measure what the IK does)
  bool posture_layer = true;
  // Each cycle's mean root motion moved to what the module's parameters ask
  // (root_correction.h); off: the blend's own (to measure what it does).
  bool root_correction = true;
  // nullptr: the flat ground y = 0. The pelvis keeps its height above the
  // ground under the character frame, each foot its height above the ground under it.
  GroundHeight ground = nullptr;
  const void* ground_user = nullptr;
  float transition_time = 0.25f;  // seconds over which the previous motion fades out
  // The same for its travel (speed and turning rate): the feet are held
  // where they are down, so a start or a stop shows at once.
  float travel_transition_time = 0.06f;
  // Time constant (seconds) of the exponential filters on the blend weights
  // and on the posture layer's values, so that a sudden change of parameters
  // changes the pose no faster than the motion itself moves (a radial basis
  // can be steep near its examples); 0 follows set_parameters() at once.
  float smoothing = 0.2f;
  // The same for the posture layer's values alone: pen input comes filtered
  // already, and a held lean or duck must settle within half a second.
  float posture_smoothing = 0.08f;
  // A turn plays at its examples' pace divided by this (timewarped), so that
  // a turn-around faces the new way within a second or so; it ends as soon
  // as it faces its target.
  float turn_time_scale = 0.3f;
  // A jump entered at its start (a standing jump) begins this many seconds
  // before its take-off at most: the anticipation is shortened, not the flight.
  float jump_lead = 0.3f;
};

struct MotionEvent {
  enum class Kind : uint8_t { transition, takeoff, landing };
  Kind kind = Kind::transition;
  float time = 0;  // engine time, seconds since construction
  ModuleKind from = ModuleKind::standing, to = ModuleKind::standing;  // transition
  float height = 0;                                                   // takeoff: jump height, m
};

// When the current module can next be left for a requested one (its exit
// keyframes, DESIGN §6), at the pace of the last advance; infinite where it
// cannot (a turn ends on its facing, not at a keyframe).
struct ExitTiming {
  float next = std::numeric_limits<float>::infinity();      // seconds to the next exit
  float interval = std::numeric_limits<float>::infinity();  // seconds from it to the one after
};

class MotionEngine {
 public:
  // `set` must outlive the engine. Starts standing (or the set's first module
  // when it has no standing module) at the origin, facing +Z. Throws
  // std::invalid_argument for a set without modules or with a module whose
  // blend basis does not match its examples or that has no blend tracks
  // (prepare_blending; loading and assembling a set make them).
  explicit MotionEngine(const MotionSet& set, const EngineOptions& options = {});
  ~MotionEngine();
  MotionEngine(MotionEngine&&) noexcept;
  MotionEngine& operator=(MotionEngine&&) noexcept;

  // Takes effect from the next advance, through EngineOptions::smoothing,
  // except during a jump, whose parameters are fixed when it starts (height and
  // horizontal velocity cannot be steered in flight). Non-finite values are
  // ignored (the previous value stays). Before the first advance it applies
  // at once, so a figure starts at its parameters.
  void set_parameters(const ParameterValues& values);
  // Queues a change of module; it starts at the current module's next exit
  // keyframe (at the end of its cycle when it declares none; at once for a
  // module without keyframes, such as standing, whose feet never leave the
  // ground). A later request replaces a queued one that has not started; a
  // request of the current module cancels a queued change. A module the set
  // has no examples for is ignored. A jump is one cycle: at its landing (or
  // its end) it hands over to the module requested meanwhile, else to the one
  // it was entered from. A turn is one cycle too: it ends when the figure
  // faces the angle it was started with (DESIGN §7), then hands over to the
  // module requested meanwhile, else to standing.
  void request(ModuleKind next);
  // Queues one jump of `height` metres, taken before any other request at
  // the next allowed boundary: a walking jump from locomotion, a standing
  // jump otherwise. Dropped when no boundary comes within 1.5 s, or when it
  // is asked for in flight.
  void request_jump(float height);
  void set_options(const EngineOptions& options);
  // Moves the figure to `frame` (a spawn point, or where it stood before its
  // set was rebuilt), its motion carrying on from there; held feet are let
  // go and plant again where they land. Non-finite values are ignored.
  void place(const CharacterFrame& frame);

  // Moves the figure on by dt seconds (negative or NaN: 0). Allocates nothing.
  void advance(float dt);

  // State after the last advance.
  const Pose& local_pose() const;
  std::span<const Eigen::Affine3f> world_transforms() const;  // per joint, world space
  CharacterFrame character_frame() const;
  ModuleKind module() const;
  float phase() const;                          // [0, 1) through the current cycle
  std::span<const float> weights() const;       // per example of the current module, smoothed
  std::array<bool, 2> contacts() const;         // indexed by Foot
  const ParameterValues& parameters() const;    // as set
  std::span<const MotionEvent> events() const;  // what happened during the last advance
  float time() const;
  ExitTiming exit_timing() const;

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace penmime
