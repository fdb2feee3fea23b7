// glTF 2.0 import through tinygltf (DESIGN §3).
//
// tinygltf parses the JSON and decodes the buffers; everything it leaves
// unchecked (indices into the file's arrays, accessor ranges, the node graph,
// sampler sizes) is validated here before it is read, because the file is
// untrusted input: a corrupt file throws ImportError("path: reason"), it never
// crashes or reads outside its buffers.
//
// Decisions a user may need to know:
// - Skeleton = the first skin's joints in skin order, each joint moved after
//   its parent when the file lists a child first. A joint's parent is its
//   nearest ancestor node that is a joint of that skin.
// - Non-joint nodes between two joints are folded into the child joint's local
//   transform (their channels are ignored, like every non-joint channel). Only
//   rigid in-between nodes can be folded into a TRS; a scaled one is refused.
// - Clips start at the earliest key of the channels that move joints and are
//   resampled at the key rate of the densest sampler, rounded to whole frames
//   per second.
// - Meshes skinned to a skin whose joints are not all in the skeleton belong
//   to another figure and are skipped; skinned meshes use the first skin's
//   inverse bind matrices.

#include <tiny_gltf.h>

#include <algorithm>
#include <cctype>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <sstream>
#include <stdexcept>
#include <string>
#include <unordered_set>
#include <vector>

#include "gltf_external_files.h"
#include "gltf_json_checks.h"
#include "penmime/input_limits.h"
#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import_error.h"

