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
#include "gltf_reader_parts.h"
#include "penmime/input_limits.h"
#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import_error.h"

namespace penmime {
namespace {

using namespace gltf;  // the parts of gltf_reader_parts.h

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

// The file with its JSON replaced by `json`: the whole of a .gltf, or a GLB
// (checked by check_glb_container) with a new JSON chunk, padded with spaces
// to 4 bytes, before the original's other chunks.
std::vector<unsigned char> with_json(std::span<const unsigned char> bytes, bool glb,
                                     const std::string& json) {
  if (!glb) return {json.begin(), json.end()};
  constexpr size_t kHeader = 12, kChunkHeader = 8;
  const size_t rest = kHeader + kChunkHeader + read_u32(bytes, kHeader);
  const size_t padded = (json.size() + 3) / 4 * 4;
  const size_t length =
      kHeader + kChunkHeader + padded + (bytes.size() - std::min(rest, bytes.size()));
  if (length > std::numeric_limits<uint32_t>::max()) fail("the file is larger than 4 GiB");
  std::vector<unsigned char> out(bytes.begin(), bytes.begin() + kHeader);
  const auto put_u32 = [&](size_t at, uint32_t v) {
    for (int k = 0; k < 4; ++k) out[at + k] = (v >> (8 * k)) & 0xff;
  };
  put_u32(8, uint32_t(length));
  out.resize(kHeader + kChunkHeader);
  put_u32(kHeader, uint32_t(padded));
  std::memcpy(out.data() + kHeader + 4, "JSON", 4);
  out.insert(out.end(), json.begin(), json.end());
  out.resize(kHeader + kChunkHeader + padded, ' ');
  if (rest < bytes.size()) out.insert(out.end(), bytes.begin() + rest, bytes.end());
  return out;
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
  std::vector<unsigned char> reshaped;  // the file with its Draco indices moved, when they are
  try {
    const std::string_view json = gltf::json_text(bytes, glb);
    gltf::check_json_depth(json);
    nlohmann::json doc = gltf::parse_json_document(json);
    if (const std::string problem = gltf_json_problem(doc); !problem.empty()) fail(problem);
    files.emplace(doc, path);
    if (gltf::move_draco_indices(doc)) {
      reshaped = with_json(bytes, glb, doc.dump());
      bytes = reshaped;
    }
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
