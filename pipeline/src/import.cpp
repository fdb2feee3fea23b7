#include "penmime/pipeline/import.h"

#include <algorithm>
#include <filesystem>

#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import_error.h"

namespace penmime {

Asset import_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (!std::filesystem::is_regular_file(path))
    throw_import_error(path, 0,
                       std::filesystem::exists(path) ? "not a regular file" : "no such file");
  if (ext == ".bvh") return read_bvh(path);
  if (ext == ".gltf" || ext == ".glb") return read_gltf(path);
  throw_import_error(path, 0, "unknown file type '" + ext + "' (expected .bvh, .gltf or .glb)");
}

}  // namespace penmime
