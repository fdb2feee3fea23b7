// Transitions and jumps (DESIGN §6, §7): a request waits in
// State::requests for an allowed boundary (a module's exit keyframes, the
// end of its cycle, at once from a module without keyframes); the boundary
// starts the next module at the keyframe it left at, and the last blend
// fades out over EngineOptions::transition_time (State::fade).

#include <algorithm>
#include <cmath>
#include <numbers>

#include "engine_state.h"
#include "transitions.h"

namespace penmime {
namespace {

constexpr float kTurnReached = 1.0f;  // degrees short of its target at which a turn is done

// A step, once begun, is finished: cut at its first foot-down, the figure
// would not have moved (the weight follows the lead foot later).
bool is_step(ModuleKind kind) {
  return kind == ModuleKind::step_left || kind == ModuleKind::step_right ||
         kind == ModuleKind::step_back;
}

// Whether `m` may be left at knot `knot` (knot k + 1 is keyframe k): at its
// exit keyframes, else at the end of its cycle; a step only at its end.
bool exits_at(const Module& m, int knot) {
  const int keyframe = knot - 1;
  const bool is_keyframe = keyframe >= 0 && keyframe < static_cast<int>(m.keyframe_sequence.size());
  const bool cycle_end = knot >= segment_count(m);
  return (is_keyframe && !is_step(m.kind) &&
          std::find(m.exit_keyframes.begin(), m.exit_keyframes.end(), keyframe) !=
              m.exit_keyframes.end()) ||
         (cycle_end && (m.exit_keyframes.empty() || is_step(m.kind)));
}

}  // namespace

void MotionEngine::request(ModuleKind next) {
  State& s = *state_;
  if (!s.set->find(next)) return;
  s.requests.module_set = next != s.module->kind;
  s.requests.module = next;
}

void MotionEngine::request_jump(float height) {
  State& s = *state_;
  if (is_jump(s.module->kind) || !std::isfinite(height)) return;
  s.requests.jump = true;
  s.requests.jump_height = height;
  s.requests.jump_at = s.time;
}

bool MotionEngine::State::turn_done() const {
  const float angle = frozen[static_cast<int>(Parameter::angle)];
  const float left = std::remainder(turn_target - frame.yaw, 2 * std::numbers::pi_v<float>);
  return (angle >= 0 ? left : -left) <= kTurnReached * std::numbers::pi_v<float> / 180;
}

// What a turn hands over to: the module requested meanwhile, else standing.
ModuleKind MotionEngine::State::after_turn() const {
  return requests.module_set && requests.module != module->kind ? requests.module
                                                                : ModuleKind::standing;
}

// What a boundary starts: a queued jump first, of the kind the figure's
// motion asks for; else the queued module.
ModuleKind MotionEngine::State::next_module() {
  if (requests.jump) {
    requests.jump = false;
    requests.taken_jump_height = requests.jump_height;
    const bool walking = module->kind == ModuleKind::locomotion ||
                         (requests.module_set && requests.module == ModuleKind::locomotion);
    const ModuleKind jump =
        walking && set->find(ModuleKind::jump) ? ModuleKind::jump : ModuleKind::standing_jump;
    if (set->find(jump)) return jump;
  }
  return requests.module_set ? requests.module : module->kind;
}

void MotionEngine::State::reach_knot(int knot, float at) {
  const Module& m = *module;
  const int segments = segment_count(m);
  const int keyframe = knot - 1;  // knot k + 1 is keyframe k
  const bool is_keyframe = keyframe >= 0 && keyframe < static_cast<int>(m.keyframe_sequence.size());
  if (is_keyframe && m.keyframe_sequence[keyframe] == KeyframeKind::takeoff) {
    MotionEvent e{MotionEvent::Kind::takeoff, at, m.kind, m.kind};
    e.height = frozen[static_cast<int>(Parameter::height)];
    emit(e);
  }
  if (is_keyframe && m.keyframe_sequence[keyframe] == KeyframeKind::landing)
    emit({MotionEvent::Kind::landing, at, m.kind, m.kind});

  const bool cycle_end = knot >= segments;
  if (requests.any() && exits_at(m, knot) && !is_turn(m.kind)) {
    start(next_module(), is_keyframe ? keyframe : -1, at);
  } else if (cycle_end && is_jump(m.kind)) {
    start(requests.module_set ? requests.module : return_to, -1, at);  // a jump is one cycle
  } else if (cycle_end && is_turn(m.kind)) {
    start(after_turn(), -1, at);  // so is a turn
  } else if (cycle_end) {
    g = 0;  // the next cycle, at this frame's parameters
    samples_at_g = false;
  }
}

void MotionEngine::State::start(ModuleKind next, int exit_keyframe, float at) {
  const Module* to = set->find(next);
  requests.module_set = false;
  if (!to || to == module) {
    requests.taken_jump_height = NAN;
    return;
  }
  emit({MotionEvent::Kind::transition, at, module->kind, next});
  hold_last_posture();
  held = current;
  if (is_jump(next) || is_turn(next)) frozen = params;
  if (is_jump(next)) {
    if (std::isfinite(requests.taken_jump_height))
      frozen[static_cast<int>(Parameter::height)] = requests.taken_jump_height;
    if (!is_jump(module->kind)) return_to = module->kind;
  }
  requests.taken_jump_height = NAN;
  if (is_turn(next))
    turn_target =
        frame.yaw + frozen[static_cast<int>(Parameter::angle)] * std::numbers::pi_v<float> / 180;
  const int knot = entry_knot(*to, exit_keyframe);
  enter(*to, knot);
  fade.active = true;
  fade.start = at;
  weights_settled = false;  // the transition blends from the held posture instead
  update_weights(0);
  if (is_jump(next) && knot == 0) g = takeoff_lead_in();
}

// Where the next module starts: at the keyframe of the kind the previous
// motion left at (the same foot just landed) — for a jump the last one before
// its take-off, so it leaves at once — else at the beginning of the cycle. A
// turn starts at its beginning: its first steps are part of the turn.
int MotionEngine::State::entry_knot(const Module& to, int exit_keyframe) const {
  if (exit_keyframe < 0 || is_turn(to.kind)) return 0;
  const KeyframeKind kind = module->keyframe_sequence[exit_keyframe];
  const auto& seq = to.keyframe_sequence;
  const auto end =
      is_jump(to.kind) ? std::find(seq.begin(), seq.end(), KeyframeKind::takeoff) : seq.end();
  const auto first = std::find(seq.begin(), end, kind);
  if (first == end) return 0;
  auto it = first;
  if (is_jump(to.kind))
    for (auto k = first; k != end; ++k)
      if (*k == kind) it = k;
  return static_cast<int>(it - seq.begin()) + 1;
}

// The generic time from which the module's first take-off is
// EngineOptions::jump_lead seconds away, or 0 when it is nearer.
double MotionEngine::State::takeoff_lead_in() const {
  const auto& seq = module->keyframe_sequence;
  const auto it = std::find(seq.begin(), seq.end(), KeyframeKind::takeoff);
  if (it == seq.end()) return 0;
  double remaining = options.jump_lead;
  for (int s = static_cast<int>(it - seq.begin()); s >= 0; --s) {
    const float d = knots.weighted_segment_duration(s, weights.data());
    if (d > remaining) return s + 1 - remaining / d;
    remaining -= d;
  }
  return 0;
}

// The last blend_pose's pose into held_pose, blended again (the posture
// layer and the IK have changed `pose` since): at a transition's start, so
// rarely that keeping a copy of every blend would cost more.
void MotionEngine::State::hold_last_posture() {
  if (posture_held) return;  // a second start in one update holds the same posture
  blend_last_examples(held_pose);
  posture_held = true;
}

// The segments ahead at this frame's weighted durations, knot by knot, on
// through the cycle's end into the next cycle (locomotion and standing loop;
// a step or a jump exits at its end anyway). Two exits at one instant (a
// cycle's last keyframe and the next cycle's first) count as one.
ExitTiming MotionEngine::exit_timing() const {
  const State& s = *state_;
  const Module& m = *s.module;
  ExitTiming out;
  if (is_turn(m.kind)) return out;
  const int segments = segment_count(m);
  const float scale = s.time_scale();
  double g = s.g;
  float t = 0;
  for (int n = 0; n < 2 * segments + 2 && !std::isfinite(out.interval); ++n) {
    const int segment = std::min(static_cast<int>(g), segments - 1);
    t += static_cast<float>(segment + 1 - g) * scale *
         s.knots.weighted_segment_duration(segment, s.weights.data());
    const int knot = segment + 1;
    if (exits_at(m, knot)) {
      if (!std::isfinite(out.next))
        out.next = t;
      else if (t - out.next > 1e-4f)
        out.interval = t - out.next;
    }
    g = knot >= segments ? 0 : knot;
  }
  return out;
}

}  // namespace penmime
