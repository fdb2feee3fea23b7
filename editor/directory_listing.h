#pragma once
// What a folder holds, as the editor's file browser shows it: folders first,
// then the files a caller can open, each group by name. No widgets here, so
// tests list folders without a window.

#include <cstdint>
#include <filesystem>
#include <span>
#include <string>
#include <string_view>
#include <vector>

namespace penmime::editor {

struct DirectoryEntry {
  std::string name;
  bool is_directory = false;
  uintmax_t size = 0;  // bytes; 0 for folders
};

// The entries of `dir` whose extension (lower case, with the dot) is one of
// `extensions`, plus every folder; hidden entries (".name") are left out.
// Throws std::filesystem::filesystem_error when `dir` cannot be read.
std::vector<DirectoryEntry> list_directory(const std::filesystem::path& dir,
                                           std::span<const std::string_view> extensions);

// True when `path`'s extension, in lower case, is one of `extensions`.
bool has_extension(const std::filesystem::path& path, std::span<const std::string_view> extensions);

}  // namespace penmime::editor
