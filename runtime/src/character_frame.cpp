#include "penmime/character_frame.h"

#include <cmath>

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
  return std::atan2(direction.x(), direction.z());
}

RootDecomposition decompose_root(const Eigen::Affine3f& pelvis_world,
                                 const Eigen::Vector3f& facing_in_pelvis) {
  RootDecomposition out;
  const Eigen::Vector3f p = pelvis_world.translation();
  out.frame.ground_position = {p.x(), p.z()};
  out.frame.yaw = yaw_of(pelvis_world.linear() * facing_in_pelvis);
  out.pelvis_in_frame = out.frame.to_world().inverse(Eigen::Isometry) * pelvis_world;
  return out;
}

}  // namespace penmime
