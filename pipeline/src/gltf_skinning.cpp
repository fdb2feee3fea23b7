// The skinned meshes of a glTF: geometry, joints and weights mapped onto the
// skeleton, and the inverse bind matrices.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "gltf_reader_parts.h"
#include "penmime/input_limits.h"

namespace penmime::gltf {

// One matrix per skeleton joint, in skeleton order; identity where the file has none.
std::vector<Eigen::Matrix4f> inverse_bind_matrices(const tinygltf::Model& model,
                                                   const SkeletonLayout& layout) {
  std::vector<Eigen::Matrix4f> out(layout.nodes.size(), Eigen::Matrix4f::Identity());
  const tinygltf::Skin& skin = model.skins[0];
  if (skin.inverseBindMatrices < 0) return out;
  const std::vector<float> m =
      read_floats(model, skin.inverseBindMatrices, kMatrices, "skin 0 inverseBindMatrices");
  if (m.size() / 16 != skin.joints.size())
    fail("skin 0 has " + std::to_string(m.size() / 16) + " inverse bind matrices for " +
         std::to_string(skin.joints.size()) + " joints");
  for (size_t k = 0; k < skin.joints.size(); ++k)
    out[layout.joint_of_node[skin.joints[k]]] = Eigen::Matrix4f::Map(m.data() + 16 * k);
  return out;
}
namespace {

// Skeleton joint of each joint of `skin`, or nullopt when the skin moves nodes
// outside the skeleton (a second figure in the file).
std::optional<std::vector<uint16_t>> skin_to_skeleton(const tinygltf::Model& model, int skin,
                                                      const SkeletonLayout& layout) {
  check_skin_joints(model, skin);
  std::vector<uint16_t> map;
  for (int node : model.skins[skin].joints) {
    if (layout.joint_of_node[node] < 0) return std::nullopt;
    map.push_back(static_cast<uint16_t>(layout.joint_of_node[node]));
  }
  return map;
}

int attribute(const tinygltf::Primitive& primitive, const char* name) {
  const auto it = primitive.attributes.find(name);
  return it == primitive.attributes.end() ? -1 : it->second;
}

template <int N>
std::vector<Eigen::Matrix<float, N, 1>> as_vectors(const std::vector<float>& floats) {
  std::vector<Eigen::Matrix<float, N, 1>> out(floats.size() / N);
  for (size_t i = 0; i < out.size(); ++i)
    out[i] = Eigen::Matrix<float, N, 1>::Map(floats.data() + N * i);
  return out;
}

void check_vertex_count(size_t count, size_t vertices, const std::string& what) {
  if (count != vertices)
    fail(what + " has " + std::to_string(count) + " elements for " + std::to_string(vertices) +
         " vertices");
}

// Where a primitive's arrays come from: its accessors, or the Draco
// bitstream that replaces them.
struct PrimitiveArrays {
  const tinygltf::Model& model;
  const tinygltf::Primitive& primitive;
  DracoMeshPtr draco;