namespace penmime {
namespace {

// Why a file is refused; read_gltf turns it into ImportError("path: reason"),
// so the functions below do not need to carry the path around.
class Invalid : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

[[noreturn]] void fail(const std::string& reason) {
  throw Invalid(reason);
}

// Values whose |s - 1| stays below this are rounding noise of an unscaled joint
// (RobotExpressive's rest scales are 0.9999998 and alike).
constexpr float kUnitScaleTolerance = 1e-4f;
// Animations split per joint (COLLADA2GLTF) count as one when their durations
// differ by less than this, in seconds.
constexpr double kSameDurationTolerance = 1e-3;
// Refuses clips whose frame arrays would exhaust memory (a few GB).
constexpr double kMaxClipSamples = 5e7;
// Used when no sampler has two distinct key times: the clip has one frame.
constexpr double kFallbackRate = 30.0;

// ---------------------------------------------------------------- file bytes

bool has_glb_extension(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  return ext == ".glb";
}

uint32_t read_u32(std::span<const unsigned char> bytes, size_t offset) {
  return uint32_t(bytes[offset]) | uint32_t(bytes[offset + 1]) << 8 |
         uint32_t(bytes[offset + 2]) << 16 | uint32_t(bytes[offset + 3]) << 24;
}

// Walks the GLB container before tinygltf does: tinygltf 2.7 accepts a BIN
// chunk whose declared length ends up to 8 bytes past the file, and its
// messages do not say what is wrong. Chunks: 8-byte header + payload.
void check_glb_container(std::span<const unsigned char> bytes) {
  constexpr size_t kHeader = 12, kChunkHeader = 8;
  if (bytes.size() < kHeader)
    fail("too short for a GLB header (" + std::to_string(bytes.size()) + " bytes)");
  if (std::memcmp(bytes.data(), "glTF", 4) != 0) fail("not a binary glTF file (bad magic)");
  if (const uint32_t version = read_u32(bytes, 4); version != 2)
    fail("GLB version " + std::to_string(version) + " is not supported (expected 2)");
  const uint64_t length = read_u32(bytes, 8);
  if (length > bytes.size())
    fail("truncated GLB: the header says " + std::to_string(length) + " bytes, the file has " +
         std::to_string(bytes.size()));
  for (uint64_t offset = kHeader; offset < length;) {
    if (length - offset < kChunkHeader)
      fail("truncated GLB chunk header at byte " + std::to_string(offset));
    const uint64_t chunk = read_u32(bytes, offset);
    if (chunk > length - offset - kChunkHeader)
      fail("GLB chunk at byte " + std::to_string(offset) + " declares " + std::to_string(chunk) +
           " bytes, past the end of the file");
    offset += kChunkHeader + chunk;
  }
}

// tinygltf's messages run over several lines and may quote a whole data URI.
std::string first_line(const std::string& text) {
  constexpr size_t kMaxLength = 160;
  const size_t start = text.find_first_not_of("\r\n \t");
  if (start == std::string::npos) return {};
  const std::string line = text.substr(start, text.find_first_of("\r\n", start) - start);
  return line.size() > kMaxLength ? line.substr(0, kMaxLength) + "..." : line;
}

// Images are not needed (the preview draws untextured meshes), so they are not
// decoded; tinygltf would otherwise decode every embedded JPEG or PNG.
bool skip_image(tinygltf::Image*, const int, std::string*, std::string*, int, int,
                const unsigned char*, int, void*) {
  return true;
}

tinygltf::Model parse_model(std::span<const unsigned char> bytes, const std::string& path) {
  if (bytes.empty()) fail("the file is empty");
  // tinygltf takes the size as unsigned int.
  if (bytes.size() > std::numeric_limits<uint32_t>::max()) fail("the file is larger than 4 GiB");
  const bool glb = has_glb_extension(path);
  if (glb) check_glb_container(bytes);
  std::optional<gltf::ExternalFiles> files;
  try {
    const std::string_view json = gltf::json_text(bytes, glb);
    gltf::check_json_depth(json);
    const nlohmann::json doc = gltf::parse_json_document(json);
    if (const std::string problem = gltf_json_problem(doc); !problem.empty()) fail(problem);
    files.emplace(doc, path);
  } catch (const std::invalid_argument& e) {
    fail(e.what());
  }
  tinygltf::TinyGLTF loader;
  loader.SetImageLoader(&skip_image, nullptr);
  loader.SetFsCallbacks(files->callbacks());
  tinygltf::Model model;
  std::string err, warn;
  const std::string base_dir = std::filesystem::path(path).parent_path().string();
  const auto size = static_cast<unsigned int>(bytes.size());
  bool ok = false;
  try {
    if (glb) {
      ok = loader.LoadBinaryFromMemory(&model, &err, &warn, bytes.data(), size, base_dir);
    } else {
      ok = loader.LoadASCIIFromString(&model, &err, &warn,
                                      reinterpret_cast<const char*>(bytes.data()), size, base_dir);
    }
  } catch (const Invalid&) {
    throw;
  } catch (const std::exception& e) {  // tinygltf indexes some vectors with .at()
    fail(std::string("tinygltf: ") + e.what());
  }
  if (!ok) {
    const std::string reason = first_line(err.empty() ? warn : err);
    // tinygltf says nothing when a property has the wrong JSON type.
    fail(reason.empty() ? "tinygltf could not parse the file (a property has the wrong type?)"
                        : reason);
  }
  return model;
}

// ---------------------------------------------------------------- accessors

constexpr unsigned component_bit(int component_type) {
  return 1u << (component_type - TINYGLTF_COMPONENT_TYPE_BYTE);
}
constexpr unsigned kFloat = component_bit(TINYGLTF_COMPONENT_TYPE_FLOAT);
constexpr unsigned kByte = component_bit(TINYGLTF_COMPONENT_TYPE_BYTE);
constexpr unsigned kUByte = component_bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE);
constexpr unsigned kShort = component_bit(TINYGLTF_COMPONENT_TYPE_SHORT);
constexpr unsigned kUShort = component_bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT);
constexpr unsigned kUInt = component_bit(TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT);

// What the glTF specification allows for one kind of accessor.
struct AccessorRule {
  int type;                  // TINYGLTF_TYPE_*
  unsigned component_types;  // component_bit() set
};
constexpr AccessorRule kKeyTimes{TINYGLTF_TYPE_SCALAR, kFloat};
constexpr AccessorRule kVec3Values{TINYGLTF_TYPE_VEC3, kFloat};
constexpr AccessorRule kRotationValues{TINYGLTF_TYPE_VEC4,
                                       kFloat | kByte | kUByte | kShort | kUShort};
constexpr AccessorRule kPositions{TINYGLTF_TYPE_VEC3, kFloat};
constexpr AccessorRule kNormals{TINYGLTF_TYPE_VEC3, kFloat};
constexpr AccessorRule kJoints{TINYGLTF_TYPE_VEC4, kUByte | kUShort};
constexpr AccessorRule kWeights{TINYGLTF_TYPE_VEC4, kFloat | kUByte | kUShort};
constexpr AccessorRule kIndices{TINYGLTF_TYPE_SCALAR, kUByte | kUShort | kUInt};
constexpr AccessorRule kMatrices{TINYGLTF_TYPE_MAT4, kFloat};

