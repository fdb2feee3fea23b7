#pragma once
// Root decomposition (DESIGN §2): the pelvis's world transform split into a
// ground-projected character frame (position on the ground plane + yaw of the
// facing direction) and the pelvis offset relative to that frame.

#include <Eigen/Geometry>
#include <algorithm>

namespace penmime {

struct CharacterFrame {
  Eigen::Vector2f ground_position = Eigen::Vector2f::Zero();  // world (x, z)
  float yaw = 0.0f;  // radians about +Y; 0 faces +Z, +pi/2 faces +X

  Eigen::Vector3f facing() const;
  // The frame as a world transform (translation on y = 0, rotation about +Y).
  Eigen::Affine3f to_world() const;
};

// An example's root at one time: its character frame and the pelvis in it.
struct RootSample {
  CharacterFrame frame;
  Eigen::Vector2f facing = Eigen::Vector2f::UnitY();  // (sin, cos) of frame.yaw
  Eigen::Quaternionf pelvis_rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f pelvis_offset = Eigen::Vector3f::Zero();  // y: pelvis height above the ground
};

struct RootDecomposition {
  CharacterFrame frame;
  Eigen::Affine3f pelvis_in_frame;  // pelvis world transform expressed in the character frame
};

// atan(x) / x for x^2 in [0, 1] (Abramowitz & Stegun 4.4.47, |error of atan| < 1e-5),
// evaluated in Estrin's order so the products overlap. x2 below 1e-12 gives
// the same float as 0: it is raised to that, as x2 * x2 would otherwise be
// a denormal, a hundred cycles each (joints that barely move).
inline float atan_over_x(float x2) {
  x2 = std::max(x2, 1e-12f);
  const float x4 = x2 * x2;
  return (0.9998660f - 0.3302995f * x2) + x4 * ((0.1801410f - 0.0851330f * x2) + x4 * 0.0208351f);
}

// Yaw of a horizontal direction (its y component is ignored), within 2e-5
// rad: atan2 by atan_over_x on the octant's ratio (libm's atan2f was a tenth
// of a figure update).
float yaw_of(const Eigen::Vector3f& direction);

// The character frame under a pelvis at `pelvis_position` (world) whose
// facing points along `facing` (world; its y is ignored): the ground
// position and yaw every root decomposition takes.
CharacterFrame frame_under(const Eigen::Vector3f& pelvis_position, const Eigen::Vector3f& facing);

// Splits the pelvis world transform. `facing_in_pelvis` is the direction, in
// the pelvis's local space, that points where the figure faces.
RootDecomposition decompose_root(const Eigen::Affine3f& pelvis_world,
                                 const Eigen::Vector3f& facing_in_pelvis);

}  // namespace penmime
