#include "penmime/input_file.h"

#include <filesystem>
#include <fstream>
#include <new>
#include <string_view>

#include "penmime/input_limits.h"

namespace penmime {

std::string read_input_file(const std::string& path, std::string& contents) {
  namespace fs = std::filesystem;
  std::error_code ec;
  const fs::file_status status = fs::status(path, ec);
  if (!fs::exists(status)) return "no such file";
  if (!fs::is_regular_file(status))
    return fs::is_directory(status) ? "is a folder, not a file" : "not a regular file";
  const uintmax_t size = fs::file_size(path, ec);
  if (ec) return "cannot read the file";
  if (size > kMaxInputBytes) return "larger than 1 GiB: refused";
  std::ifstream in(path, std::ios::binary);
  if (!in) return "cannot open the file";
  try {
    contents.resize(size);
  } catch (const std::bad_alloc&) {
    return "not enough memory to read the file";
  }
  in.read(contents.data(), std::streamsize(size));
  // A file that changed size meanwhile is read as far as it went.
  contents.resize(size_t(in.gcount()));
  if (in.bad()) return "cannot read the file";
  return "";
}

std::string_view without_bom(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return text;
}

}  // namespace penmime
