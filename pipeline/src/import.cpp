#include "penmime/pipeline/import.h"

#include <algorithm>
#include <filesystem>
#include <vector>

#include "penmime/input_limits.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import_error.h"

namespace penmime {
namespace {

// The readers bound their own work; these bounds are for what comes after
// (analysis, printing a hierarchy), whatever format the skeleton came from.
void check_skeleton_limits(const Asset& asset) {
  if (asset.clips.empty()) return;
  const Skeleton& s = asset.skeleton();
  if (s.joint_count() > kMaxJoints)
    throw_import_error(asset.path, 0,
                       std::to_string(s.joint_count()) + " joints: more than the limit of " +
                           std::to_string(kMaxJoints));
  std::vector<int> depth(s.joint_count(), 0);  // parents come first
  for (int j = 1; j < s.joint_count(); ++j)
    if ((depth[j] = depth[s.parents[j]] + 1) >= kMaxHierarchyDepth)
      throw_import_error(asset.path, 0,
                         "the hierarchy is more than " + std::to_string(kMaxHierarchyDepth) +
                             " joints deep (the limit)");
}

}  // namespace

Asset import_file(const std::string& path) {
  std::string ext = std::filesystem::path(path).extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return std::tolower(c); });
  if (!std::filesystem::is_regular_file(path))
    throw_import_error(path, 0,
                       std::filesystem::exists(path) ? "not a regular file" : "no such file");
  if (ext != ".bvh" && ext != ".gltf" && ext != ".glb")
    throw_import_error(path, 0, "unknown file type '" + ext + "' (expected .bvh, .gltf or .glb)");
  Asset asset = ext == ".bvh" ? read_bvh(path) : read_gltf(path);
  check_skeleton_limits(asset);
  return asset;
}

}  // namespace penmime
