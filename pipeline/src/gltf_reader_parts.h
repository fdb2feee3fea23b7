#pragma once
// The glTF reader's parts (gltf_reader.cpp is the entry), one file each:
// gltf_accessors.cpp reads accessor data, gltf_skeleton.cpp the node graph
// and the first skin's skeleton, gltf_animation.cpp the clips,
// gltf_skinning.cpp the skinned meshes. Every part refuses a file by fail():
// read_gltf turns the reason into ImportError("path: reason").

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <Eigen/Geometry>
#include <memory>
#include <span>
#include <stdexcept>
#include <string>
#include <vector>

#include "penmime/pipeline/asset.h"

namespace penmime::gltf {

// Why a file is refused, without the path (read_gltf adds it).
class Invalid : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] inline void fail(const std::string& reason) {
  throw Invalid(reason);
}

// Values whose |s - 1| stays below this are rounding noise of an unscaled joint
// (RobotExpressive's rest scales are 0.9999998 and alike).
inline constexpr float kUnitScaleTolerance = 1e-4f;

// ---------------------------------------------------------------- accessors

constexpr unsigned component_bit(int component_type) {
  return 1u << (component_type - TINYGLTF_COMPONENT_TYPE_BYTE);
}
inline constexpr unsigned kFloat = component_bit(TINYGLTF_COMPONENT_TYPE_FLOAT);
inline constexpr unsigned kByte = component_bit(TINYGLTF_COMPONENT_TYPE_BYTE);
inline constexpr unsigned kUByte = component_bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
inline constexpr unsigned kShort = component_bit(TINYGLTF_COMPONENT_TYPE_SHORT);
inline constexpr unsigned kUShort = component_bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
inline constexpr unsigned kUInt = component_bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);

// What the glTF specification allows for one kind of accessor.
struct AccessorRule {
  int type;                  // TINYGLTF_TYPE_*
  unsigned component_types;  // component_bit() set
};
inline constexpr AccessorRule kKeyTimes{TINYGLTF_TYPE_SCALAR, kFloat};
inline constexpr AccessorRule kVec3Values{TINYGLTF_TYPE_VEC3, kFloat};
inline constexpr AccessorRule kRotationValues{TINYGLTF_TYPE_VEC4,
                                              kFloat | kByte | kUByte | kShort | kUShort};
inline constexpr AccessorRule kPositions{TINYGLTF_TYPE_VEC3, kFloat};
inline constexpr AccessorRule kNormals{TINYGLTF_TYPE_VEC3, kFloat};
inline constexpr AccessorRule kJoints{TINYGLTF_TYPE_VEC4, kUByte | kUShort};
inline constexpr AccessorRule kWeights{TINYGLTF_TYPE_VEC4, kFloat | kUByte | kUShort};
inline constexpr AccessorRule kIndices{TINYGLTF_TYPE_SCALAR, kUByte | kUShort | kUInt};
inline constexpr AccessorRule kMatrices{TINYGLTF_TYPE_MAT4, kFloat};

// All components of all elements of accessor `index`, element after element,
// checked against `rule`; `role` names the accessor in messages.
std::vector<float> read_floats(const tinygltf::Model& model, int index, const AccessorRule& rule,
                               const std::string& role);
std::vector<uint32_t> read_uints(const tinygltf::Model& model, int index, const AccessorRule& rule,
                                 const std::string& role);
// Accessor `index`, checked to exist and to have a type and component type
// `rule` allows; read_floats and read_uints also need its bufferView.
const tinygltf::Accessor& typed_accessor(const tinygltf::Model& model, int index,
                                         const AccessorRule& rule, const std::string& role);
// The bytes of bufferView `index`, checked to lie inside its buffer.
std::span<const unsigned char> buffer_view_bytes(const tinygltf::Model& model, int index,
                                                 const std::string& role);

// ---------------------------------------------------------------- Draco

