#pragma once
// Root decomposition (DESIGN §2): the pelvis's world transform split into a
// ground-projected character frame (position on the ground plane + yaw of the
// facing direction) and the pelvis offset relative to that frame.

#include <Eigen/Geometry>

namespace penmime {

struct CharacterFrame {
  Eigen::Vector2f ground_position = Eigen::Vector2f::Zero();  // world (x, z)
  float yaw = 0.0f;  // radians about +Y; 0 faces +Z, +pi/2 faces +X

  Eigen::Vector3f facing() const;
  // The frame as a world transform (translation on y = 0, rotation about +Y).
  Eigen::Affine3f to_world() const;
};

struct RootDecomposition {
  CharacterFrame frame;
  Eigen::Affine3f pelvis_in_frame;  // pelvis world transform expressed in the character frame
};

// Yaw of a horizontal direction (its y component is ignored).
float yaw_of(const Eigen::Vector3f& direction);

// Splits the pelvis world transform. `facing_in_pelvis` is the direction, in
// the pelvis's local space, that points where the figure faces.
RootDecomposition decompose_root(const Eigen::Affine3f& pelvis_world,
                                 const Eigen::Vector3f& facing_in_pelvis);

}  // namespace penmime
