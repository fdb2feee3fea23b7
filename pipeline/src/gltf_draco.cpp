// Draco-compressed mesh primitives (KHR_draco_mesh_compression), decoded with
// Debian's libdraco. The extension names a bufferView holding one Draco
// bitstream and, per glTF attribute, the unique id of its Draco attribute;
// the primitive's accessors keep their type and count but no bufferView.

#include <draco/compression/decode.h>

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "gltf_reader_parts.h"

namespace penmime::gltf {

class DracoMesh {
 public:
  std::unique_ptr<draco::Mesh> mesh;
  const tinygltf::Value* attributes = nullptr;  // glTF attribute name -> Draco unique id
};

void DracoMeshDeleter::operator()(DracoMesh* mesh) const {
  delete mesh;
}

namespace {

constexpr const char* kExtension = "KHR_draco_mesh_compression";

int component_count(int type) {
  return tinygltf::GetNumComponentsInType(static_cast<uint32_t>(type));
}

// The Draco attribute behind glTF attribute `name`, checked against its
// accessor's type. The accessor's count is not the decoded one: encoders
// split vertices along seams (CesiumMan's 3273 decode as 3572), and readers
// take the Draco count, as tinygltf's own decoder does.
const draco::PointAttribute& attribute_of(const DracoMesh& m, const tinygltf::Model& model,
                                          const tinygltf::Primitive& primitive,
                                          const std::string& name, const AccessorRule& rule,
                                          const std::string& role) {
  const auto accessor_index = primitive.attributes.find(name);
  if (accessor_index == primitive.attributes.end()) fail(role + " is missing");
  typed_accessor(model, accessor_index->second, rule, role);
  if (!m.attributes->Has(name) || !m.attributes->Get(name).IsInt())
    fail(role + ": the " + kExtension + " extension gives no Draco attribute id for it");
  const int id = m.attributes->Get(name).GetNumberAsInt();
  const draco::PointAttribute* a = id >= 0 ? m.mesh->GetAttributeByUniqueId(uint32_t(id)) : nullptr;
  if (!a) fail(role + ": the Draco data has no attribute " + std::to_string(id));
  if (a->num_components() != component_count(rule.type))
    fail(role + ": the Draco attribute has " + std::to_string(a->num_components()) +
         " components, its accessor " + std::to_string(component_count(rule.type)));
  return *a;
}

// Every vertex's components converted to T (normalised integers to [0, 1] or
// [-1, 1], as the accessor would read them).
template <typename T>
std::vector<T> values(const DracoMesh& m, const draco::PointAttribute& a, const std::string& role) {
  const int n = a.num_components();
  std::vector<T> out(size_t(m.mesh->num_points()) * n);
  for (draco::PointIndex p(0); p < m.mesh->num_points(); ++p)
    if (!a.ConvertValue<T>(a.mapped_index(p), int8_t(n), out.data() + size_t(p.value()) * n))
      fail(role + ": a Draco value does not convert");
  return out;
}

}  // namespace

bool move_draco_indices(nlohmann::json& doc) {
  bool moved = false;
  const auto meshes = doc.find("meshes");
  if (meshes == doc.end() || !meshes->is_array()) return false;
  for (nlohmann::json& mesh : *meshes) {
    if (!mesh.is_object() || !mesh.contains("primitives") || !mesh["primitives"].is_array())
      continue;
    for (nlohmann::json& primitive : mesh["primitives"]) {
      if (!primitive.is_object() || !primitive.contains("indices")) continue;
      const auto extensions = primitive.find("extensions");
      if (extensions == primitive.end() || !extensions->is_object()) continue;
      const auto draco = extensions->find(kExtension);
      if (draco == extensions->end() || !draco->is_object()) continue;
      (*draco)["indices"] = primitive["indices"];
      primitive.erase("indices");
      moved = true;
    }
  }
  return moved;
}

DracoMeshPtr decode_draco(const tinygltf::Model& model, const tinygltf::Primitive& primitive,
                          const std::string& where) {
  const auto extension = primitive.extensions.find(kExtension);
  if (extension == primitive.extensions.end()) return nullptr;
  const tinygltf::Value& e = extension->second;
  const std::string role = where + " " + kExtension;
  if (!e.IsObject() || !e.Has("bufferView") || !e.Get("bufferView").IsInt() ||
      !e.Has("attributes") || !e.Get("attributes").IsObject())
    fail(role + ": expected an object with a bufferView and attributes");
  const std::span<const unsigned char> bytes =
      buffer_view_bytes(model, e.Get("bufferView").GetNumberAsInt(), role);
  draco::DecoderBuffer buffer;
  buffer.Init(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  draco::Decoder decoder;
  draco::StatusOr<std::unique_ptr<draco::Mesh>> decoded = decoder.DecodeMeshFromBuffer(&buffer);
  if (!decoded.ok())
    fail(role + ": the Draco data does not decode (" + decoded.status().error_msg_string() + ")");
  DracoMeshPtr out(new DracoMesh);
  out->mesh = std::move(decoded).value();
  out->attributes = &e.Get("attributes");
  return out;
}

namespace {

// The largest value of a normalised integer component type (glTF §3.11), or 0.
float normalised_range(int component_type) {
  switch (component_type) {
    case TINYGLTF_COMPONENT_TYPE_BYTE:
      return 127;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_BYTE:
      return 255;
    case TINYGLTF_COMPONENT_TYPE_SHORT:
      return 32767;
    case TINYGLTF_COMPONENT_TYPE_UNSIGNED_SHORT:
      return 65535;
  }
  return 0;
}

}  // namespace

std::vector<float> draco_floats(const DracoMesh& mesh, const tinygltf::Model& model,
                                const tinygltf::Primitive& primitive, const std::string& name,
                                const AccessorRule& rule, const std::string& role) {
  const draco::PointAttribute& a = attribute_of(mesh, model, primitive, name, rule, role);
  std::vector<float> out = values<float>(mesh, a, role);
  // The accessor says how its integers read; the Draco attribute may not.
  const tinygltf::Accessor& accessor = model.accessors[primitive.attributes.at(name)];
  if (const float range = normalised_range(accessor.componentType);
      accessor.normalized && !a.normalized() && range > 0)
    for (float& v : out) v = std::max(v / range, -1.0f);
  for (float v : out)
    if (!std::isfinite(v)) fail(role + " holds a NaN or infinity");
  return out;
}

std::vector<uint32_t> draco_uints(const DracoMesh& mesh, const tinygltf::Model& model,
                                  const tinygltf::Primitive& primitive, const std::string& name,
                                  const AccessorRule& rule, const std::string& role) {
  return values<uint32_t>(mesh, attribute_of(mesh, model, primitive, name, rule, role), role);
}

std::vector<uint32_t> draco_indices(const DracoMesh& mesh, const tinygltf::Model& model,
                                    const tinygltf::Primitive& primitive, const std::string& role) {
  const size_t count = size_t(mesh.mesh->num_faces()) * 3;
  const tinygltf::Value& e = primitive.extensions.at(kExtension);
  if (e.Has("indices")) {  // move_draco_indices put it there
    const int index = e.Get("indices").IsInt() ? e.Get("indices").GetNumberAsInt() : -1;
    if (index < 0 || size_t(index) >= model.accessors.size())
      fail(role + " refer to accessor " + std::to_string(index) + ", but the file has " +
           std::to_string(model.accessors.size()));
    if (model.accessors[index].count != count)
      fail(role + ": accessor " + std::to_string(index) + " counts " +
           std::to_string(model.accessors[index].count) + " indices, the Draco data " +
           std::to_string(count));
  }
  std::vector<uint32_t> out;
  out.reserve(count);
  for (draco::FaceIndex f(0); f < mesh.mesh->num_faces(); ++f)
    for (int c = 0; c < 3; ++c) out.push_back(mesh.mesh->face(f)[c].value());
  return out;
}

}  // namespace penmime::gltf
