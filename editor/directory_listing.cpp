#include "directory_listing.h"

#include <algorithm>
#include <cctype>

namespace penmime::editor {

bool has_extension(const std::filesystem::path& path,
                   std::span<const std::string_view> extensions) {
  std::string ext = path.extension().string();
  std::transform(ext.begin(), ext.end(), ext.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return std::find(extensions.begin(), extensions.end(), ext) != extensions.end();
}

std::vector<DirectoryEntry> list_directory(const std::filesystem::path& dir,
                                           std::span<const std::string_view> extensions) {
  namespace fs = std::filesystem;
  std::vector<DirectoryEntry> out;
  for (const fs::directory_entry& e : fs::directory_iterator(dir)) {
    std::string name = e.path().filename().string();
    if (name.empty() || name.front() == '.') continue;
    std::error_code ec;  // a dangling link or a vanished file is simply not listed
    const bool is_directory = e.is_directory(ec);
    if (ec) continue;
    if (!is_directory && !(e.is_regular_file(ec) && has_extension(e.path(), extensions))) continue;
    const uintmax_t size = is_directory ? 0 : e.file_size(ec);
    out.push_back({std::move(name), is_directory, ec ? 0 : size});
  }
  std::sort(out.begin(), out.end(), [](const DirectoryEntry& a, const DirectoryEntry& b) {
    return a.is_directory != b.is_directory ? a.is_directory : a.name < b.name;
  });
  return out;
}

}  // namespace penmime::editor
