#pragma once
// What an importer returns: the clips of one file plus, for glTF, the skinned
// mesh the editor previews. Everything here is in the file's own units and
// axes until `normalise_asset` (world_frame.h) converts it.

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <cstdint>
#include <string>
#include <vector>

#include "penmime/clip.h"

namespace penmime {

enum class SourceFormat { bvh, gltf };

// One triangle mesh, skinned to the asset's skeleton or rigidly attached to one joint.
struct MeshPrimitive {
  std::string name;
  std::vector<Eigen::Vector3f> positions;
  std::vector<Eigen::Vector3f> normals;               // empty when the file has none
  std::vector<uint32_t> indices;                      // triangles
  std::vector<Eigen::Matrix<uint16_t, 4, 1>> joints;  // skeleton joint indices; empty when rigid
  std::vector<Eigen::Vector4f> weights;               // empty when rigid
  int rigid_joint = -1;  // for an unskinned mesh: skeleton joint it follows, -1 for none
  Eigen::Affine3f bind =
      Eigen::Affine3f::Identity();  // mesh node transform relative to rigid_joint
                                    // (or to the world when rigid_joint < 0)
};

struct Asset {
  std::string path;
  SourceFormat format = SourceFormat::bvh;
  uint64_t content_hash = 0;  // FNV-1a 64 of the file's bytes
  std::vector<Clip> clips;    // all share one skeleton
  // Skinning data (glTF only): one inverse bind matrix per skeleton joint.
  std::vector<Eigen::Matrix4f> inverse_bind_matrices;
  std::vector<MeshPrimitive> meshes;

  const Skeleton& skeleton() const { return clips.front().skeleton; }
};

// FNV-1a, 64 bit, of a byte range: identifies a source file's content.
// Given the hash of the bytes before (`from`), it goes on from there.
inline constexpr uint64_t kContentHashStart = 0xcbf29ce484222325ull;
uint64_t content_hash(const void* data, size_t size, uint64_t from = kContentHashStart);

}  // namespace penmime
