#include "penmime/pose_blend.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace penmime {
namespace {

// (1 - u) a + u b with b on a's hemisphere.
Eigen::Quaternionf lerp_aligned(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b, float u) {
  const float s = a.coeffs().dot(b.coeffs()) < 0 ? -u : u;
  return Eigen::Quaternionf(Eigen::Vector4f((1 - u) * a.coeffs() + s * b.coeffs()));
}

}  // namespace

FrameSample locate_frame(const Clip& clip, float t) {
  if (clip.frame_count <= 1) return {0, 0};
  const float position =
      std::clamp(t / static_cast<float>(clip.frame_time), 0.0f, float(clip.frame_count - 1));
  const int frame = std::min(static_cast<int>(position), clip.frame_count - 2);
  return {frame, position - frame};
}

RootSample sample_root(const Clip& clip, std::span<const int> chain,
                       const Eigen::Vector3f& facing_in_pelvis, float t) {
  const FrameSample s = locate_frame(clip, t);
  const int next = std::min(s.frame + 1, clip.frame_count - 1);
  // The pelvis's world transform as a rotation and a position, down the chain.
  Eigen::Quaternionf rotation(clip.root_parent.linear());
  Eigen::Vector3f position = clip.root_parent.translation();
  for (int j : chain) {
    position +=
        rotation * ((1 - s.u) * clip.translation(s.frame, j) + s.u * clip.translation(next, j));
    rotation = rotation * lerp_aligned(clip.rotation(s.frame, j), clip.rotation(next, j), s.u);
  }
  rotation.normalize();
  // decompose_root, written for this case: the frame sits under the pelvis,
  // so the pelvis is straight above it.
  RootSample out;
  out.frame.ground_position = {position.x(), position.z()};
  out.frame.yaw = yaw_of(rotation * facing_in_pelvis);
  const float half = 0.5f * out.frame.yaw;
  const Eigen::Quaternionf unyaw(std::cos(half), 0, -std::sin(half), 0);
  out.pelvis_rotation = unyaw * rotation;
  out.pelvis_offset = {0, position.y(), 0};
  return out;
}

RootStep root_step(const CharacterFrame& a, const CharacterFrame& b) {
  const Eigen::Vector2f d = b.ground_position - a.ground_position;  // world (x, z)
  const float c = std::cos(a.yaw), s = std::sin(a.yaw);
  // World (x, z) = x * (cos, -sin) + z * (sin, cos) for frame-local (x, z).
  RootStep out;
  out.offset = {c * d.x() - s * d.y(), s * d.x() + c * d.y()};
  out.yaw = std::remainder(b.yaw - a.yaw, 2 * std::numbers::pi_v<float>);
  return out;
}

Eigen::Quaternionf exp_map(const Eigen::Vector3f& v) {
  const float angle = v.norm();
  if (angle < 1e-8f) return Eigen::Quaternionf(1, v.x(), v.y(), v.z()).normalized();
  const Eigen::Vector3f axis = std::sin(angle) / angle * v;
  return {std::cos(angle), axis.x(), axis.y(), axis.z()};
}

void BlendBuffer::resize(int joints) {
  rotations.assign(joints, RotationBlend{});
  translations.assign(joints, Eigen::Vector3f::Zero());
}

void add_to_blend(const Clip& clip, float t, float weight, BlendBuffer& buffer) {
  const FrameSample s = locate_frame(clip, t);
  const int joints = clip.joint_count();
  const int next = std::min(s.frame + 1, clip.frame_count - 1);
  const Eigen::Quaternionf* qa = &clip.rotations[static_cast<size_t>(s.frame) * joints];
  const Eigen::Quaternionf* qb = &clip.rotations[static_cast<size_t>(next) * joints];
  const Eigen::Vector3f* pa = &clip.translations[static_cast<size_t>(s.frame) * joints];
  const Eigen::Vector3f* pb = &clip.translations[static_cast<size_t>(next) * joints];
  for (int j = 0; j < joints; ++j) {
    buffer.rotations[j].add(lerp_aligned(qa[j], qb[j], s.u), weight);
    buffer.translations[j] += weight * ((1 - s.u) * pa[j] + s.u * pb[j]);
  }
}

void add_to_blend(const Pose& pose, float weight, BlendBuffer& buffer) {
  for (int j = 0; j < pose.joint_count(); ++j) {
    buffer.rotations[j].add(pose.rotations[j], weight);
    buffer.translations[j] += weight * pose.translations[j];
  }
}

void finish_blend(BlendBuffer& buffer, Pose& out) {
  for (size_t j = 0; j < buffer.rotations.size(); ++j) {
    buffer.rotations[j].restart();
    out.rotations[j] = buffer.rotations[j].reference;
    out.translations[j] = buffer.translations[j];
    buffer.translations[j].setZero();
  }
}

Eigen::Quaternionf blend_rotations(std::span<const Eigen::Quaternionf> q, const float* weights,
                                   const Eigen::Quaternionf& reference) {
  RotationBlend blend{reference};
  for (size_t i = 0; i < q.size(); ++i) blend.add(q[i], weights[i]);
  return blend.result();
}

Eigen::Quaternionf blend_rotations_exact(std::span<const Eigen::Quaternionf> q,
                                         const float* weights,
                                         const Eigen::Quaternionf& reference) {
  Eigen::Vector3f tangent = Eigen::Vector3f::Zero();
  for (size_t i = 0; i < q.size(); ++i) {
    Eigen::Quaternionf d = reference.conjugate() * q[i];
    if (d.w() < 0) d.coeffs() = -d.coeffs();
    const float s = d.vec().norm();
    if (s > 1e-9f) tangent += weights[i] * std::atan2(s, d.w()) / s * d.vec();
  }
  return (reference * exp_map(tangent)).normalized();
}

}  // namespace penmime