  std::vector<float> floats(const char* name, const AccessorRule& rule,
                            const std::string& role) const {
    return draco ? draco_floats(*draco, model, primitive, name, rule, role)
                 : read_floats(model, attribute(primitive, name), rule, role);
  }
  std::vector<uint32_t> uints(const char* name, const AccessorRule& rule,
                              const std::string& role) const {
    return draco ? draco_uints(*draco, model, primitive, name, rule, role)
                 : read_uints(model, attribute(primitive, name), rule, role);
  }
};

std::vector<uint32_t> triangle_indices(const PrimitiveArrays& arrays, size_t vertices,
                                       const std::string& where) {
  std::vector<uint32_t> indices;
  if (arrays.draco) {
    indices = draco_indices(*arrays.draco, arrays.model, arrays.primitive, where + " indices");
  } else if (arrays.primitive.indices >= 0) {
    indices = read_uints(arrays.model, arrays.primitive.indices, kIndices, where + " indices");
  } else {  // non-indexed geometry: every three vertices make a triangle
    indices.resize(vertices);
    std::iota(indices.begin(), indices.end(), 0u);
  }
  if (indices.size() % 3 != 0)
    fail(where + ": " + std::to_string(indices.size()) + " indices do not make whole triangles");
  for (uint32_t i : indices)
    if (i >= vertices)
      fail(where + ": index " + std::to_string(i) + " is out of range of its " +
           std::to_string(vertices) + " vertices");
  return indices;
}

MeshPrimitive read_geometry(const PrimitiveArrays& arrays, const std::string& where) {
  MeshPrimitive out;
  if (attribute(arrays.primitive, "POSITION") < 0) fail(where + " has no POSITION attribute");
  out.positions = as_vectors<3>(arrays.floats("POSITION", kPositions, where + " POSITION"));
  if (attribute(arrays.primitive, "NORMAL") >= 0) {
    out.normals = as_vectors<3>(arrays.floats("NORMAL", kNormals, where + " NORMAL"));
    check_vertex_count(out.normals.size(), out.positions.size(), where + " NORMAL");
  }
  out.indices = triangle_indices(arrays, out.positions.size(), where);
  return out;
}

// JOINTS_0 as skeleton joints and WEIGHTS_0 as floats summing to 1.
void read_skinning(const PrimitiveArrays& arrays, const std::vector<uint16_t>& skin_map,
                   const std::string& where, MeshPrimitive& mesh) {
  if (attribute(arrays.primitive, "WEIGHTS_0") < 0) fail(where + " has JOINTS_0 but no WEIGHTS_0");
  const std::vector<uint32_t> joints = arrays.uints("JOINTS_0", kJoints, where + " JOINTS_0");
  mesh.weights = as_vectors<4>(arrays.floats("WEIGHTS_0", kWeights, where + " WEIGHTS_0"));
  check_vertex_count(joints.size() / 4, mesh.positions.size(), where + " JOINTS_0");
  check_vertex_count(mesh.weights.size(), mesh.positions.size(), where + " WEIGHTS_0");
  mesh.joints.resize(mesh.positions.size());
  for (size_t i = 0; i < joints.size(); ++i) {
    if (joints[i] >= skin_map.size())
      fail(where + ": JOINTS_0 names joint " + std::to_string(joints[i]) + " of a skin with " +
           std::to_string(skin_map.size()));
    mesh.joints[i / 4][i % 4] = skin_map[joints[i]];
  }
  for (Eigen::Vector4f& w : mesh.weights)  // quantised weights do not sum to exactly 1
    if (const float sum = w.sum(); sum > 0) w /= sum;
}

// A mesh that moves with the nearest joint at or above its node.
void attach_rigid(const tinygltf::Model& model, const std::vector<int>& parent,
                  const SkeletonLayout& layout, int node, MeshPrimitive& mesh) {
  const int joint_node = layout.joint_of_node[node] >= 0
                             ? node
                             : nearest_joint_ancestor(parent, layout.joint_of_node, node);
  mesh.rigid_joint = joint_node < 0 ? -1 : layout.joint_of_node[joint_node];
  mesh.bind = joint_node == node
                  ? Eigen::Affine3f::Identity()
                  : ancestors_transform(model, parent, node, joint_node) * node_local(model, node);
}

// `vertices` of all the meshes read so far, `where` the one that reached it.
void check_vertex_total(size_t vertices, const std::string& where) {
  if (vertices > kMaxMeshVertices)
    fail(where + ": the meshes of the nodes hold more than the limit of " +
         std::to_string(kMaxMeshVertices) + " vertices together (a mesh counts once per node)");
}

std::string primitive_name(const tinygltf::Model& model, int mesh, size_t primitive) {
  const tinygltf::Mesh& m = model.meshes[mesh];
  const std::string name = m.name.empty() ? "mesh" + std::to_string(mesh) : m.name;
  return m.primitives.size() > 1 ? name + "." + std::to_string(primitive) : name;
}
}  // namespace

// The triangle primitives of every mesh node (points and lines are not drawn).
std::vector<MeshPrimitive> read_meshes(const tinygltf::Model& model, const std::vector<int>& parent,
                                       const SkeletonLayout& layout) {
  // Before a byte is read, by the counts the POSITION accessors declare (a
  // Draco one's is a hint), then by the vertices read.
  size_t declared = 0;
  for (const tinygltf::Node& n : model.nodes)
    if (n.mesh >= 0 && size_t(n.mesh) < model.meshes.size())
      for (const tinygltf::Primitive& primitive : model.meshes[n.mesh].primitives)
        if (const int position = attribute(primitive, "POSITION");
            primitive.mode == TINYGLTF_MODE_TRIANGLES && position >= 0 &&
            size_t(position) < model.accessors.size())
          declared += size_t(model.accessors[position].count);
  check_vertex_total(declared, "meshes");
  std::vector<MeshPrimitive> out;
  size_t vertices = 0;
  for (size_t node = 0; node < model.nodes.size(); ++node) {
    const tinygltf::Node& n = model.nodes[node];
    if (n.mesh < 0) continue;
    if (size_t(n.mesh) >= model.meshes.size())
      fail(node_label(model, int(node)) + " uses mesh " + std::to_string(n.mesh) +
           ", but the file has " + std::to_string(model.meshes.size()));
    if (n.skin >= 0 && size_t(n.skin) >= model.skins.size())
      fail(node_label(model, int(node)) + " uses skin " + std::to_string(n.skin) +
           ", but the file has " + std::to_string(model.skins.size()));
    const std::optional<std::vector<uint16_t>> skin_map =
        n.skin >= 0 ? skin_to_skeleton(model, n.skin, layout) : std::nullopt;
    if (n.skin >= 0 && !skin_map) continue;
    const std::vector<tinygltf::Primitive>& primitives = model.meshes[n.mesh].primitives;
    for (size_t p = 0; p < primitives.size(); ++p) {
      if (primitives[p].mode != TINYGLTF_MODE_TRIANGLES) continue;
      const std::string where =
          "mesh " + std::to_string(n.mesh) + " primitive " + std::to_string(p);
      const PrimitiveArrays arrays{model, primitives[p], decode_draco(model, primitives[p], where)};
      MeshPrimitive mesh = read_geometry(arrays, where);
      vertices += mesh.positions.size();
      check_vertex_total(vertices, where);
      mesh.name = primitive_name(model, n.mesh, p);
      if (skin_map && attribute(primitives[p], "JOINTS_0") >= 0)
        read_skinning(arrays, *skin_map, where, mesh);
      else
        attach_rigid(model, parent, layout, int(node), mesh);
      out.push_back(std::move(mesh));
    }
  }
  return out;
}

}  // namespace penmime::gltf
