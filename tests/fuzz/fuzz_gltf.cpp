// Fuzz target: the glTF importer (DESIGN §3): tinygltf parsing from memory,
// then the importer's own checks of indices, accessor ranges and the node
// graph. Input that starts with the GLB magic is read as .glb, the rest as
// .gltf. With PENMIME_FUZZ_GLTF_DIR (scripts/fuzz sets it, see
// gltf_uri_seeds.py) inputs are parsed as files of its model/ folder, beside a
// secret.bin they must never read: no value of it may reach a clip, and no
// message may tell its size. Without it, URIs resolve against a folder that
// does not exist.

#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <span>
#include <string>
#include <string_view>

#include "fuzz_checks.h"
#include "penmime/pipeline/gltf.h"
#include "penmime/pipeline/import_error.h"

namespace {

std::string g_model_folder = "/nonexistent-penmime-fuzz";
constexpr float kSecretValue = 12345.678f;  // every float of secret.bin
constexpr std::string_view kSecretSize = "7919";

// Whether `text` holds `number` as a whole number, not inside a longer one
// (a truncated 79,195-byte GLB is no leak of the secret's 7919 bytes).
bool tells_number(std::string_view text, std::string_view number) {
  const auto digit = [&](size_t i) { return i < text.size() && text[i] >= '0' && text[i] <= '9'; };
  for (size_t at = text.find(number); at != std::string_view::npos; at = text.find(number, at + 1))
    if ((at == 0 || !digit(at - 1)) && !digit(at + number.size())) return true;
  return false;
}

bool secret(const Eigen::Vector3f& v) {
  return (v.array() == kSecretValue).any();
}

// No value of secret.bin in what the importer returns.
void check_no_secret(const penmime::Asset& asset) {
  for (const penmime::Clip& clip : asset.clips) {
    for (const Eigen::Vector3f& t : clip.translations)
      penmime::fuzz::check(!secret(t), "a translation read from outside the model's folder");
    for (const Eigen::Vector3f& s : clip.scales)
      penmime::fuzz::check(!secret(s), "a scale read from outside the model's folder");
  }
  for (const penmime::MeshPrimitive& mesh : asset.meshes)
    for (const Eigen::Vector3f& p : mesh.positions)
      penmime::fuzz::check(!secret(p), "a vertex read from outside the model's folder");
  for (const Eigen::Matrix4f& m : asset.inverse_bind_matrices)
    penmime::fuzz::check(!(m.array() == kSecretValue).any(),
                         "a bind matrix read from outside the model's folder");
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  if (const char* folder = std::getenv("PENMIME_FUZZ_GLTF_DIR"))
    g_model_folder = std::string(folder) + "/model";
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const bool glb = size >= 4 && std::memcmp(data, "glTF", 4) == 0;
  const std::string path = g_model_folder + (glb ? "/fuzz.glb" : "/fuzz.gltf");
  const std::string_view input(reinterpret_cast<const char*>(data), size);
  try {
    const penmime::Asset asset = penmime::parse_gltf(std::span(data, size), path);
    check_no_secret(asset);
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
    const std::string_view message = e.what();
    penmime::fuzz::check(
        !tells_number(message, kSecretSize) || input.find(kSecretSize) != std::string_view::npos,
        "a message that tells the size of a file outside the model's folder");
  }
  return 0;
}
