// Fuzz target: the glTF importer (DESIGN §3): tinygltf parsing from memory,
// then the importer's own checks of indices, accessor ranges and the node
// graph. Input that starts with the GLB magic is read as .glb, the rest as
// .gltf. External buffer URIs resolve against a folder that does not exist,
// so the target reads nothing from disk.

#include <cstdint>
#include <cstring>
#include <span>

#include "fuzz_checks.h"
#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path =
      glb ? "/nonexistent-penmime-fuzz/fuzz.glb" : "/nonexistent-penmime-fuzz/fuzz.gltf";
  try {
    const penmime::Asset asset = penmime::parse_gltf(std::span(data, size), path);
    penmime::fuzz::check(!asset.clips.empty(), "a glTF file gives at least one clip");
    for (const penmime::Clip& clip : asset.clips) {
      penmime::fuzz::check(clip.joint_count() == asset.skeleton().joint_count(),
                           "clips with different skeletons");
      penmime::fuzz::check_clip(clip);
    }
    for (const penmime::MeshPrimitive& mesh : asset.meshes) {
      for (uint32_t index : mesh.indices)
        penmime::fuzz::check(index < mesh.positions.size(), "a mesh index past its vertices");
      for (const auto& joints : mesh.joints)
        for (int k = 0; k < 4; ++k)
          penmime::fuzz::check(joints[k] < asset.skeleton().joint_count(),
                               "a skinned vertex on a joint the skeleton lacks");
    }
  } catch (const penmime::ImportError& e) {
    penmime::fuzz::check_one_line(e.what());
  }
  return 0;
}
