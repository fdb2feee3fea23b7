// The node graph of a glTF and the first skin's skeleton: parents, local
// transforms, and the rigid in-between nodes folded into joints.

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
#include "penmime/name_rules.h"

namespace penmime::gltf {

std::string node_label(const tinygltf::Model& model, int node) {
  const std::string& name = model.nodes[node].name;
  return "node " + std::to_string(node) + (name.empty() ? "" : " '" + name + "'");
}
namespace {

// Numbers of one node property: absent, or exactly `size` finite values.
bool read_node_numbers(const std::vector<double>& values, size_t size, const char* property,
                       int node, float* out) {
  if (values.empty()) return false;
  if (values.size() != size)
    fail("node " + std::to_string(node) + ": " + property + " has " +
         std::to_string(values.size()) + " numbers, expected " + std::to_string(size));
  for (size_t i = 0; i < size; ++i) {
    if (!(std::abs(values[i]) <= std::numeric_limits<float>::max()))  // also false for NaN
      fail("node " + std::to_string(node) + ": " + property +
           " holds a NaN or a number out of range");
    out[i] = static_cast<float>(values[i]);
  }
  return true;
}

Eigen::Quaternionf unit_quaternion(const Eigen::Vector4f& xyzw, const std::string& what) {
  if (xyzw.squaredNorm() < 1e-12f) fail(what + " is a zero quaternion");
  return Eigen::Quaternionf(xyzw.w(), xyzw.x(), xyzw.y(), xyzw.z()).normalized();
}

Eigen::Affine3f node_matrix(const tinygltf::Model& model, int node) {
  Eigen::Matrix4f m;  // column-major, as glTF stores it
  read_node_numbers(model.nodes[node].matrix, 16, "matrix", node, m.data());
  if (!m.row(3).isApprox(Eigen::RowVector4f(0, 0, 0, 1)))
    fail("node " + std::to_string(node) + ": matrix is not affine (last row is not 0 0 0 1)");
  return Eigen::Affine3f(m);
}

// Splits a matrix into TRS for a joint's rest pose. A negative determinant
// becomes a negative x scale; shear, which TRS cannot hold, is dropped.
Trs decompose(const Eigen::Affine3f& m) {
  Trs trs;
  trs.translation = m.translation();
  Eigen::Matrix3f r = m.linear();
  for (int c = 0; c < 3; ++c) {
    trs.scale[c] = r.col(c).norm();
    if (trs.scale[c] > 0) r.col(c) /= trs.scale[c];
  }
  if (r.determinant() < 0) {
    trs.scale.x() = -trs.scale.x();
    r.col(0) = -r.col(0);
  }
  // A zero scale leaves no rotation to recover; the identity is as good as any.
  if (const Eigen::Quaternionf q(r); q.squaredNorm() > 1e-12f) trs.rotation = q.normalized();
  return trs;
}
}  // namespace

Trs node_trs(const tinygltf::Model& model, int node) {
  const tinygltf::Node& n = model.nodes[node];
  if (!n.matrix.empty()) return decompose(node_matrix(model, node));
  Trs trs;
  read_node_numbers(n.translation, 3, "translation", node, trs.translation.data());
  read_node_numbers(n.scale, 3, "scale", node, trs.scale.data());
  Eigen::Vector4f q;
  if (read_node_numbers(n.rotation, 4, "rotation", node, q.data()))
    trs.rotation = unit_quaternion(q, "node " + std::to_string(node) + ": rotation");
  return trs;
}
namespace {

Eigen::Affine3f to_affine(const Trs& trs) {
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  m.linear() = trs.rotation.toRotationMatrix() * trs.scale.asDiagonal();
  m.translation() = trs.translation;
  return m;
}
}  // namespace

// The node's local transform exactly as the file gives it (matrix or TRS).
Eigen::Affine3f node_local(const tinygltf::Model& model, int node) {
  return model.nodes[node].matrix.empty() ? to_affine(node_trs(model, node))
                                          : node_matrix(model, node);
}
namespace {

// With one parent per node, a cycle is a chain of parents that never ends.
void check_acyclic(const std::vector<int>& parent) {
  enum State : char { unvisited, on_path, rooted };
  std::vector<State> state(parent.size(), unvisited);
  for (size_t start = 0; start < parent.size(); ++start) {
    std::vector<int> path;
    int node = static_cast<int>(start);
    while (node >= 0 && state[node] == unvisited) {
      state[node] = on_path;
      path.push_back(node);
      node = parent[node];
    }
    if (node >= 0 && state[node] == on_path)
      fail("the node hierarchy has a cycle through node " + std::to_string(node));
    for (int n : path) state[n] = rooted;
  }
}
}  // namespace

// Parent node of every node (-1 for roots), after checking the children
// lists: indices in range, one parent per node, no cycles.
std::vector<int> parent_nodes(const tinygltf::Model& model) {
  const int count = static_cast<int>(model.nodes.size());
  std::vector<int> parent(count, -1);
  for (int node = 0; node < count; ++node)
    for (int child : model.nodes[node].children) {
      if (child < 0 || child >= count)
        fail("node " + std::to_string(node) + " lists child " + std::to_string(child) +
             ", but the file has " + std::to_string(count) + " nodes");
      if (parent[child] != -1)
        fail("node " + std::to_string(child) + " is listed as a child twice (by node " +
             std::to_string(parent[child]) + " and node " + std::to_string(node) + ")");
      parent[child] = node;
    }
  check_acyclic(parent);
  return parent;
}

// Product of the local transforms of `node`'s ancestors, up to (not including) `stop`.
Eigen::Affine3f ancestors_transform(const tinygltf::Model& model, const std::vector<int>& parent,
                                    int node, int stop) {
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  for (int a = parent[node]; a >= 0 && a != stop; a = parent[a]) m = node_local(model, a) * m;
  return m;
}

void check_skin_joints(const tinygltf::Model& model, int skin) {
  std::unordered_set<int> seen;
  const std::string name = "skin " + std::to_string(skin);
  if (model.skins[skin].joints.empty()) fail(name + " has no joints");
  for (int node : model.skins[skin].joints) {
    if (node < 0 || size_t(node) >= model.nodes.size())
      fail(name + " lists joint node " + std::to_string(node) + ", but the file has " +
           std::to_string(model.nodes.size()) + " nodes");
    if (!seen.insert(node).second) fail(name + " lists node " + std::to_string(node) + " twice");
  }
}

int nearest_joint_ancestor(const std::vector<int>& parent, const std::vector<int>& joint_of_node,
                           int node) {
  for (int a = parent[node]; a >= 0; a = parent[a])
    if (joint_of_node[a] >= 0) return a;
  return -1;
}
namespace {

std::string joint_node_name(const tinygltf::Model& model, int node) {
  const std::string& name = model.nodes[node].name;
  return name.empty() ? "node" + std::to_string(node) : name;
}

// Skin order, except that a joint listed before its parent is moved after it.
std::vector<int> parents_first(const std::vector<int>& skin_joints,
                               const std::vector<int>& joint_parent_node) {
  std::vector<int> order;
  std::unordered_set<int> placed;
  for (size_t k = 0; k < skin_joints.size(); ++k) {
    std::vector<int> chain;  // the joint and its not yet placed ancestor joints, bottom-up
    for (int node = skin_joints[k]; node >= 0 && !placed.count(node);
         node = joint_parent_node[node])
      chain.push_back(node);
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      order.push_back(*it);
      placed.insert(*it);
    }
  }
  return order;
}

int single_root(const tinygltf::Model& model, const std::vector<int>& skin_joints,
                const std::vector<int>& joint_parent_node) {
  std::vector<int> roots;
  for (int node : skin_joints)
    if (joint_parent_node[node] < 0) roots.push_back(node);
  if (roots.size() == 1) return roots.front();
  std::string names;
  for (int node : roots) names += (names.empty() ? "" : ", ") + joint_node_name(model, node);
  fail("skin 0 has " + std::to_string(roots.size()) + " top-level joints (" + names +
       "); a skeleton needs exactly one root");
}

bool is_rigid(const Eigen::Affine3f& m) {
  const Eigen::Matrix3f l = m.linear();
  return (l.transpose() * l - Eigen::Matrix3f::Identity()).cwiseAbs().maxCoeff() <
             kUnitScaleTolerance &&
         l.determinant() > 0;
}

Fold fold_between(const tinygltf::Model& model, const std::vector<int>& parent, int joint_node,
                  int parent_joint_node) {
  const Eigen::Affine3f m = ancestors_transform(model, parent, joint_node, parent_joint_node);
  if (!is_rigid(m))
    fail("the nodes between joints " + joint_node_name(model, parent_joint_node) + " and " +
         joint_node_name(model, joint_node) +
         " scale or shear; penmime folds only rigid in-between nodes into a joint");
  Fold fold;
  fold.rotation = Eigen::Quaternionf(m.linear()).normalized();
  fold.translation = m.translation();
  return fold;
}

// Node names, "node<index>" when unnamed, "_<index>" appended to repeats.
std::vector<std::string> unique_joint_names(const tinygltf::Model& model,
                                            const std::vector<int>& nodes) {
  std::vector<std::string> names;
  std::unordered_set<std::string> used;
  for (int node : nodes) {
    std::string name = joint_node_name(model, node);
    // Names reach terminals and JSON: text only, as in a BVH.
    if (const std::string problem = name_problem(name); !problem.empty())
      fail("node " + std::to_string(node) + "'s name " + problem);
    if (used.count(name)) name += "_" + std::to_string(node);
    used.insert(name);
    names.push_back(name);
  }
  return names;
}
}  // namespace

