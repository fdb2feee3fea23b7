#include "penmime/motion_engine.h"

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <vector>

#include "cpu_clones.h"
#include "engine_state.h"
#include "penmime/blend_weights.h"
#include "penmime/forward_kinematics.h"
#include "penmime/leg_ik.h"
#include "penmime/pose_blend.h"
#include "penmime/posture_layer.h"
#include "penmime/root_correction.h"
#include "penmime/timewarp.h"
#include "smoothstep.h"
#include "transitions.h"

namespace penmime {
namespace {

// Timewarp pieces one advance may take (segment ends, wraps): bounds the work
// for a degenerate set whose segments are all empty.
constexpr int kMaxPieces = 64;
// Examples weighted less than kDropWeight are left out of the blend, those up
// to kFullWeight faded in smoothly (the pose stays continuous as a weight
// crosses them), and the rest renormalised. At an example's parameters every
// other weight is 0, so the example is still reproduced exactly.
constexpr float kDropWeight = 0.002f, kFullWeight = 0.01f;
float sanitised(float value, float previous) {
  return std::isfinite(value) ? value : previous;
}

bool has_blend_tracks(const Module& m, int joints) {
  const BlendTracks& t = m.blend_tracks;
  if (t.reference.size() != static_cast<size_t>(joints) || t.rows.size() != m.examples.size() ||
      t.roots.size() != m.examples.size() || t.frames.size() != m.examples.size() ||
      t.segment_root.size() != m.examples.size() ||
      t.fixed_translation.size() != static_cast<size_t>(joints))
    return false;
  for (const JointRun& r : t.moving_translations)
    if (r.first < 0 || r.count < 0 || r.count > joints - r.first) return false;
  if (t.layout != blend_row_layout(joints, t.moving_translations)) return false;
  for (size_t i = 0; i < m.examples.size(); ++i)
    if (t.rows[i].size() !=
            static_cast<size_t>(m.examples[i].motion.frame_count) * t.layout.floats ||
        t.roots[i].size() != static_cast<size_t>(m.examples[i].motion.frame_count) ||
        t.frames[i].size() != t.roots[i].size() || m.examples[i].motion.joint_count() != joints)
      return false;
  return true;
}

// 1 where the posture layer does a dimension for this module: its examples
// do not vary in it deliberately (a spread of 1 / scale; a basis fitted by
// the pipeline leaves such a dimension out with scale 0), or it is not one
// of the module's parameters.
std::array<float, 3> layer_coverage(const Module& m) {
  std::array<float, 3> out{1, 1, 1};
  if (layer_holds_posture(m.kind)) return out;
  for (size_t k = 0; k < m.parameters.size() && k < m.basis.scale.size(); ++k)
    for (size_t d = 0; d < kPostureParameters.size(); ++d)
      if (m.parameters[k] == kPostureParameters[d] && m.basis.scale[k] != 0 &&
          posture_spread_is_deliberate(kPostureParameters[d], 1 / m.basis.scale[k]))
        out[d] = 0;
  return out;
}

}  // namespace

MotionEngine::State::State(const MotionSet& s, const EngineOptions& o) : set(&s), options(o) {
  if (s.modules.empty()) throw std::invalid_argument("motion set has no modules");
  size_t most = 0;
  int most_segments = 0;
  for (const Module& m : s.modules) {
    if (m.examples.empty() || m.basis.examples != static_cast<int>(m.examples.size()) ||
        m.basis.dims != static_cast<int>(m.parameters.size()))
      throw std::invalid_argument("module " + std::string(module_name(m.kind)) +
                                  ": examples and blend basis do not match");
    if (!has_blend_tracks(m, s.skeleton.joint_count()))
      throw std::invalid_argument("module " + std::string(module_name(m.kind)) +
                                  ": no blend tracks for this skeleton (prepare_blending)");
    most = std::max(most, m.examples.size());
    most_segments = std::max(most_segments, segment_count(m));
  }
  const int joints = s.skeleton.joint_count();
  weights.assign(most, 0);
  target.assign(most, 0);
  active.reserve(most);
  last_blend.examples.reserve(most);
  knots.reserve(static_cast<int>(most), most_segments);
  buffer.resize(s);
  const bool scaled = s.modules.front().examples.front().motion.has_scales();
  for (Pose* p : {&held_pose, &pose}) p->resize(joints, scaled);
  world.resize(joints);
  set_up_figure();

  const Module* standing = s.find(ModuleKind::standing);
  enter(standing ? *standing : s.modules.front(), 0);
  return_to = module->kind;
  update_weights(0);
  blend_pose();
  compose_output(0);
}

void MotionEngine::State::set_up_figure() {
  const Skeleton& sk = set->skeleton;
  root_chain = penmime::root_chain(*set);
  const Clip& first = set->modules.front().examples.front().motion;
  root_parent = first.root_parent;
  Pose first_pose = pose;  // sized
  frame_pose(first, 0, first_pose);
  Eigen::Affine3f parent = root_parent;
  for (size_t k = 0; k + 1 < root_chain.size(); ++k) {
    above_pelvis_rotation.push_back(first_pose.rotations[root_chain[k]]);
    above_pelvis_translation.push_back(first_pose.translations[root_chain[k]]);
    parent = parent * Eigen::Translation3f(above_pelvis_translation.back()) *
             above_pelvis_rotation.back();
  }
  pelvis_parent_inverse = parent.inverse(Eigen::Isometry);
  pelvis_parent_inverse_rotation = Eigen::Quaternionf(pelvis_parent_inverse.linear()).normalized();
  forward_kinematics(sk, first_pose, root_parent, world);
  spine = lean_joints(sk, set->pelvis, world);
  pelvis_height = std::max(world[set->pelvis].translation().y(), 0.1f);
  for (int f = 0; f < 2; ++f) {
    const Leg& leg = set->legs[f];
    legs[f] = leg_chain(sk, leg, world);
    if (!legs[f]) continue;
    contact_joint[f] = leg.toe >= 0 ? leg.toe : leg.ankle;
  }
}

void MotionEngine::State::enter(const Module& m, double at) {
  module = &m;
  g = at;
  samples_at_g = false;
  knots.fill(m);
}

// How far this frame's filters move toward their targets.
float MotionEngine::State::smoothing_step(float dt) const {
  const float tau = options.smoothing;
  return tau > 0 ? 1 - std::exp(-dt / tau) : 1.0f;
}

const ParameterValues& MotionEngine::State::blend_parameters() const {
  return is_jump(module->kind) || is_turn(module->kind) ? frozen : params;
}

// Seconds of the examples' time per second shown.
float MotionEngine::State::time_scale() const {
  return is_turn(module->kind) && options.turn_time_scale > 0 ? options.turn_time_scale : 1.0f;
}

// The module's weights at this frame's parameters, filtered (a convex mix of
// two partitions of unity still sums to 1), and the examples worth blending.
void MotionEngine::State::update_weights(float dt) {
  const ParameterValues& p = blend_parameters();
  float q[kMaxBlendDims];
  // Where the posture layer does a dimension, the blend stays upright in it.
  const std::array<float, 3> layer = layer_coverage(*module);
  for (size_t k = 0; k < module->parameters.size(); ++k) {
    const Parameter d = module->parameters[k];
    const auto posture = std::find(kPostureParameters.begin(), kPostureParameters.end(), d);
    const bool layered =
        posture != kPostureParameters.end() && layer[posture - kPostureParameters.begin()] == 1;
    q[k] = layered ? 0.0f : p[static_cast<int>(d)];
  }
  blend_weights(module->basis, q, target.data());
  const int n = static_cast<int>(module->examples.size());
  const float a = weights_settled ? smoothing_step(dt) : 1.0f;
  for (int i = 0; i < n; ++i) weights[i] += a * (target[i] - weights[i]);
  weights_settled = true;

  // The weights sum to 1, so what is dropped is small unless a large set
  // spreads its weight thin: then every example is blended.
  float total = select_active(kDropWeight, kFullWeight);
  if (!(total > 0.5f)) total = select_active(0, 0);
  for (ActiveExample& a : active) a.weight /= total;
}

// Fills `active` with the examples weighted at least `drop` (faded in up to
// `full`); returns their total weight.
float MotionEngine::State::select_active(float drop, float full) {
  active.clear();
  samples_at_g = false;
  float total = 0;
  for (size_t i = 0; i < module->examples.size(); ++i) {
    const float magnitude = std::abs(weights[i]);
    const float w = magnitude >= full ? weights[i]
                                      : weights[i] * smoothstep((magnitude - drop) / (full - drop));
    if (w == 0) continue;
    active.push_back({static_cast<int>(i), w, {}});
    total += w;
  }
  return total;
}

void MotionEngine::State::step_time(float dt) {
  if (requests.any() && module->keyframe_sequence.empty()) start(next_module(), -1, time);
  const float scale = time_scale();
  float remaining = dt, consumed = 0;
  for (int piece = 0; remaining > 0 && piece < kMaxPieces; ++piece) {
    const int segments = segment_count(*module);
    const int s = std::min(static_cast<int>(g), segments - 1);
    const float duration = scale * knots.weighted_segment_duration(s, weights.data());
    const double end = s + 1;
    float seconds = 0;
    double g1 = end;
    if (duration > 0) {
      const double step = remaining / duration;
      if (g + step < end) {
        g1 = g + step;
        seconds = remaining;
      } else {
        seconds = static_cast<float>((end - g) * duration);
      }
      integrate_root(g, g1, seconds, scale, time + consumed);
    } else {
      samples_at_g = false;  // g moves on to g1 unsampled
    }
    g = g1;
    remaining -= seconds;
    consumed += seconds;
    if (g >= end) reach_knot(s + 1, time + consumed);
  }
}

// `scale`: seconds shown per second of the examples (time_scale); `at`:
// the engine time the step starts at.
void MotionEngine::State::integrate_root(double g0, double g1, float seconds, float scale,
                                         float at) {
  Eigen::Vector2f velocity = Eigen::Vector2f::Zero();
  float yaw_rate = 0;
  const KnotTable::Position from = knots.position(g0), to = knots.position(g1);
  samples_at_g = true;  // g becomes g1 after this step
  for (ActiveExample& a : active) {
    const int i = a.example;
    const Clip& clip = module->examples[i].motion;
    const float t0 = knots.example_time(i, from), t1 = knots.example_time(i, to);
    a.at = locate_frame(clip, t1);
    if (!(t1 - t0 > 1e-7f)) continue;
    const RootStep step =
        root_step_between(clip, module->blend_tracks.frames[i], locate_frame(clip, t0), a.at);
    velocity += a.weight / (scale * (t1 - t0)) * step.offset;
    yaw_rate += a.weight / (scale * (t1 - t0)) * step.yaw;
  }
  if (options.root_correction) {
    // The filtered parameters, which the weights follow: a sudden request
    // changes the travel no faster than it changes the pose. But just after
    // a transition, the speed asked now, handed over to the filtered one
    // over twice the fade: a start shows at once, and the legs are moving
    // from the held posture anyway.
    const ParameterValues& p = is_jump(module->kind) ? frozen : smoothed;
    const float pose_share = fade.held_share(at, 2 * options.transition_time);
    const int speed = static_cast<int>(Parameter::speed);
    const float asked =
        is_jump(module->kind) ? p[speed] : p[speed] + pose_share * (params[speed] - p[speed]);
    const RootCorrection c =
        root_correction(*module, active, asked, p[static_cast<int>(Parameter::angle)]);
    velocity = c.apply(velocity);
    yaw_rate += c.yaw_rate_offset;
  }
  const float held_share = fade.held_share(at, options.travel_transition_time);
  velocity = (1 - held_share) * velocity + held_share * held.velocity;
  // A turn turns by its whole angle: its first steps are not faded out.
  if (!is_turn(module->kind)) yaw_rate = (1 - held_share) * yaw_rate + held_share * held.yaw_rate;
  current.velocity = velocity;
  current.yaw_rate = yaw_rate;
  // The velocity is in the character frame: turn it into the world (x, z).
  const float c = std::cos(frame.yaw), s = std::sin(frame.yaw);
  frame.ground_position += seconds * Eigen::Vector2f(c * velocity.x() + s * velocity.y(),
                                                     -s * velocity.x() + c * velocity.y());
  const float yaw = frame.yaw + seconds * yaw_rate;
  frame.yaw = std::abs(yaw) <= std::numbers::pi_v<float>
                  ? yaw
                  : std::remainder(yaw, 2 * std::numbers::pi_v<float>);
}

void MotionEngine::State::emit(const MotionEvent& e) {
  if (event_count < kMaxEvents) events[event_count++] = e;
}

void MotionEngine::State::blend_pose() {
  const float held_share = fade.held_share(time, options.transition_time);
  if (held_share == 0) fade.active = false;
  const BlendTracks& tracks = module->blend_tracks;
  const KnotTable::Position now = knots.position(g);
  last_blend.module = module;
  last_blend.examples.resize(active.size());
  last_blend.held_share = held_share;
  posture_held = false;
  std::array<float, 2> contact{};
  for (size_t k = 0; k < active.size(); ++k) {
    const int i = active[k].example;
    const FrameSample at =
        samples_at_g ? active[k].at
                     : locate_frame(module->examples[i].motion, knots.example_time(i, now));
    const float weight = (1 - held_share) * active[k].weight;
    last_blend.examples[k] = {i, weight, at};
    // The contacts of the nearer frame.
    const ExampleFrame& nearer = tracks.frames[i][at.u < 0.5f ? at.frame : at.frame + 1];
    for (int f = 0; f < 2; ++f)
      if (nearer.down[f]) contact[f] += weight;
  }
  const std::array<float, 3> coverage = layer_coverage(*module);
  for (int d = 0; d < 3; ++d)
    current.layer[d] = (1 - held_share) * coverage[d] + held_share * held.layer[d];
  if (held_share > 0)
    for (int f = 0; f < 2; ++f) contact[f] += held_share * held.contact[f];
  const PelvisBlend pelvis = blend_last_examples(pose);
  current.pelvis_rotation = pelvis.rotation;
  current.pelvis_offset = pelvis.offset;
  current.contact = contact;
}

// The blend of the last blend_pose's examples, and of the held posture at
// its share then, into `out`.
PelvisBlend MotionEngine::State::blend_last_examples(Pose& out) {
  const BlendTracks& tracks = last_blend.module->blend_tracks;
  add_to_blend(*last_blend.module, last_blend.examples, buffer);
  if (last_blend.held_share > 0)
    add_to_blend(held_pose, held.pelvis_rotation, held.pelvis_offset, tracks, last_blend.held_share,
                 buffer);
  return finish_blend(buffer, tracks, out);
}

void MotionEngine::State::compose_output(float dt) {
  float duck = 0;
  if (options.posture_layer) {
    const auto value = [&](int d) { return smoothed[static_cast<int>(kPostureParameters[d])]; };
    const float tilt = current.layer[0] * std::clamp(value(0), -kMaxLeanDegrees, kMaxLeanDegrees);
    const float bend = current.layer[1] * std::clamp(value(1), -kMaxLeanDegrees, kMaxLeanDegrees);
    duck = current.layer[2] * std::clamp(value(2), 0.0f, kMaxDuckFraction * pelvis_height);
    lean_spine(spine, current.pelvis_rotation, tilt, bend, pose);
  }
  place_pelvis(duck);
  forward_kinematics(set->skeleton, pose, root_parent, world);
  for (int f = 0; f < 2; ++f) contacts[f] = current.contact[f] >= 0.5f;
  plant_feet(duck, dt);
}

// The pelvis at the blended offset in the engine's character frame, on the
// ground under it, lowered by `duck`; its local transform follows from the
// joints above it, which are fixed.
void MotionEngine::State::place_pelvis(float duck) {
  for (size_t k = 0; k + 1 < root_chain.size(); ++k) {
    pose.rotations[root_chain[k]] = above_pelvis_rotation[k];
    pose.translations[root_chain[k]] = above_pelvis_translation[k];
  }
  Eigen::Vector3f offset = current.pelvis_offset;
  offset.y() += ground(frame.ground_position.x(), frame.ground_position.y()) - duck;
  // The frame's yaw about +Y: its quaternion from the half-angle, and by the
  // double-angle formulas the rotation of the offset into the world.
  const float sin_half = std::sin(frame.yaw / 2), cos_half = std::cos(frame.yaw / 2);
  const float c = cos_half * cos_half - sin_half * sin_half, s = 2 * sin_half * cos_half;
  const Eigen::Vector3f world_position(frame.ground_position.x() + c * offset.x() + s * offset.z(),
                                       offset.y(),
                                       frame.ground_position.y() - s * offset.x() + c * offset.z());
  const Eigen::Quaternionf yaw(cos_half, 0, sin_half, 0);
  pose.rotations[set->pelvis] =
      (pelvis_parent_inverse_rotation * yaw * current.pelvis_rotation).normalized();
  pose.translations[set->pelvis] = pelvis_parent_inverse * world_position;
}

MotionEngine::MotionEngine(const MotionSet& set, const EngineOptions& options)
    : state_(std::make_unique<State>(set, options)) {}
MotionEngine::~MotionEngine() = default;
MotionEngine::MotionEngine(MotionEngine&&) noexcept = default;
MotionEngine& MotionEngine::operator=(MotionEngine&&) noexcept = default;

void MotionEngine::set_parameters(const ParameterValues& values) {
  State& s = *state_;
  for (int k = 0; k < kParameterCount; ++k) {
    s.params[k] = sanitised(values[k], s.params[k]);
    if (s.time == 0) s.smoothed[k] = s.params[k];
  }
  if (s.time == 0) s.weights_settled = false;
}

void MotionEngine::set_options(const EngineOptions& options) {
  state_->options = options;
}

void MotionEngine::place(const CharacterFrame& frame) {
  State& s = *state_;
  if (!frame.ground_position.allFinite() || !std::isfinite(frame.yaw)) return;
  s.frame.ground_position = frame.ground_position;
  s.frame.yaw = std::remainder(frame.yaw, 2 * std::numbers::pi_v<float>);
  s.locks = {};
  s.blend_pose();  // compose_output changes the blended pose
  s.compose_output(0);
}

PENMIME_CPU_CLONES void MotionEngine::advance(float dt) {
  State& s = *state_;
  if (!(dt > 0)) dt = 0;  // negative or NaN: no time passes
  s.event_count = 0;
  const float tau = s.options.posture_smoothing;
  const float a = tau > 0 ? 1 - std::exp(-dt / tau) : 1.0f;
  for (int k = 0; k < kParameterCount; ++k) s.smoothed[k] += a * (s.params[k] - s.smoothed[k]);
  s.requests.expire_jump(s.time);
  // Standing has no step to finish: it hands over at once, the transition
  // window blending from the held posture.
  if (s.requests.any() && s.module->kind == ModuleKind::standing)
    s.start(s.next_module(), -1, s.time);
  s.update_weights(dt);
  s.step_time(dt);
  if (is_turn(s.module->kind) && s.turn_done()) s.start(s.after_turn(), -1, s.time);
  s.time += dt;
  s.blend_pose();
  s.compose_output(dt);
}

const Pose& MotionEngine::local_pose() const {
  return state_->pose;
}
std::span<const Eigen::Affine3f> MotionEngine::world_transforms() const {
  return state_->world;
}
CharacterFrame MotionEngine::character_frame() const {
  return state_->frame;
}
ModuleKind MotionEngine::module() const {
  return state_->module->kind;
}
// The examples' mean time over their mean duration: it grows with g whatever
// the weights, and evenly in time (unlike g, whose segments may be empty).
float MotionEngine::phase() const {
  const State& s = *state_;
  float t = 0, duration = 0;
  for (const Example& e : s.module->examples) {
    t += example_time(e, s.g);
    duration += static_cast<float>(e.motion.duration());
  }
  return duration > 0 ? std::clamp(t / duration, 0.0f, std::nextafter(1.0f, 0.0f)) : 0.0f;
}
std::span<const float> MotionEngine::weights() const {
  return {state_->weights.data(), state_->module->examples.size()};
}
std::array<bool, 2> MotionEngine::contacts() const {
  return state_->contacts;
}
const ParameterValues& MotionEngine::parameters() const {
  return state_->params;
}
std::span<const MotionEvent> MotionEngine::events() const {
  return {state_->events.data(), static_cast<size_t>(state_->event_count)};
}
float MotionEngine::time() const {
  return state_->time;
}

}  // namespace penmime
