// Accessor data of a glTF: every index, range and component type checked
// against the buffers before a byte is read.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <span>
#include <string>
#include <unordered_set>
#include <vector>

#include "gltf_reader_parts.h"
#include "penmime/input_limits.h"

namespace penmime::gltf {

namespace {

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

// Accessor `index` with a bufferView of its own (compressed data has none).
const tinygltf::Accessor& checked_accessor(const tinygltf::Model& model, int index,
                                           const AccessorRule& rule, const std::string& role) {
  const tinygltf::Accessor& accessor = typed_accessor(model, index, rule, role);
  const std::string name = role + ": accessor " + std::to_string(index);
  if (accessor.sparse.isSparse) fail(name + " is sparse, which penmime does not read");
  if (accessor.bufferView < 0) fail(name + " has no bufferView (compressed data is not supported)");
  return accessor;
}

Elements locate_elements(const tinygltf::Model& model, int index, const AccessorRule& rule,
                         const std::string& role) {
  const tinygltf::Accessor& accessor = checked_accessor(model, index, rule, role);
  const std::string name = role + ": accessor " + std::to_string(index);
  const std::span<const unsigned char> bytes = buffer_view_bytes(model, accessor.bufferView, name);
  const tinygltf::BufferView& view = model.bufferViews[accessor.bufferView];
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
  out.first = bytes.data() + accessor.byteOffset;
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
}  // namespace

const tinygltf::Accessor& typed_accessor(const tinygltf::Model& model, int index,
                                         const AccessorRule& rule, const std::string& role) {
  if (index < 0 || size_t(index) >= model.accessors.size())
    fail(role + " refers to accessor " + std::to_string(index) + ", but the file has " +
         std::to_string(model.accessors.size()));
  const tinygltf::Accessor& accessor = model.accessors[index];
  const std::string name = role + ": accessor " + std::to_string(index);
  if (accessor.type != rule.type)
    fail(name + " is " + type_name(accessor.type) + ", expected " + type_name(rule.type));
  if ((component_bit(accessor.componentType) & rule.component_types) == 0)
    fail(name + " has unsupported component type " + std::to_string(accessor.componentType));
  return accessor;
}

std::span<const unsigned char> buffer_view_bytes(const tinygltf::Model& model, int index,
                                                 const std::string& role) {
  if (index < 0 || size_t(index) >= model.bufferViews.size())
    fail(role + " refers to bufferView " + std::to_string(index) + ", but the file has " +
         std::to_string(model.bufferViews.size()));
  const tinygltf::BufferView& view = model.bufferViews[index];
  if (view.buffer < 0 || size_t(view.buffer) >= model.buffers.size())
    fail("bufferView " + std::to_string(index) + " refers to buffer " +
         std::to_string(view.buffer) + ", but the file has " +
         std::to_string(model.buffers.size()));
  const std::vector<unsigned char>& data = model.buffers[view.buffer].data;
  if (!range_inside(view.byteOffset, view.byteLength, data.size()))
    fail("bufferView " + std::to_string(index) + " (" + std::to_string(view.byteLength) +
         " bytes at offset " + std::to_string(view.byteOffset) + ") overruns buffer " +
         std::to_string(view.buffer) + " (" + std::to_string(data.size()) + " bytes)");
  return {data.data() + view.byteOffset, view.byteLength};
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

}  // namespace penmime::gltf