// The bytes of an accessor's elements, already checked to lie inside its buffer.
struct Elements {
  const unsigned char* first = nullptr;
  size_t stride = 0;
  size_t count = 0;
  int components = 0;
  int component_type = 0;
  bool normalized = false;
};

std::string type_name(int type) {
  switch (type) {
    case TINYGLTF_TYPE_SCALAR:
      return "SCALAR";
    case TINYGLTF_TYPE_VEC2:
      return "VEC2";
    case TINYGLTF_TYPE_VEC3:
      return "VEC3";
    case TINYGLTF_TYPE_VEC4:
      return "VEC4";
    case TINYGLTF_TYPE_MAT2:
      return "MAT2";
    case TINYGLTF_TYPE_MAT3:
      return "MAT3";
    case TINYGLTF_TYPE_MAT4:
      return "MAT4";
  }
  return std::to_string(type);
}

// True when [offset, offset + length) lies inside [0, size), without overflow.
bool range_inside(size_t offset, size_t length, size_t size) {
  return offset <= size && length <= size - offset;
}

const tinygltf::Accessor& checked_accessor(const tinygltf::Model& model, int index,
                                           const AccessorRule& rule, const std::string& role) {
  if (index < 0 || size_t(index) >= model.accessors.size())
    fail(role + " refers to accessor " + std::to_string(index) + ", but the file has " +
         std::to_string(model.accessors.size()));
  const tinygltf::Accessor& accessor = model.accessors[index];
  const std::string name = role + ": accessor " + std::to_string(index);
  if (accessor.sparse.isSparse) fail(name + " is sparse, which penmime does not read");
  if (accessor.bufferView < 0) fail(name + " has no bufferView (compressed data is not supported)");
  if (accessor.type != rule.type)
    fail(name + " is " + type_name(accessor.type) + ", expected " + type_name(rule.type));
  if ((component_bit(accessor.componentType) & rule.component_types) == 0)
    fail(name + " has unsupported component type " + std::to_string(accessor.componentType));
  return accessor;
}

Elements locate_elements(const tinygltf::Model& model, int index, const AccessorRule& rule,
                         const std::string& role) {
  const tinygltf::Accessor& accessor = checked_accessor(model, index, rule, role);
  const std::string name = role + ": accessor " + std::to_string(index);
  if (size_t(accessor.bufferView) >= model.bufferViews.size())
    fail(name + " refers to bufferView " + std::to_string(accessor.bufferView) +
         ", but the file has " + std::to_string(model.bufferViews.size()));
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
  if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
    fail("bufferView " + std::to_string(accessor.bufferView) + " refers to buffer " +
         std::to_string(view.buffer) + ", but the file has " +
         std::to_string(model.buffers.size()));
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  if (!range_inside(view.byteOffset, view.byteLength, data.size()))
    fail("bufferView " + std::to_string(accessor.bufferView) + " (" +
         std::to_string(view.byteLength) + " bytes at offset " + std::to_string(view.byteOffset) +
         ") overruns buffer " + std::to_string(view.buffer) + " (" + std::to_string(data.size()) +
         " bytes)");
  Elements out;
  out.components = tinygltf::GetNumComponentsInType(accessor.type);
  out.component_type = accessor.componentType;
  out.normalized = accessor.normalized;
  out.count = accessor.count;
  const size_t element =
      size_t(out.components) * tinygltf::GetComponentSizeInBytes(accessor.componentType);
  out.stride = view.byteStride ? view.byteStride : element;
  if (out.stride < element)
    fail("bufferView " + std::to_string(accessor.bufferView) + " has byteStride " +
         std::to_string(out.stride) + ", smaller than the " + std::to_string(element) +
         "-byte elements of accessor " + std::to_string(index));
  const bool fits =
      out.count == 0 ||
      (range_inside(accessor.byteOffset, element, view.byteLength) &&
       out.count - 1 <= (view.byteLength - accessor.byteOffset - element) / out.stride);
  if (!fits)
    fail(name + " (" + std::to_string(out.count) + " x " + std::to_string(element) +
         " bytes, stride " + std::to_string(out.stride) + ", offset " +
         std::to_string(accessor.byteOffset) + ") overruns bufferView " +
         std::to_string(accessor.bufferView) + " (" + std::to_string(view.byteLength) + " bytes)");
  out.first = data.data() + view.byteOffset + accessor.byteOffset;
  return out;
}

