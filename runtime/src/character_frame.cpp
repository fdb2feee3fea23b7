#include "penmime/character_frame.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace penmime {

Eigen::Vector3f CharacterFrame::facing() const {
  return {std::sin(yaw), 0.0f, std::cos(yaw)};
}

Eigen::Affine3f CharacterFrame::to_world() const {
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  m.translate(Eigen::Vector3f(ground_position.x(), 0.0f, ground_position.y()));
  m.rotate(Eigen::AngleAxisf(yaw, Eigen::Vector3f::UnitY()));
  return m;
}

float yaw_of(const Eigen::Vector3f& direction) {
  const float x = direction.x(), z = direction.z(), ax = std::abs(x), az = std::abs(z);
  if (ax == 0 && az == 0) return std::atan2(x, z);  // atan2's signed zeros and pi
  // The angle from +z toward +x, first within the octant nearest the z axis.
  const float small = std::min(ax, az), large = std::max(ax, az), r = small / large;
  float angle = r * atan_over_x(r * r);
  if (ax > az) angle = std::numbers::pi_v<float> / 2 - angle;
  if (z < 0) angle = std::numbers::pi_v<float> - angle;
  return std::copysign(angle, x);
}

CharacterFrame frame_under(const Eigen::Vector3f& pelvis_position, const Eigen::Vector3f& facing) {
  CharacterFrame frame;
  frame.ground_position = {pelvis_position.x(), pelvis_position.z()};
  frame.yaw = yaw_of(facing);
  return frame;
}

RootDecomposition decompose_root(const Eigen::Affine3f& pelvis_world,
                                 const Eigen::Vector3f& facing_in_pelvis) {
  RootDecomposition out;
  out.frame = frame_under(pelvis_world.translation(), pelvis_world.linear() * facing_in_pelvis);
  out.pelvis_in_frame = out.frame.to_world().inverse(Eigen::Isometry) * pelvis_world;
  return out;
}

}  // namespace penmime