SkeletonLayout skeleton_layout(const tinygltf::Model& model, const std::vector<int>& parent) {
  if (model.skins.empty()) fail("the file has no skin, so there is no skeleton to import");
  check_skin_joints(model, 0);
  const std::vector<int>& skin_joints = model.skins[0].joints;
  if (skin_joints.size() > std::numeric_limits<uint16_t>::max())
    fail("skin 0 has " + std::to_string(skin_joints.size()) + " joints, more than 65535");
  SkeletonLayout layout;
  layout.joint_of_node.assign(model.nodes.size(), -1);
  for (int node : skin_joints) layout.joint_of_node[node] = 0;  // marks joints until numbered
  std::vector<int> joint_parent_node(model.nodes.size(), -1);
  for (int node : skin_joints)
    joint_parent_node[node] = nearest_joint_ancestor(parent, layout.joint_of_node, node);
  const int root = single_root(model, skin_joints, joint_parent_node);
  layout.nodes = parents_first(skin_joints, joint_parent_node);
  for (size_t j = 0; j < layout.nodes.size(); ++j) layout.joint_of_node[layout.nodes[j]] = int(j);
  layout.skeleton.names = unique_joint_names(model, layout.nodes);
  for (int node : layout.nodes) {
    const int parent_node = joint_parent_node[node];
    layout.skeleton.parents.push_back(parent_node < 0 ? -1 : layout.joint_of_node[parent_node]);
    layout.folds.push_back(parent_node < 0 ? Fold{}
                                           : fold_between(model, parent, node, parent_node));
    layout.rest.push_back(node_trs(model, node));
    layout.skeleton.rest_offsets.push_back(
        layout.folds.back().apply(layout.rest.back()).translation);
  }
  layout.root_parent = ancestors_transform(model, parent, root, -1);
  return layout;
}

}  // namespace penmime::gltf