template <typename T>
T load(const unsigned char* p) {
  T value;
  std::memcpy(&value, p, sizeof value);
  return value;
}

// glTF's normalised-integer decoding (specification §3.11).
float component_as_float(const unsigned char* p, int component_type, bool normalized) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_FLOAT:
      return load<float>(p);
    case TINYGLTF_COMPONENT_TYPE_BYTE: {
      const float v = load<int8_t>(p);
      return normalized ? std::max(v / 127.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE: {
      const float v = load<uint8_t>(p);
      return normalized ? v / 255.0f : v;
    }
    case TINYGLTF_COMPONENT_TYPE_SHORT: {
      const float v = load<int16_t>(p);
      return normalized ? std::max(v / 32767.0f, -1.0f) : v;
    }
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT: {
      const float v = load<uint16_t>(p);
      return normalized ? v / 65535.0f : v;
    }
  }
  fail("component type " + std::to_string(component_type) + " cannot be read as a number");
}

uint32_t component_as_uint(const unsigned char* p, int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return load<uint8_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return load<uint16_t>(p);
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_INT:
      return load<uint32_t>(p);
  }
  fail("component type " + std::to_string(component_type) + " cannot be read as an index");
}

// All components of all elements, element after element.
std::vector<float> read_floats(const tinygltf::Model& model, int index, const AccessorRule& rule,
                               const std::string& role) {
  const Elements e = locate_elements(model, index, rule, role);
  const size_t size = tinygltf::GetComponentSizeInBytes(e.component_type);
  std::vector<float> out;
  out.reserve(e.count * e.components);
  for (size_t i = 0; i < e.count; ++i)
    for (int c = 0; c < e.components; ++c) {
      const float v =
          component_as_float(e.first + i * e.stride + c * size, e.component_type, e.normalized);
      if (!std::isfinite(v))
        fail(role + ": accessor " + std::to_string(index) + " holds a NaN or infinity");
      out.push_back(v);
    }
  return out;
}

std::vector<uint32_t> read_uints(const tinygltf::Model& model, int index, const AccessorRule& rule,
                                 const std::string& role) {
  const Elements e = locate_elements(model, index, rule, role);
  const size_t size = tinygltf::GetComponentSizeInBytes(e.component_type);
  std::vector<uint32_t> out;
  out.reserve(e.count * e.components);
  for (size_t i = 0; i < e.count; ++i)
    for (int c = 0; c < e.components; ++c)
      out.push_back(component_as_uint(e.first + i * e.stride + c * size, e.component_type));
  return out;
}

// ---------------------------------------------------------------- nodes

struct Trs {
  Eigen::Vector3f translation = Eigen::Vector3f::Zero();
  Eigen::Quaternionf rotation = Eigen::Quaternionf::Identity();
  Eigen::Vector3f scale = Eigen::Vector3f::Ones();
};

std::string node_label(const tinygltf::Model& model, int node) {
  const std::string& name = model.nodes[node].name;
  return "node " + std::to_string(node) + (name.empty() ? "" : " '" + name + "'");
}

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

Eigen::Affine3f to_affine(const Trs& trs) {
  Eigen::Affine3f m = Eigen::Affine3f::Identity();
  m.linear() = trs.rotation.toRotationMatrix() * trs.scale.asDiagonal();
  m.translation() = trs.translation;
  return m;
}

// The node's local transform exactly as the file gives it (matrix or TRS).
Eigen::Affine3f node_local(const tinygltf::Model& model, int node) {
  return model.nodes[node].matrix.empty() ? to_affine(node_trs(model, node))
                                          : node_matrix(model, node);
}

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

// ---------------------------------------------------------------- skeleton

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
    if (used.count(name)) name += "_" + std::to_string(node);
    used.insert(name);
    names.push_back(name);
  }
  return names;
}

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

// ---------------------------------------------------------------- animation

