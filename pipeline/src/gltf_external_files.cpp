#include "gltf_external_files.h"

#include "penmime/input_limits.h"
#include "penmime/pipeline/json_input.h"

#include <algorithm>
#include <cctype>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <limits>
#include <nlohmann/json.hpp>
#include <stdexcept>
#include <system_error>

namespace penmime::gltf {
namespace {

namespace fs = std::filesystem;

[[noreturn]] void refuse(const std::string& reason) {
  throw std::invalid_argument(reason);
}

// A URI quoted in a message: the file's own text, so it is cut short.
std::string quoted_uri(std::string_view uri) {
  constexpr size_t kMaxQuoted = 80;
  // Control characters escaped: a NUL would end the message there.
  std::string shown;
  for (const char c : uri.substr(0, kMaxQuoted)) {
    if (static_cast<unsigned char>(c) >= 0x20) {
      shown += c;
    } else {
      char escaped[8];
      std::snprintf(escaped, sizeof escaped, "\\x%02x", static_cast<unsigned char>(c));
      shown += escaped;
    }
  }
  return "'" + shown + (uri.size() > kMaxQuoted ? "...'" : "'");
}

// tinygltf 2.7 decodes a file URI this way (its dlib::urldecode, '+' included)
// before joining it to the folder: the path checked is the path it opens.
std::string url_decoded(std::string_view uri) {
  const auto hex = [](char c) -> int {
    if (c >= '0' && c <= '9') return c - '0';
    if (c >= 'a' && c <= 'f') return c - 'a' + 10;
    if (c >= 'A' && c <= 'F') return c - 'A' + 10;
    return 0;
  };
  std::string out;
  for (size_t i = 0; i < uri.size(); ++i) {
    if (uri[i] == '+') {
      out += ' ';
    } else if (uri[i] == '%' && i + 2 < uri.size()) {
      out += static_cast<char>(hex(uri[i + 1]) << 4 | hex(uri[i + 2]));
      i += 2;
    } else {
      out += uri[i];
    }
  }
  return out;
}

// RFC 3986: scheme = ALPHA *( ALPHA / DIGIT / "+" / "-" / "." ) ":". A
// Windows drive ("C:") reads as one too, and is refused alike.
bool has_scheme(std::string_view uri) {
  const size_t colon = uri.find(':');
  if (colon == std::string_view::npos || colon == 0) return false;
  if (!std::isalpha(static_cast<unsigned char>(uri[0]))) return false;
  return std::all_of(uri.begin(), uri.begin() + colon, [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '+' || c == '-' || c == '.';
  });
}

bool is_inside(const fs::path& path, const fs::path& folder) {
  const auto [f, p] = std::mismatch(folder.begin(), folder.end(), path.begin(), path.end());
  return f == folder.end() && p != path.end();
}

fs::path canonical_or_empty(const fs::path& path) {
  std::error_code ec;
  fs::path out = fs::weakly_canonical(fs::absolute(path, ec), ec);
  return ec ? fs::path() : out;
}

}  // namespace

std::string_view json_text(std::span<const unsigned char> bytes, bool glb) {
  const auto* text = reinterpret_cast<const char*>(bytes.data());
  if (!glb) return {text, bytes.size()};
  // GLB: 12-byte header, then the JSON chunk's length, type and bytes.
  constexpr size_t kJsonStart = 20;
  if (bytes.size() < kJsonStart) return {};
  const uint32_t length = uint32_t(bytes[12]) | uint32_t(bytes[13]) << 8 |
                          uint32_t(bytes[14]) << 16 | uint32_t(bytes[15]) << 24;
  return {text + kJsonStart, std::min<size_t>(length, bytes.size() - kJsonStart)};
}

void check_json_depth(std::string_view json) {
  if (too_deep_at(json) != std::string_view::npos)
    refuse("the JSON nests deeper than " + std::to_string(kMaxJsonDepth) + " levels");
}

nlohmann::json parse_json_document(std::string_view json) {
  nlohmann::json doc;
  try {
    doc = nlohmann::json::parse(json);
  } catch (const nlohmann::json::exception& e) {
    // Its own words without its "[json.exception.parse_error.101] " tag.
    const std::string_view what = e.what();
    refuse("the JSON is malformed: " + std::string(what.substr(what.find("] ") + 2)));
  }
  if (!doc.is_object()) refuse("the JSON is not an object: this is no glTF");
  return doc;
}

ExternalFiles::ExternalFiles(const nlohmann::json& doc, const std::string& gltf_path) {
  if (!doc.contains("buffers") || !doc["buffers"].is_array()) return;
  const fs::path folder = canonical_or_empty(fs::path(gltf_path).parent_path().empty()
                                                 ? fs::path(".")
                                                 : fs::path(gltf_path).parent_path());
  const nlohmann::json& buffers = doc["buffers"];
  uint64_t external_bytes = 0;
  for (size_t i = 0; i < buffers.size(); ++i) {
    const nlohmann::json& b = buffers[i];
    if (!b.is_object() || !b.contains("uri") || !b["uri"].is_string()) continue;
    const std::string& uri = b["uri"].get_ref<const std::string&>();
    if (uri.rfind("data:", 0) == 0) continue;  // embedded: tinygltf decodes it
    const std::string where = "buffer " + std::to_string(i) + ": uri " + quoted_uri(uri);
    if (has_scheme(uri))
      refuse(where + " names another scheme; a glTF reads only files inside its own folder");
    const std::string decoded = url_decoded(uri);
    // A NUL would end the path early for the file system: a name that is not what it says.
    if (decoded.find('\0') != std::string::npos) refuse(where + " holds a NUL character");
    if (decoded.empty() || decoded.front() == '/' || decoded.front() == '\\')
      refuse(where + " is an absolute path; a glTF reads only files inside its own folder");
    const fs::path target = canonical_or_empty(folder / decoded);
    if (folder.empty() || !is_inside(target, folder))
      refuse(where + " points outside the model's folder");
    uint64_t byte_length = 0;
    if (b.contains("byteLength") && b["byteLength"].is_number_unsigned())
      byte_length = b["byteLength"].get<uint64_t>();
    // Each is read whole, and several may name one file: together they are
    // held to the limit of any file read whole.
    external_bytes += byte_length;
    if (external_bytes > kMaxInputBytes)
      refuse("buffers: the external buffers up to buffer " + std::to_string(i) + " hold " +
             std::to_string(external_bytes) + " bytes, more than the limit of " +
             std::to_string(kMaxInputBytes) + " (1 GiB)");
    files_.push_back({target, byte_length});
  }
}

tinygltf::FsCallbacks ExternalFiles::callbacks() {
  tinygltf::FsCallbacks fs{};
  fs.FileExists = &ExternalFiles::exists;
  fs.ExpandFilePath = [](const std::string& path, void*) { return path; };  // no ~ or $VAR
  fs.ReadWholeFile = &ExternalFiles::read;
  fs.WriteWholeFile = [](std::string* err, const std::string&, const std::vector<unsigned char>&,
                         void*) {
    if (err) *err = "the importer writes no files";
    return false;
  };
  fs.user_data = this;
  return fs;
}

const ExternalFiles::File* ExternalFiles::find(const std::string& path) const {
  const fs::path resolved = canonical_or_empty(path);
  for (const File& f : files_)
    if (!resolved.empty() && f.path == resolved) return &f;
  return nullptr;
}

bool ExternalFiles::exists(const std::string& path, void* self) {
  std::error_code ec;
  return static_cast<ExternalFiles*>(self)->find(path) && fs::is_regular_file(path, ec);
}

bool ExternalFiles::read(std::vector<unsigned char>* out, std::string* err, const std::string& path,
                         void* self) {
  const File* file = static_cast<ExternalFiles*>(self)->find(path);
  std::error_code ec;
  if (!file || !fs::is_regular_file(path, ec)) {
    if (err) *err = "not a buffer file of this glTF";
    return false;
  }
  // Never more than the buffer declares: a larger file is refused unread.
  const uintmax_t size = fs::file_size(path, ec);
  if (ec || size != file->byte_length) {
    if (err) *err = "its size differs from the buffer's byteLength";
    return false;
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    if (err) *err = "cannot open it";
    return false;
  }
  out->assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
  return !in.bad();
}

}  // namespace penmime::gltf
