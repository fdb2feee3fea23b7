#include "gltf_json_checks.h"

#include <algorithm>
#include <cstring>
#include <nlohmann/json.hpp>
#include <string_view>

#include "penmime/input_limits.h"

namespace penmime {
namespace {

using nlohmann::json;

// Properties glTF 2.0 defines as non-negative integers (indices, offsets,
// lengths, counts), per top-level array.
struct IndexProperties {
  const char* array;
  std::initializer_list<const char*> scalars;  // a single integer
  std::initializer_list<const char*> lists;    // an array of integers
};

const IndexProperties kIndexProperties[] = {
    {"buffers", {"byteLength"}, {}},
    {"bufferViews", {"buffer", "byteOffset", "byteLength", "byteStride"}, {}},
    {"accessors", {"bufferView", "byteOffset", "count", "componentType"}, {}},
    {"nodes", {"mesh", "skin", "camera"}, {"children"}},
    {"skins", {"inverseBindMatrices", "skeleton"}, {"joints"}},
    {"scenes", {}, {"nodes"}},
};

// Joint motion, morph weights, and KHR_animation_pointer's "pointer".
constexpr std::string_view kChannelPaths[] = {"translation", "rotation", "scale", "weights",
                                              "pointer"};

std::string shown(const json& value) {
  std::string text = value.dump();
  return text.size() > 40 ? text.substr(0, 40) + "..." : text;
}

std::string not_an_index(const std::string& where, const json& value) {
  return where + ": expected a non-negative integer, found " + shown(value);
}

std::string index_problem(const json& doc, const IndexProperties& p) {
  const auto items = doc.find(p.array);
  if (items == doc.end() || !items->is_array()) return "";
  for (size_t i = 0; i < items->size(); ++i) {
    const json& item = (*items)[i];
    if (!item.is_object()) continue;
    const std::string where = std::string(p.array) + "[" + std::to_string(i) + "].";
    for (const char* name : p.scalars)
      if (const auto v = item.find(name); v != item.end() && !v->is_number_unsigned())
        return not_an_index(where + name, *v);
    for (const char* name : p.lists) {
      const auto list = item.find(name);
      if (list == item.end() || !list->is_array()) continue;
      for (size_t k = 0; k < list->size(); ++k)
        if (!(*list)[k].is_number_unsigned())
          return not_an_index(where + name + "[" + std::to_string(k) + "]", (*list)[k]);
    }
  }
  return "";
}

std::string channel_problem(const json& channel, const std::string& where) {
  if (const auto s = channel.find("sampler"); s != channel.end() && !s->is_number_unsigned())
    return not_an_index(where + ".sampler", *s);
  const auto target = channel.find("target");
  if (target == channel.end() || !target->is_object()) return where + ": no target";
  if (const auto node = target->find("node"); node != target->end() && !node->is_number_unsigned())
    return not_an_index(where + ".target.node", *node);
  const auto path = target->find("path");
  if (path == target->end() || !path->is_string()) return where + ".target: no path";
  const std::string name = path->get<std::string>();
  if (std::find(std::begin(kChannelPaths), std::end(kChannelPaths), name) ==
      std::end(kChannelPaths))
    return where + ".target.path: unknown path " + shown(*path) +
           " (translation, rotation, scale or weights)";
  return "";
}

std::string animation_problem(const json& doc) {
  const auto animations = doc.find("animations");
  if (animations == doc.end() || !animations->is_array()) return "";
  for (size_t a = 0; a < animations->size(); ++a) {
    const json& animation = (*animations)[a];
    const auto channels = animation.find("channels");
    if (!animation.is_object() || channels == animation.end() || !channels->is_array()) continue;
    for (size_t c = 0; c < channels->size(); ++c)
      if (const std::string p =
              channel_problem((*channels)[c], "animations[" + std::to_string(a) + "].channels[" +
                                                  std::to_string(c) + "]");
          !p.empty())
        return p;
  }
  return "";
}

uint32_t u32_at(std::span<const unsigned char> bytes, size_t offset) {
  uint32_t v = 0;
  std::memcpy(&v, bytes.data() + offset, 4);  // GLB is little-endian, as every target is
  return v;
}

// The JSON chunk of a GLB (the first chunk, by the specification).
std::string_view glb_json(std::span<const unsigned char> bytes) {
  constexpr size_t kJsonStart = 20;
  if (bytes.size() < kJsonStart) return {};
  const size_t length = std::min<size_t>(u32_at(bytes, 12), bytes.size() - kJsonStart);
  return {reinterpret_cast<const char*>(bytes.data()) + kJsonStart, length};
}

// Skeleton work walks up the node graph from each joint: the node count
// bounds it (and every skeleton's joint count, which is at most that).
std::string size_problem(const json& doc) {
  const auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_array() || nodes->size() <= size_t(kMaxJoints)) return "";
  return std::to_string(nodes->size()) + " nodes: more than the limit of " +
         std::to_string(kMaxJoints);
}

}  // namespace

std::string gltf_json_problem(std::span<const unsigned char> bytes, bool glb) {
  const std::string_view text =
      glb ? glb_json(bytes)
          : std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  const json doc = json::parse(text, nullptr, false);
  if (!doc.is_object()) return "";  // tinygltf has accepted it: nothing more to say here
  if (std::string problem = size_problem(doc); !problem.empty()) return problem;
  for (const IndexProperties& p : kIndexProperties)
    if (std::string problem = index_problem(doc, p); !problem.empty()) return problem;
  return animation_problem(doc);
}

}  // namespace penmime