enum class Path { translation, rotation, scale };
enum class Interpolation { linear, step, cubic };

// One channel that moves a skeleton joint, with its sampler's data.
struct Track {
  int joint = 0;
  Path path = Path::translation;
  Interpolation interpolation = Interpolation::linear;
  std::vector<float> times;
  std::vector<float> values;  // per key `width` floats; CUBICSPLINE: in-tangent, value, out-tangent
  int width = 3;              // 3 for translation/scale, 4 for rotation (x y z w)
};

std::string animation_label(const tinygltf::Model& model, int animation) {
  const std::string& name = model.animations[animation].name;
  return "animation " + std::to_string(animation) + (name.empty() ? "" : " '" + name + "'");
}

std::optional<Path> channel_path(const std::string& path) {
  if (path == "translation") return Path::translation;
  if (path == "rotation") return Path::rotation;
  if (path == "scale") return Path::scale;
  return std::nullopt;  // "weights" (morph targets) and extension paths are not joint motion
}

Interpolation parse_interpolation(const std::string& text, const std::string& where) {
  if (text.empty() || text == "LINEAR") return Interpolation::linear;
  if (text == "STEP") return Interpolation::step;
  if (text == "CUBICSPLINE") return Interpolation::cubic;
  fail(where + ": unknown interpolation '" + text + "'");
}

void check_key_times(const std::vector<float>& times, const std::string& where) {
  if (times.empty()) fail(where + " has no keys");
  for (size_t k = 1; k < times.size(); ++k)
    if (times[k] < times[k - 1]) fail(where + ": key times decrease at key " + std::to_string(k));
}

// The `width` floats at element `element` of the track's values (w = 0 for VEC3).
Eigen::Vector4f element(const Track& track, size_t element) {
  Eigen::Vector4f v = Eigen::Vector4f::Zero();
  for (int c = 0; c < track.width; ++c) v[c] = track.values[element * track.width + c];
  return v;
}

Eigen::Vector4f value_at_key(const Track& track, size_t key) {
  return element(track, track.interpolation == Interpolation::cubic ? 3 * key + 1 : key);
}

// Slerp and normalisation need non-zero key quaternions (tangents may be zero).
void check_rotation_keys(const Track& track, const std::string& where) {
  for (size_t k = 0; k < track.times.size(); ++k)
    if (value_at_key(track, k).squaredNorm() < 1e-12f)
      fail(where + ": rotation key " + std::to_string(k) + " is a zero quaternion");
}

void read_sampler(const tinygltf::Model& model, const tinygltf::AnimationSampler& sampler,
                  const std::string& where, Track& track) {
  track.interpolation = parse_interpolation(sampler.interpolation, where);
  track.times = read_floats(model, sampler.input, kKeyTimes, where + " input");
  check_key_times(track.times, where);
  track.width = track.path == Path::rotation ? 4 : 3;
  const AccessorRule& rule = track.path == Path::rotation ? kRotationValues : kVec3Values;
  track.values = read_floats(model, sampler.output, rule, where + " output");
  const size_t per_key = track.interpolation == Interpolation::cubic ? 3 : 1;
  const size_t outputs = track.values.size() / track.width;
  if (outputs != track.times.size() * per_key)
    fail(where + ": " + std::to_string(track.times.size()) + " key times but " +
         std::to_string(outputs) + " output values (expected " +
         std::to_string(track.times.size() * per_key) + ")");
  if (track.path == Path::rotation) check_rotation_keys(track, where);
}

std::vector<Track> read_tracks(const tinygltf::Model& model, int animation,
                               const SkeletonLayout& layout) {
  const tinygltf::Animation& anim = model.animations[animation];
  std::vector<Track> tracks;
  for (size_t c = 0; c < anim.channels.size(); ++c) {
    const tinygltf::AnimationChannel& channel = anim.channels[c];
    const std::string where = animation_label(model, animation) + " channel " + std::to_string(c);
    if (channel.sampler < 0 || size_t(channel.sampler) >= anim.samplers.size())
      fail(where + " uses sampler " + std::to_string(channel.sampler) + ", but the animation has " +
           std::to_string(anim.samplers.size()));
    if (channel.target_node >= 0 && size_t(channel.target_node) >= model.nodes.size())
      fail(where + " targets node " + std::to_string(channel.target_node) + ", but the file has " +
           std::to_string(model.nodes.size()) + " nodes");
    const std::optional<Path> path = channel_path(channel.target_path);
    if (channel.target_node < 0 || !path || layout.joint_of_node[channel.target_node] < 0) continue;
    Track track;
    track.joint = layout.joint_of_node[channel.target_node];
    track.path = *path;
    read_sampler(model, anim.samplers[channel.sampler],
                 animation_label(model, animation) + " sampler " + std::to_string(channel.sampler),
                 track);
    tracks.push_back(std::move(track));
  }
  return tracks;
}

