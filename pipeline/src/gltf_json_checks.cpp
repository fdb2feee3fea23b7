#include "gltf_json_checks.h"

#include <algorithm>
#include <cstdint>
#include <set>
#include <string_view>

#include "penmime/input_limits.h"

namespace penmime {
namespace {

using nlohmann::json;

// A property glTF 2.0 defines as a non-negative integer: an index into the
// top-level array `target`, or (target nullptr) an offset, length or count.
struct Integer {
  const char* name;
  const char* target;
};

// Per top-level array, its integer properties: single ones and lists.
struct IntegerProperties {
  const char* array;
  std::initializer_list<Integer> scalars;
  std::initializer_list<Integer> lists;
};

const IntegerProperties kIntegerProperties[] = {
    {"buffers", {{"byteLength", nullptr}}, {}},
    {"bufferViews",
     {{"buffer", "buffers"},
      {"byteOffset", nullptr},
      {"byteLength", nullptr},
      {"byteStride", nullptr}},
     {}},
    {"accessors",
     {{"bufferView", "bufferViews"},
      {"byteOffset", nullptr},
      {"count", nullptr},
      {"componentType", nullptr}},
     {}},
    {"nodes",
     {{"mesh", "meshes"}, {"skin", "skins"}, {"camera", "cameras"}},
     {{"children", "nodes"}}},
    {"skins", {{"inverseBindMatrices", "accessors"}, {"skeleton", "nodes"}}, {{"joints", "nodes"}}},
    {"scenes", {}, {{"nodes", "nodes"}}},
};

// Joint motion, morph weights, and KHR_animation_pointer's "pointer".
constexpr std::string_view kChannelPaths[] = {"translation", "rotation", "scale", "weights",
                                              "pointer"};

// The importer reads skeletons, animations and skinned meshes; extensions of
// materials, textures and lights change none of these, every other required
// one may (Draco or meshopt compression, quantised attributes).
// Required extensions the importer may pass over (materials, textures and
// lights are not read) or decodes (Draco meshes, gltf_draco.cpp).
constexpr std::string_view kReadableExtensionPrefixes[] = {
    "KHR_materials_", "KHR_texture_", "KHR_lights_", "KHR_draco_mesh_compression"};

std::string shown(const json& value) {
  std::string text = value.dump(-1, ' ', false, json::error_handler_t::replace);
  return text.size() > 40 ? text.substr(0, 40) + "..." : text;
}

size_t array_size(const json& doc, const char* name) {
  const auto a = doc.find(name);
  return a != doc.end() && a->is_array() ? a->size() : 0;
}

// Why `value` at `where` is no valid `integer` of `doc`, or "". Indices and
// sizes are bounded by int32 (tinygltf's type), indices also by their array.
std::string integer_problem(const json& doc, const std::string& where, const json& value,
                            const char* target) {
  if (!value.is_number_unsigned() || value.get<uint64_t>() > uint64_t(INT32_MAX))
    return where + ": expected an integer from 0 to 2147483647, found " + shown(value);
  if (target && value.get<uint64_t>() >= array_size(doc, target))
    return where + ": " + shown(value) + " is no index into " + target + " (" +
           std::to_string(array_size(doc, target)) + " of them)";
  return "";
}

std::string integers_problem(const json& doc, const IntegerProperties& p) {
  const auto items = doc.find(p.array);
  if (items == doc.end() || !items->is_array()) return "";
  for (size_t i = 0; i < items->size(); ++i) {
    const json& item = (*items)[i];
    if (!item.is_object()) continue;
    const std::string where = std::string(p.array) + "[" + std::to_string(i) + "].";
    for (const Integer& integer : p.scalars)
      if (const auto v = item.find(integer.name); v != item.end())
        if (std::string problem = integer_problem(doc, where + integer.name, *v, integer.target);
            !problem.empty())
          return problem;
    for (const Integer& integer : p.lists) {
      const auto list = item.find(integer.name);
      if (list == item.end() || !list->is_array()) continue;
      for (size_t k = 0; k < list->size(); ++k)
        if (std::string problem =
                integer_problem(doc, where + integer.name + "[" + std::to_string(k) + "]",
                                (*list)[k], integer.target);
            !problem.empty())
          return problem;
    }
  }
  return "";
}

// A node's translation, rotation, scale and matrix: arrays of 3, 4, 3 and 16 numbers.
std::string transform_problem(const json& doc) {
  const auto nodes = doc.find("nodes");
  if (nodes == doc.end() || !nodes->is_array()) return "";
  const std::pair<const char*, size_t> kTransforms[] = {
      {"translation", 3}, {"rotation", 4}, {"scale", 3}, {"matrix", 16}};
  for (size_t i = 0; i < nodes->size(); ++i)
    for (const auto& [name, length] : kTransforms) {
      const json& node = (*nodes)[i];
      const auto v = node.find(name);  // end() for a non-object too
      if (v == node.end()) continue;
      if (!v->is_array() || v->size() != length ||
          !std::all_of(v->begin(), v->end(), [](const json& x) { return x.is_number(); }))
        return "nodes[" + std::to_string(i) + "]." + name + ": expected " + std::to_string(length) +
               " numbers, found " + shown(*v);
    }
  // The spec's rule: a matrix, or translation, rotation and scale, never both.
  for (size_t i = 0; i < nodes->size(); ++i) {
    const json& node = (*nodes)[i];
    if (node.contains("matrix") &&
        (node.contains("translation") || node.contains("rotation") || node.contains("scale")))
      return "nodes[" + std::to_string(i) +
             "]: a matrix and translation, rotation or scale (glTF allows one of the two)";
  }
  return "";
}

// The spec's rules the importer's walks rely on: a scene lists each root
// once, and only a GLB's first buffer (its BIN chunk) has no uri.
std::string uniqueness_problem(const json& doc) {
  const auto scenes = doc.find("scenes");
  for (size_t s = 0; scenes != doc.end() && scenes->is_array() && s < scenes->size(); ++s) {
    const json& scene = (*scenes)[s];
    const auto roots = scene.find("nodes");  // end() for a non-object too
    if (roots == scene.end() || !roots->is_array()) continue;
    std::set<json> seen;
    for (const json& root : *roots)
      if (!seen.insert(root).second)
        return "scenes[" + std::to_string(s) + "].nodes: node " + shown(root) + " is listed twice";
  }
  const auto buffers = doc.find("buffers");
  for (size_t b = 1; buffers != doc.end() && buffers->is_array() && b < buffers->size(); ++b)
    if (!(*buffers)[b].contains("uri"))
      return "buffers[" + std::to_string(b) + "]: no uri (only a GLB's first buffer has none)";
  return "";
}

std::string channel_problem(const json& doc, const json& channel, size_t samplers,
                            const std::string& where) {
  if (!channel.is_object()) return where + ": not an object";
  if (const auto s = channel.find("sampler"); s != channel.end()) {
    if (std::string problem = integer_problem(doc, where + ".sampler", *s, nullptr);
        !problem.empty())
      return problem;
    if (s->get<uint64_t>() >= samplers)
      return where + ".sampler: " + shown(*s) + " is no index into the animation's samplers";
  }
  const auto target = channel.find("target");
  if (target == channel.end() || !target->is_object()) return where + ": no target";
  if (const auto node = target->find("node"); node != target->end())
    if (std::string problem = integer_problem(doc, where + ".target.node", *node, "nodes");
        !problem.empty())
      return problem;
  const auto path = target->find("path");
  if (path == target->end() || !path->is_string()) return where + ".target: no path";
  const std::string name = path->get<std::string>();
  if (std::find(std::begin(kChannelPaths), std::end(kChannelPaths), name) ==
      std::end(kChannelPaths))
    return where + ".target.path: unknown path " + shown(*path) +
           " (translation, rotation, scale or weights)";
  return "";
}

std::string sampler_problem(const json& doc, const json& sampler, const std::string& where) {
  if (!sampler.is_object()) return where + ": not an object";
  for (const char* name : {"input", "output"})
    if (const auto v = sampler.find(name); v != sampler.end())
      if (std::string problem = integer_problem(doc, where + "." + name, *v, "accessors");
          !problem.empty())
        return problem;
  // tinygltf reads an interpolation that is not a string as LINEAR.
  if (const auto v = sampler.find("interpolation"); v != sampler.end() && !v->is_string())
    return where + ".interpolation: expected LINEAR, STEP or CUBICSPLINE, found " + shown(*v);
  return "";
}

std::string animation_problem(const json& doc) {
  const auto animations = doc.find("animations");
  if (animations == doc.end() || !animations->is_array()) return "";
  for (size_t a = 0; a < animations->size(); ++a) {
    const json& animation = (*animations)[a];
    if (!animation.is_object()) continue;
    const std::string where = "animations[" + std::to_string(a) + "]";
    const auto samplers = animation.find("samplers");
    const size_t sampler_count =
        samplers != animation.end() && samplers->is_array() ? samplers->size() : 0;
    for (size_t s = 0; s < sampler_count; ++s)
      if (std::string p =
              sampler_problem(doc, (*samplers)[s], where + ".samplers[" + std::to_string(s) + "]");
          !p.empty())
        return p;
    const auto channels = animation.find("channels");
    if (channels == animation.end() || !channels->is_array()) continue;
    for (size_t c = 0; c < channels->size(); ++c)
      if (std::string p = channel_problem(doc, (*channels)[c], sampler_count,
                                          where + ".channels[" + std::to_string(c) + "]");
          !p.empty())
        return p;
  }
  return "";
}

// A Draco primitive's bufferView and attribute ids, as integers tinygltf
// keeps whole (a larger one wrapped round: 2^32 + 3 read bufferView 3).
std::string draco_problem(const json& doc, const json& primitive, const std::string& where) {
  const auto extensions = primitive.find("extensions");
  if (extensions == primitive.end() || !extensions->is_object()) return "";
  const auto draco = extensions->find("KHR_draco_mesh_compression");
  if (draco == extensions->end() || !draco->is_object()) return "";
  const std::string at = where + ".extensions.KHR_draco_mesh_compression";
  if (const auto view = draco->find("bufferView"); view != draco->end())
    if (std::string problem = integer_problem(doc, at + ".bufferView", *view, "bufferViews");
        !problem.empty())
      return problem;
  const auto attributes = draco->find("attributes");
  if (attributes == draco->end() || !attributes->is_object()) return "";
  for (const auto& [name, id] : attributes->items())
    if (std::string problem = integer_problem(doc, at + ".attributes." + name, id, nullptr);
        !problem.empty())
      return problem;
  return "";
}

// A primitive's attributes and indices name accessors.
std::string mesh_problem(const json& doc) {
  const auto meshes = doc.find("meshes");
  if (meshes == doc.end() || !meshes->is_array()) return "";
  for (size_t m = 0; m < meshes->size(); ++m) {
    const json& mesh = (*meshes)[m];
    const auto primitives = mesh.is_object() ? mesh.find("primitives") : mesh.end();
    if (primitives == mesh.end() || !primitives->is_array()) continue;
    for (size_t p = 0; p < primitives->size(); ++p) {
      const json& primitive = (*primitives)[p];
      if (!primitive.is_object()) continue;
      const std::string where =
          "meshes[" + std::to_string(m) + "].primitives[" + std::to_string(p) + "]";
      if (const auto i = primitive.find("indices"); i != primitive.end())
        if (std::string problem = integer_problem(doc, where + ".indices", *i, "accessors");
            !problem.empty())
          return problem;
      if (std::string problem = draco_problem(doc, primitive, where); !problem.empty())
        return problem;
      const auto attributes = primitive.find("attributes");
      if (attributes == primitive.end() || !attributes->is_object()) continue;
      for (const auto& [name, index] : attributes->items())
        if (std::string problem =
                integer_problem(doc, where + ".attributes." + name, index, "accessors");
            !problem.empty())
          return problem;
    }
  }
  return "";
}

// glTF 2.x only, and no required extension that changes what is read.
std::string asset_problem(const json& doc) {
  const auto asset = doc.find("asset");
  const json version =
      asset != doc.end() && asset->is_object() ? asset->value("version", json()) : json();
  if (!version.is_string() || !version.get_ref<const std::string&>().starts_with("2."))
    return "asset.version " + (version.is_null() ? std::string("is missing") : shown(version)) +
           ": this importer reads glTF 2.x";
  const auto required = doc.find("extensionsRequired");
  if (required == doc.end()) return "";
  if (!required->is_array()) return "extensionsRequired: expected a list of names";
  for (const json& name : *required) {
    const std::string text = name.is_string() ? name.get<std::string>() : shown(name);
    if (std::none_of(std::begin(kReadableExtensionPrefixes), std::end(kReadableExtensionPrefixes),
                     [&](std::string_view prefix) { return text.starts_with(prefix); }))
      return "the file requires the extension " + shown(name) +
             ", which this importer does not read" +
             (text == "EXT_meshopt_compression" ? " (save the model with uncompressed meshes first)"
                                                : "");
  }
  return "";
}

// Skeleton work walks up the node graph from each joint: the node count
// bounds it (and every skeleton's joint count, which is at most that).
std::string size_problem(const json& doc) {
  const size_t nodes = array_size(doc, "nodes");
  if (nodes <= size_t(kMaxJoints)) return "";
  return std::to_string(nodes) + " nodes: more than the limit of " + std::to_string(kMaxJoints);
}

// The default scene, when given, is one of the scenes.
std::string scene_problem(const json& doc) {
  const auto scene = doc.find("scene");
  return scene == doc.end() ? "" : integer_problem(doc, "scene", *scene, "scenes");
}

}  // namespace

std::string gltf_json_problem(const json& doc) {
  for (auto check : {asset_problem, size_problem, scene_problem, transform_problem,
                     uniqueness_problem, animation_problem, mesh_problem})
    if (std::string problem = check(doc); !problem.empty()) return problem;
  for (const IntegerProperties& p : kIntegerProperties)
    if (std::string problem = integers_problem(doc, p); !problem.empty()) return problem;
  return "";
}

}  // namespace penmime
