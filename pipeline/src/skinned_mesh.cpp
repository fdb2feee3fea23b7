#include "penmime/pipeline/skinned_mesh.h"

#include <Eigen/Geometry>
#include <algorithm>

#include "penmime/input_limits.h"

namespace penmime {
namespace {

// Area-weighted vertex normals of a primitive's triangles.
std::vector<Eigen::Vector3f> triangle_normals(const MeshPrimitive& m) {
  std::vector<Eigen::Vector3f> out(m.positions.size(), Eigen::Vector3f::Zero());
  for (size_t t = 0; t + 2 < m.indices.size(); t += 3) {
    const uint32_t a = m.indices[t], b = m.indices[t + 1], c = m.indices[t + 2];
    const Eigen::Vector3f n =
        (m.positions[b] - m.positions[a]).cross(m.positions[c] - m.positions[a]);
    out[a] += n;
    out[b] += n;
    out[c] += n;
  }
  return out;
}

Eigen::Vector3f unit_or_up(const Eigen::Vector3f& n) {
  return n.norm() > 1e-12f ? Eigen::Vector3f(n.normalized()) : Eigen::Vector3f::UnitY();
}

}  // namespace

std::optional<SkinnedMesh> skinned_mesh(const Asset& asset) {
  if (asset.clips.empty()) return std::nullopt;
  const int joint_count = asset.skeleton().joint_count();
  if (asset.inverse_bind_matrices.size() != size_t(joint_count)) return std::nullopt;
  SkinnedMesh out;
  out.inverse_binds = asset.inverse_bind_matrices;
  for (const MeshPrimitive& m : asset.meshes) {
    const bool skinned = !m.joints.empty();
    if (!skinned && (m.rigid_joint < 0 || m.rigid_joint >= joint_count)) continue;
    const std::vector<Eigen::Vector3f> normals =
        m.normals.size() == m.positions.size() ? m.normals : triangle_normals(m);
    // A rigid mesh follows world(joint) * bind; skinned with weight 1 it follows
    // world(joint) * inverse_bind(joint) * p, so p is taken to the bind pose first.
    Eigen::Affine3f to_bind = Eigen::Affine3f::Identity();
    if (!skinned) to_bind = Eigen::Affine3f(out.inverse_binds[m.rigid_joint]).inverse() * m.bind;
    const Eigen::Matrix3f normal_matrix = to_bind.linear().inverse().transpose();
    const uint32_t first = static_cast<uint32_t>(out.positions.size());
    for (size_t v = 0; v < m.positions.size(); ++v) {
      out.positions.push_back(to_bind * m.positions[v]);
      out.normals.push_back(unit_or_up(normal_matrix * normals[v]));
      if (skinned) {
        out.joints.push_back(m.joints[v]);
        // A vertex with no weight (invalid glTF) follows its first joint.
        const bool weightless = m.weights[v].sum() <= 0;
        out.weights.push_back(weightless ? Eigen::Vector4f(1, 0, 0, 0) : m.weights[v]);
      } else {
        const uint16_t j = static_cast<uint16_t>(m.rigid_joint);
        out.joints.emplace_back(j, j, j, j);
        out.weights.emplace_back(1, 0, 0, 0);
      }
    }
    for (uint32_t i : m.indices) out.indices.push_back(first + i);
  }
  if (out.indices.empty()) return std::nullopt;
  return out;
}

std::vector<Eigen::Vector3f> posed_bounds(const SkinnedMesh& mesh,
                                          const std::vector<Eigen::Affine3f>& world) {
  if (world.size() != mesh.inverse_binds.size() || mesh.positions.empty()) return {};
  std::vector<Eigen::Matrix4f> skin(world.size());
  for (size_t j = 0; j < world.size(); ++j) skin[j] = world[j].matrix() * mesh.inverse_binds[j];
  Eigen::AlignedBox3f box;
  for (size_t v = 0; v < mesh.positions.size(); ++v) {
    Eigen::Vector4f p = Eigen::Vector4f::Zero();
    for (int k = 0; k < 4; ++k)
      p += mesh.weights[v][k] * (skin[mesh.joints[v][k]] * mesh.positions[v].homogeneous());
    box.extend(p.head<3>());
  }
  std::vector<Eigen::Vector3f> corners;
  for (int c = 0; c < 8; ++c) corners.push_back(box.corner(Eigen::AlignedBox3f::CornerType(c)));
  return corners;
}

std::string skinned_mesh_problem(const SkinnedMesh& mesh, int joint_count) {
  const size_t n = mesh.positions.size();
  if (mesh.normals.size() != n || mesh.joints.size() != n || mesh.weights.size() != n)
    return "per-vertex arrays of different lengths";
  if (mesh.indices.size() % 3 != 0) return "index count is no multiple of 3";
  for (uint32_t i : mesh.indices)
    if (i >= n)
      return "index " + std::to_string(i) + " past the " + std::to_string(n) + " vertices";
  if (mesh.inverse_binds.size() != size_t(joint_count))
    return std::to_string(mesh.inverse_binds.size()) + " inverse bind matrices for " +
           std::to_string(joint_count) + " joints";
  for (const auto& j : mesh.joints)
    for (int k = 0; k < 4; ++k)
      if (j[k] >= joint_count)
        return "joint index " + std::to_string(j[k]) + " past the " + std::to_string(joint_count) +
               " joints";
  // The viewport and the package take the values as they are.
  for (const Eigen::Vector3f& p : mesh.positions)
    if (!(p.array().abs() <= float(kMaxDistance)).all())  // false for NaN too
      return "a position that is not finite or beyond ±10000 m";
  const auto finite = [](const auto& values) {
    return std::all_of(values.begin(), values.end(), [](const auto& v) { return v.allFinite(); });
  };
  if (!finite(mesh.normals) || !finite(mesh.weights) || !finite(mesh.inverse_binds))
    return "a normal, weight or inverse bind matrix that is not finite";
  return "";
}

}  // namespace penmime