struct Span {
  double start = 0.0;
  double duration = 0.0;
};

// From the earliest to the latest key of all tracks.
Span key_span(const std::vector<Track>& tracks) {
  if (tracks.empty()) return {};
  double start = tracks.front().times.front(), end = tracks.front().times.back();
  for (const Track& t : tracks) {
    start = std::min(start, double(t.times.front()));
    end = std::max(end, double(t.times.back()));
  }
  return {start, end - start};
}

// Keys per second of the densest track, or nullopt when none spans time.
std::optional<double> key_rate(const std::vector<Track>& tracks) {
  std::optional<double> rate;
  for (const Track& t : tracks) {
    const double span = double(t.times.back()) - t.times.front();
    if (t.times.size() < 2 || span <= 0) continue;
    rate = std::max(rate.value_or(0.0), (t.times.size() - 1) / span);
  }
  return rate;
}

struct Timing {
  Span span;
  double rate = kFallbackRate;
  int frames = 1;
};

Timing clip_timing(const std::vector<Track>& tracks, const std::string& name, int joints) {
  Timing timing;
  timing.span = key_span(tracks);
  // Baked keys come at a whole number per second; float key times make the
  // measured rate 24.0000005 and alike.
  timing.rate = std::max(1.0, std::round(key_rate(tracks).value_or(kFallbackRate)));
  if (!frame_time_in_range(1 / timing.rate))
    fail(name + " has keys at " + std::to_string(timing.rate) +
         " per second: frame times must be " + kFrameTimeRange);
  const double frames = std::round(timing.span.duration * timing.rate) + 1;
  if (frames * joints > kMaxClipSamples) {
    std::ostringstream reason;
    reason << name << " would need " << frames << " frames at " << timing.rate
           << " fps; it is too long to import";
    fail(reason.str());
  }
  timing.frames = static_cast<int>(frames);
  return timing;
}

Eigen::Quaternionf as_quaternion(const Eigen::Vector4f& xyzw) {
  return Eigen::Quaternionf(xyzw.w(), xyzw.x(), xyzw.y(), xyzw.z());
}

