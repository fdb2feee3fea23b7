#include "penmime/pipeline/import_error.h"

#include "penmime/input_file.h"

namespace penmime {

void throw_import_error(const std::string& path, int line, const std::string& reason) {
  if (line > 0) throw ImportError(path + ":" + std::to_string(line) + ": " + reason);
  throw ImportError(path + ": " + reason);
}

std::string read_import_file(const std::string& path) {
  std::string bytes;
  if (const std::string reason = read_input_file(path, bytes); !reason.empty())
    throw_import_error(path, 0, reason);
  if (bytes.starts_with("version https://git-lfs.github.com/spec/"))
    throw_import_error(path, 0,
                       "a Git LFS pointer, not the file itself (fetch it with `git lfs pull`)");
  return bytes;
}

}  // namespace penmime