// A primitive's KHR_draco_mesh_compression bitstream, decoded by libdraco
// (gltf_draco.cpp): its attributes and indices replace the accessors, which
// keep only their types and counts.
class DracoMesh;
struct DracoMeshDeleter {
  void operator()(DracoMesh* mesh) const;
};
using DracoMeshPtr = std::unique_ptr<DracoMesh, DracoMeshDeleter>;

// tinygltf, built without Draco (as Debian's is), refuses an indices
// accessor without a bufferView, which a Draco primitive's is: its
// `indices` move into its KHR_draco_mesh_compression object before tinygltf
// parses the file, and draco_indices checks them there. True when a
// primitive needed it.
bool move_draco_indices(nlohmann::json& doc);

// The decoded mesh of `primitive`, or null when it is not Draco-compressed.
DracoMeshPtr decode_draco(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                          const std::string& where);
// Attribute `name` (POSITION, JOINTS_0, ...) per vertex, checked against
// `rule` and its accessor, as read_floats and read_uints read accessors.
std::vector<float> draco_floats(const DracoMesh& mesh, const tinygltf::Model& model,
                                const tinygltf::Primitive& primitive, const std::string& name,
                                const AccessorRule& rule, const std::string& role);
std::vector<uint32_t> draco_uints(const DracoMesh& mesh, const tinygltf::Model& model,
                                  const tinygltf::Primitive& primitive, const std::string& name,
                                  const AccessorRule& rule, const std::string& role);
// The triangles' vertex indices, three per face (as many as the primitive's
// indices accessor counts, when it has one).
std::vector<uint32_t> draco_indices(const DracoMesh& mesh, const tinygltf::Model& model,
                                    const tinygltf::Primitive& primitive, const std::string& role);

// ---------------------------------------------------------------- nodes and skeleton

struct Trs {
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f scale = Eigen::Vector3f::Ones();
};

// A rigid transform of in-between nodes, folded into a joint's local TRS.
struct Fold {
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();

  Trs apply(Trs trs) const {
    trs.translation = rotation * trs.translation + translation;
    trs.rotation = rotation * trs.rotation;
    return trs;
  }
};

// The first skin, as the skeleton of every clip.
struct SkeletonLayout {
  Skeleton skeleton;
  std::vector<int> nodes;          // skeleton joint -> node
  std::vector<int> joint_of_node;  // node -> skeleton joint, -1 for other nodes
  std::vector<Fold> folds;         // per joint: the nodes between it and its parent joint
  std::vector<Trs> rest;           // per joint: the node's own TRS (before its fold)
  Eigen::Affine3f root_parent = Eigen::Affine3f::Identity();
};

std::string node_label(const tinygltf::Model& model, int node);
Trs node_trs(const tinygltf::Model& model, int node);
Eigen::Affine3f node_local(const tinygltf::Model& model, int node);
// Each node's parent node, -1 for roots; refuses a node with two parents or a cycle.
std::vector<int> parent_nodes(const tinygltf::Model& model);
// Product of the local transforms of `node`'s ancestors, up to (not including) `stop`.
Eigen::Affine3f ancestors_transform(const tinygltf::Model& model, const std::vector<int>& parent,
                                    int node, int stop);
void check_skin_joints(const tinygltf::Model& model, int skin);
int nearest_joint_ancestor(const std::vector<int>& parent, const std::vector<int>& joint_of_node,
                           int node);
SkeletonLayout skeleton_layout(const tinygltf::Model& model, const std::vector<int>& parent);

// ---------------------------------------------------------------- animation and skinning

std::vector<Clip> read_clips(const tinygltf::Model& model, const SkeletonLayout& layout);
// One matrix per skeleton joint, in skeleton order; identity where the file has none.
std::vector<Eigen::Matrix4f> inverse_bind_matrices(const tinygltf::Model& model,
                                                   const SkeletonLayout& layout);
// The triangle primitives of every mesh node (points and lines are not drawn).
std::vector<MeshPrimitive> read_meshes(const tinygltf::Model& model, const std::vector<int>& parent,
                                       const SkeletonLayout& layout);

}  // namespace penmime::gltf
