#pragma once
// The figure's mesh as the editor previews it (DESIGN §3, §9): one triangle
// mesh skinned to the set's skeleton, every vertex bound to up to four joints
// (linear blend skinning: world = sum of weight * joint world * inverse bind).

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "penmime/pipeline/asset.h"

namespace penmime {

struct SkinnedMesh {
  std::vector<Eigen::Vector3f> positions;  // bind pose
  std::vector<Eigen::Vector3f> normals;    // one per position, unit length
  std::vector<Eigen::Matrix<uint16_t, 4, 1>> joints;
  std::vector<Eigen::Vector4f> weights;        // each sums to 1
  std::vector<uint32_t> indices;               // triangles
  std::vector<Eigen::Matrix4f> inverse_binds;  // one per skeleton joint

  size_t vertex_count() const { return positions.size(); }
  size_t triangle_count() const { return indices.size() / 3; }
};

// The asset's meshes merged into one skinned mesh: a rigid mesh becomes one
// bound with weight 1 to its joint (a mesh on no joint, which would not move
// with the figure, is left out); missing normals are computed from the
// triangles. nullopt when the asset has no skin or no mesh on the skeleton.
// Call it on a normalised asset (apply_world_frame) so that it matches the clips.
std::optional<SkinnedMesh> skinned_mesh(const Asset& asset);

// The corners of the box around the mesh posed by `world` (one transform per
// joint), skinned on the CPU: what the camera frames.
std::vector<Eigen::Vector3f> posed_bounds(const SkinnedMesh& mesh,
                                          const std::vector<Eigen::Affine3f>& world);

// Why `mesh` cannot be drawn on a skeleton of `joint_count` joints (a joint
// index out of range, a wrong BLOB size), or "" when it can.
std::string skinned_mesh_problem(const SkinnedMesh& mesh, int joint_count);

}  // namespace penmime
