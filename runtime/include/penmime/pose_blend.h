#pragma once
// Blending the examples of a module (DESIGN §6): each example sampled at its
// own warped time, the rotations of every joint blended in the tangent space
// of a reference rotation (log map, weighted sum, exp back: the exp-map blend
// of Park et al.), the pelvis in the character frame.
//
// The reference of a joint is fixed per module: the mean of its rotations
// over the module's examples. Each example's rotations are then a fixed
// track of tangents (log maps about the reference), computed once (by the
// package writer, or when a set is assembled), and an update reads and sums
// them like translations: no log map per example and joint. Against the weighted
// spherical mean (the blend about its own result, what the engine did
// before) it differs by 0.003° at the median and 1.3° at most on the shared
// Bandai data (400 random parameter points, margin included), 0.4° at most
// on the studio set; motion_engine_test bounds it.
// The pelvis in the character frame is blended the same way, about a
// reference of its own (BlendTracks::pelvis_reference), and the root's
// motion from the root path of each example (ExampleFrame).

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <span>
#include <vector>

#include "penmime/character_frame.h"
#include "penmime/clip.h"
#include "penmime/motion_set.h"
#include "penmime/pose.h"

namespace penmime {

// Where time t falls in a clip: between frames `frame` and `frame + 1`, at u.
struct FrameSample {
  int frame = 0;
  float u = 0;
};
// An example in an update's blend: which of its module's, at what weight,
// and where in its clip.
struct ActiveExample {
  int example = 0;
  float weight = 0;
  FrameSample at;
};
// Inline: an update calls it three times per example.
inline FrameSample locate_frame(const Clip& clip, float t) {
  if (clip.frame_count <= 1) return {0, 0};
  const float position =
      std::clamp(t / static_cast<float>(clip.frame_time), 0.0f, float(clip.frame_count - 1));
  const int frame = std::min(static_cast<int>(position), clip.frame_count - 2);
  return {frame, position - frame};
}
// The frame after s's (s's own in a clip of one frame).
inline int next_frame(const Clip& clip, FrameSample s) {
  return std::min(s.frame + 1, clip.frame_count - 1);
}

// The joints from the skeleton's root down to the set's pelvis (the pelvis last).
std::vector<int> root_chain(const MotionSet& set);

// An example's root at one of its frames: what prepare_blending puts in the
// root tracks. `chain` as root_chain gives it. The clip's root_parent must be
// rigid (importers bake any scale into the joints); `parent_rotation` is its
// rotation.
RootSample frame_root(const Clip& clip, const Eigen::Quaternionf& parent_rotation,
                      std::span<const int> chain, const Eigen::Vector3f& facing_in_pelvis,
                      int frame);

// Displacement from `a` to `b` in a's frame: (lateral x, forward z) and yaw change.
struct RootStep {
  Eigen::Vector2f offset = Eigen::Vector2f::Zero();  // (x, z) in a's character frame
  float yaw = 0;                                     // radians, wrapped to (-pi, pi]
};
RootStep root_step(const RootSample& a, const RootSample& b);

// Log map of the rotation (w, v) (half-angle times axis; any norm, either sign):
// atan2(|v|, |w|) * sign(w) * v / |v|.
inline Eigen::Vector3f log_map(float w, const Eigen::Vector3f& v) {
  const float s2 = v.squaredNorm(), w2 = w * w;
  if (s2 <= w2) return atan_over_x(s2 / w2) / w * v;  // half-angle up to 45°
  const float s = std::sqrt(s2), w_over_s = std::abs(w) / s;
  return std::copysign((1.5707963f - w_over_s * atan_over_x(w_over_s * w_over_s)) / s, w) * v;
}
Eigen::Quaternionf exp_map(const Eigen::Vector3f& half_angle_axis);

// log_map of reference^-1 q: q in the tangent space at `reference`.
inline Eigen::Vector3f tangent_at(const Eigen::Quaternionf& reference,
                                  const Eigen::Quaternionf& q) {
  const Eigen::Quaternionf d = reference.conjugate() * q;
  return log_map(d.w(), d.vec());
}

// Fills tracks.pelvis_reference, tracks.frames and the rows after their
// joint tangents from tracks.roots (after make_blend_tracks computes them or
// a package reader reads them, the rows sized), and from the contacts and
// clips of m's examples (m is the module of the tracks).
void derive_example_frames(const Module& m, BlendTracks& tracks);

// An example's root displacement from time t0 to t1 (t0 <= t1) in its
// character frame at t0: as root_step of the root samples at t0 and t1, from
// the frames' root path interpolated linearly.
RootStep root_step_between(const Clip& clip, const std::vector<ExampleFrame>& frames,
                           FrameSample t0, FrameSample t1);

// Module m's blend tracks, computed from its examples (m belongs to `set`;
// empty when an example's skeleton is not the set's).
BlendTracks make_blend_tracks(const MotionSet& set, const Module& m);
// Fills each module's blend_tracks from its examples (after loading or
// assembling a set, and after changing its examples); MotionEngine needs them.
void prepare_blending(MotionSet& set);

// Running weighted sums of the blend rows of a module's examples (the
// module's BlendRowLayout), and of whole postures; the weights of everything
// added between two finish_blend() calls must sum to 1.
struct BlendBuffer {
  std::vector<float> sums;  // one row, as long as the longest of the set's modules
  // Per joint: the translations of the postures added (their fixed joints
  // may sit elsewhere than the module's), when posture_weight > 0.
  std::vector<Eigen::Vector3f> translations;
  float posture_weight = 0;
  float track_weight = 0;  // of the examples added: their fixed translations count at the end

  // Sized for the blends of any of `set`'s modules.
  void resize(const MotionSet& set);
};

// Adds example `example` of `m` at `at` (frames interpolated linearly:
// adjacent frames are close).
void add_to_blend(const Module& m, int example, FrameSample at, float weight, BlendBuffer& buffer);
// The same for every one of `examples` in one call (an update's: the
// module's tracks are looked up once).
void add_to_blend(const Module& m, std::span<const ActiveExample> examples, BlendBuffer& buffer);
// Adds a posture (a transition's held one): its log maps about the references
// of `tracks`, and its pelvis in the character frame.
void add_to_blend(const Pose& pose, const Eigen::Quaternionf& pelvis_rotation,
                  const Eigen::Vector3f& pelvis_offset, const BlendTracks& tracks, float weight,
                  BlendBuffer& buffer);

// The blended pelvis in the character frame.
struct PelvisBlend {
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f offset = Eigen::Vector3f::Zero();  // y: height above the ground
};
// Writes the blend, reference_j * exp(tangent_j) per joint, returns the
// pelvis's, and empties the buffer; `tracks` are those of the module the
// examples came from.
PelvisBlend finish_blend(BlendBuffer& buffer, const BlendTracks& tracks, Pose& out);

// One joint's exp-map blend of n rotations about `reference` with the exact
// log map (std::atan2): what the blend tracks are checked against.
Eigen::Quaternionf blend_rotations_exact(std::span<const Eigen::Quaternionf> q,
                                         const float* weights, const Eigen::Quaternionf& reference);

}  // namespace penmime
