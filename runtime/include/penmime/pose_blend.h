#pragma once
// Blending the examples of a module (DESIGN §6): each example sampled at its
// own warped time, the rotations of every joint blended in the tangent space
// of a reference rotation (log map, weighted sum, exp back: the exp-map blend
// of Park et al.), the pelvis in the character frame.
//
// The reference of each joint is its previous blended rotation: it moves
// continuously (the largest weight's rotation would jump when another example
// takes the lead), lies close to the new result, and blending about the
// result itself is the weighted spherical mean, so each frame is one step of
// its fixed-point iteration. A normalised quaternion sum, the cheap form
// DESIGN allows, strays up to 5° from that on the shared data where weights
// are negative (DESIGN allows 0.5°). The log map uses a polynomial arctangent
// (error < 1e-5 rad).

#include <Eigen/Geometry>
#include <cmath>
#include <span>
#include <vector>

#include "penmime/character_frame.h"
#include "penmime/clip.h"
#include "penmime/pose.h"

namespace penmime {

// Where time t falls in a clip: between frames `frame` and `frame + 1`, at u.
struct FrameSample {
  int frame = 0;
  float u = 0;
};
FrameSample locate_frame(const Clip& clip, float t);

// An example's root at one time: its character frame and the pelvis in it.
struct RootSample {
  CharacterFrame frame;
  Eigen::Vector2f facing = Eigen::Vector2f::UnitY();  // (sin, cos) of frame.yaw
  Eigen::Quaternionf pelvis_rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f pelvis_offset = Eigen::Vector3f::Zero();  // y: pelvis height above the ground
};

// `chain`: the joints from the root down to the pelvis (the pelvis last).
// The clip's root_parent must be rigid (importers bake any scale into the
// joints); `parent_rotation` is its rotation, converted once by the caller.
RootSample sample_root(const Clip& clip, const Eigen::Quaternionf& parent_rotation,
                       std::span<const int> chain, const Eigen::Vector3f& facing_in_pelvis,
                       float t);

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
inline Eigen::Vector3f log_map(const Eigen::Quaternionf& q) {
  return log_map(q.w(), q.vec());
}
Eigen::Quaternionf exp_map(const Eigen::Vector3f& half_angle_axis);

// One joint's accumulator: weight * log(reference^-1 q), hemisphere-aligned.
struct RotationBlend {
  Eigen::Quaternionf reference = Eigen::Quaternionf::Identity();
  Eigen::Vector3f tangent = Eigen::Vector3f::Zero();

  void add(const Eigen::Quaternionf& q, float weight) {
    // conj(reference) * q, written out: this runs for every joint of every example.
    const float aw = reference.w(), ax = -reference.x(), ay = -reference.y(), az = -reference.z();
    const float w = aw * q.w() - ax * q.x() - ay * q.y() - az * q.z();
    const Eigen::Vector3f v(aw * q.x() + ax * q.w() + ay * q.z() - az * q.y(),
                            aw * q.y() - ax * q.z() + ay * q.w() + az * q.x(),
                            aw * q.z() + ax * q.y() - ay * q.x() + az * q.w());
    tangent += weight * log_map(w, v);
  }
  Eigen::Quaternionf result() const { return (reference * exp_map(tangent)).normalized(); }
  // Starts the next blend about this one's result.
  void restart() {
    reference = result();
    tangent.setZero();
  }
};

// Four joints' RotationBlend side by side, one joint per lane: the blend of
// a pose runs on four joints at once (add_to_blend is most of an update).
struct RotationBlend4 {
  Eigen::Array4f x, y, z, w;  // references
  Eigen::Array4f tx, ty, tz;  // weighted tangent sums
};

// Running weighted sums of one pose per joint; the weights of everything
// added between two finish_blend() calls must sum to 1.
struct BlendBuffer {
  int joints = 0;
  std::vector<RotationBlend4> rotations;  // joint j in group j / 4, lane j % 4
  std::vector<Eigen::Vector3f> translations;

  void resize(int joints);
};

// Adds the example's pose at time t (frames interpolated linearly: adjacent
// frames are close, and the log map ignores the norm).
void add_to_blend(const Clip& clip, float t, float weight, BlendBuffer& buffer);
void add_to_blend(const Pose& pose, float weight, BlendBuffer& buffer);
// Writes the blend and restarts the buffer about it.
void finish_blend(BlendBuffer& buffer, Pose& out);

// One joint's blend of n rotations about `reference`, as the buffer does it.
Eigen::Quaternionf blend_rotations(std::span<const Eigen::Quaternionf> q, const float* weights,
                                   const Eigen::Quaternionf& reference);
// The same with the exact log map (std::atan2): what the fast one is checked against.
Eigen::Quaternionf blend_rotations_exact(std::span<const Eigen::Quaternionf> q,
                                         const float* weights, const Eigen::Quaternionf& reference);

}  // namespace penmime