// Cubic Hermite spline of the glTF specification (Appendix C): between keys k
// and k+1, p(u) = h00 v_k + h10 dt b_k + h01 v_k+1 + h11 dt a_k+1, where b is
// the out-tangent and a the in-tangent.
Eigen::Vector4f hermite(const Track& track, size_t k, float u, float dt) {
  const float u2 = u * u, u3 = u2 * u;
  const Eigen::Vector4f v0 = element(track, 3 * k + 1), b0 = element(track, 3 * k + 2);
  const Eigen::Vector4f a1 = element(track, 3 * (k + 1)), v1 = element(track, 3 * (k + 1) + 1);
  return (2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * dt * b0 + (-2 * u3 + 3 * u2) * v1 +
         (u3 - u2) * dt * a1;
}

Eigen::Vector4f interpolate(const Track& track, size_t k, float u, float dt) {
  switch (track.interpolation) {
    case Interpolation::step:
      return value_at_key(track, k);
    case Interpolation::cubic:
      return hermite(track, k, u, dt);
    case Interpolation::linear:
      break;
  }
  const Eigen::Vector4f v0 = value_at_key(track, k), v1 = value_at_key(track, k + 1);
  if (track.path != Path::rotation) return (1 - u) * v0 + u * v1;
  return as_quaternion(v0).normalized().slerp(u, as_quaternion(v1).normalized()).coeffs();
}

// The track's value at time t, clamped to its first and last keys.
Eigen::Vector4f sample_track(const Track& track, double t) {
  const std::vector<float>& times = track.times;
  if (t <= times.front()) return value_at_key(track, 0);
  if (t >= times.back()) return value_at_key(track, times.size() - 1);
  const size_t k = std::upper_bound(times.begin(), times.end(), t) - times.begin() - 1;
  const float dt = times[k + 1] - times[k];  // > 0: times[k] <= t < times[k + 1]
  return interpolate(track, k, static_cast<float>((t - times[k]) / dt), dt);
}

void apply_sample(const Track& track, const Eigen::Vector4f& value, Trs& trs) {
  switch (track.path) {
    case Path::translation:
      trs.translation = value.head<3>();
      break;
    case Path::scale:
      trs.scale = value.head<3>();
      break;
    case Path::rotation:
      // A cubic segment may pass through zero; any key (none is zero) is then a fair guess.
      trs.rotation = value.squaredNorm() > 1e-12f
                         ? as_quaternion(value).normalized()
                         : as_quaternion(value_at_key(track, 0)).normalized();
      break;
  }
}

bool all_unit(const std::vector<Eigen::Vector3f>& scales) {
  return std::all_of(scales.begin(), scales.end(), [](const Eigen::Vector3f& s) {
    return (s.array() - 1.0f).abs().maxCoeff() < kUnitScaleTolerance;
  });
}

// Resamples the tracks (read in local node space) into a clip of the skeleton.
Clip make_clip(const std::string& name, const SkeletonLayout& layout,
               const std::vector<Track>& tracks) {
  Clip clip;
  clip.name = name;
  clip.skeleton = layout.skeleton;
  clip.root_parent = layout.root_parent;
  const int joints = clip.joint_count();
  const Timing timing = clip_timing(tracks, "clip '" + name + "'", joints);
  clip.frame_time = 1.0 / timing.rate;
  clip.allocate(timing.frames, true);
  for (int f = 0; f < timing.frames; ++f) {
    std::vector<Trs> pose = layout.rest;  // unanimated properties keep their rest value
    const double t = timing.span.start + f * clip.frame_time;
    for (const Track& track : tracks)
      apply_sample(track, sample_track(track, t), pose[track.joint]);
    for (int j = 0; j < joints; ++j) {
      const Trs folded = layout.folds[j].apply(pose[j]);
      const size_t i = size_t(f) * joints + j;
      clip.translations[i] = folded.translation;
      clip.rotations[i] = folded.rotation;
      clip.scales[i] = folded.scale;
    }
  }
  if (all_unit(clip.scales)) clip.scales.clear();
  return clip;
}

std::string clip_name(const tinygltf::Model& model, int animation) {
  const std::string& name = model.animations[animation].name;
  return name.empty() ? "animation" + std::to_string(animation) : name;
}

// COLLADA2GLTF writes one unnamed animation per joint (CesiumMan: 19 of them,
// all 2 s long); together they are one motion.
bool split_per_joint(const tinygltf::Model& model, const std::vector<std::vector<Track>>& tracks,
                     int joints) {
  if (tracks.size() < 2) return false;
  for (const tinygltf::Animation& animation : model.animations)
    if (!animation.name.empty()) return false;
  const double duration = key_span(tracks.front()).duration;
  std::vector<int> owner(joints, -1);
  for (size_t a = 0; a < tracks.size(); ++a) {
    if (std::abs(key_span(tracks[a]).duration - duration) > kSameDurationTolerance) return false;
    for (const Track& track : tracks[a]) {
      if (owner[track.joint] >= 0 && owner[track.joint] != int(a)) return false;
      owner[track.joint] = int(a);
    }
  }
  return true;
}

std::vector<Clip> read_clips(const tinygltf::Model& model, const SkeletonLayout& layout) {
  if (model.animations.empty()) return {make_clip("rest", layout, {})};
  std::vector<std::vector<Track>> tracks;
  for (size_t a = 0; a < model.animations.size(); ++a)
    tracks.push_back(read_tracks(model, int(a), layout));
  if (split_per_joint(model, tracks, layout.skeleton.joint_count())) {
    std::vector<Track> merged;
    for (std::vector<Track>& t : tracks) std::move(t.begin(), t.end(), std::back_inserter(merged));
    return {make_clip("animation", layout, merged)};
  }
  std::vector<Clip> clips;
  for (size_t a = 0; a < tracks.size(); ++a)
    clips.push_back(make_clip(clip_name(model, int(a)), layout, tracks[a]));
  return clips;
}

// ---------------------------------------------------------------- skinning data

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

std::vector<uint32_t> triangle_indices(const tinygltf::Model& model,
                                       const tinygltf::Primitive& primitive, size_t vertices,
                                       const std::string& where) {
  std::vector<uint32_t> indices;
  if (primitive.indices >= 0) {
    indices = read_uints(model, primitive.indices, kIndices, where + " indices");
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

MeshPrimitive read_geometry(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                            const std::string& where) {
  MeshPrimitive out;
  const int positions = attribute(primitive, "POSITION");
  if (positions < 0) fail(where + " has no POSITION attribute");
  out.positions = as_vectors<3>(read_floats(model, positions, kPositions, where + " POSITION"));
  if (const int normals = attribute(primitive, "NORMAL"); normals >= 0) {
    out.normals = as_vectors<3>(read_floats(model, normals, kNormals, where + " NORMAL"));
    check_vertex_count(out.normals.size(), out.positions.size(), where + " NORMAL");
  }
  out.indices = triangle_indices(model, primitive, out.positions.size(), where);
  return out;
}

// JOINTS_0 as skeleton joints and WEIGHTS_0 as floats summing to 1.
void read_skinning(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                   const std::vector<uint16_t>& skin_map, const std::string& where,
                   MeshPrimitive& mesh) {
  const int weights = attribute(primitive, "WEIGHTS_0");
  if (weights < 0) fail(where + " has JOINTS_0 but no WEIGHTS_0");
  const std::vector<uint32_t> joints =
      read_uints(model, attribute(primitive, "JOINTS_0"), kJoints, where + " JOINTS_0");
  mesh.weights = as_vectors<4>(read_floats(model, weights, kWeights, where + " WEIGHTS_0"));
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

std::string primitive_name(const tinygltf::Model& model, int mesh, size_t primitive) {
  const tinygltf::Mesh& m = model.meshes[mesh];
  const std::string name = m.name.empty() ? "mesh" + std::to_string(mesh) : m.name;
  return m.primitives.size() > 1 ? name + "." + std::to_string(primitive) : name;
}

// The triangle primitives of every mesh node (points and lines are not drawn).
std::vector<MeshPrimitive> read_meshes(const tinygltf::Model& model, const std::vector<int>& parent,
                                       const SkeletonLayout& layout) {
  std::vector<MeshPrimitive> out;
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
      MeshPrimitive mesh = read_geometry(model, primitives[p], where);
      mesh.name = primitive_name(model, n.mesh, p);
      if (skin_map && attribute(primitives[p], "JOINTS_0") >= 0)
        read_skinning(model, primitives[p], *skin_map, where, mesh);
      else
        attach_rigid(model, parent, layout, int(node), mesh);
      out.push_back(std::move(mesh));
    }
  }
  return out;
}

// ---------------------------------------------------------------- asset

Asset build_asset(const tinygltf::Model& model, const std::string& path, uint64_t hash) {
  Asset asset;
  asset.path = path;
  asset.format = SourceFormat::gltf;
  asset.content_hash = hash;
  const std::vector<int> parent = parent_nodes(model);
  const SkeletonLayout layout = skeleton_layout(model, parent);
  asset.clips = read_clips(model, layout);
  asset.inverse_bind_matrices = inverse_bind_matrices(model, layout);
  asset.meshes = read_meshes(model, parent, layout);
  return asset;
}

// Names in the file end up in messages; a user sees one line whatever they hold.
std::string one_line(std::string text) {
  std::replace_if(
      text.begin(), text.end(), [](unsigned char c) { return c < 0x20; }, ' ');
  return text;
}

}  // namespace

Asset read_gltf(const std::string& path) {
  const std::string bytes = read_import_file(path);
  return parse_gltf({reinterpret_cast<const unsigned char*>(bytes.data()), bytes.size()}, path);
}

Asset parse_gltf(std::span<const unsigned char> bytes, const std::string& path) {
  try {
    const tinygltf::Model model = parse_model(bytes, path);
    return build_asset(model, path, content_hash(bytes.data(), bytes.size()));
  } catch (const Invalid& e) {
    throw_import_error(path, 0, one_line(e.what()));
  }
}

}  // namespace penmime
