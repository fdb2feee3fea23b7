// What a glTF file may read besides itself (DESIGN §3): its buffers' files,
// and only those inside its own folder. The JSON is checked here before
// tinygltf parses it, and tinygltf reads through callbacks that refuse every
// other path, so neither a URI nor a link can reach outside the folder.
#pragma once

#include <tiny_gltf.h>

#include <nlohmann/json.hpp>

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "penmime/pipeline/json_input.h"

namespace penmime::gltf {

// The JSON text of a .gltf (the whole file) or of a .glb whose container has
// been checked (its first chunk).
std::string_view json_text(std::span<const unsigned char> bytes, bool glb);

// Throws std::invalid_argument when arrays and objects nest deeper than kMaxJsonDepth.
void check_json_depth(std::string_view json);

// The JSON document of `json` (checked by check_json_depth); throws
// std::invalid_argument saying where it is malformed, or that it is no object.
nlohmann::json parse_json_document(std::string_view json);

// The buffer files the glTF at `gltf_path` names. Throws std::invalid_argument
// for a URI of another scheme, an absolute path, or a path that resolves
// (after percent-decoding, `..` and links) outside the model's folder; the
// message names the URI only, never anything found at its path.
class ExternalFiles {
 public:
  ExternalFiles(const nlohmann::json& doc, const std::string& gltf_path);
  ExternalFiles(const ExternalFiles&) = delete;
  ExternalFiles& operator=(const ExternalFiles&) = delete;

  // tinygltf's file access, bound to this object: only the listed buffer files
  // can be found and read (images are not: the importer needs none).
  tinygltf::FsCallbacks callbacks();

 private:
  struct File {
    std::filesystem::path path;  // canonical
    uint64_t byte_length;        // the buffer's declared size
  };
  const File* find(const std::string& path) const;
  static bool exists(const std::string& path, void* self);
  static bool read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                   void* self);

  std::vector<File> files_;
};

}  // namespace penmime::gltf
