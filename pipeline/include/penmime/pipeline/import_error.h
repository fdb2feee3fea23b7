#pragma once
// The one error type of every reader in the pipeline: a message that is
// already the single line a user sees, `file:line: reason` where there are lines.

#include <stdexcept>
#include <string>

namespace penmime {

class ImportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// "path:line: reason" (line > 0) or "path: reason".
[[noreturn]] void throw_import_error(const std::string& path, int line, const std::string& reason);

// The bytes of the input file at `path` (penmime/input_file.h: regular files
// only, at most 1 GiB); throws ImportError("path: reason") otherwise, and for
// a Git LFS pointer, which names the file it stands for instead of holding it.
std::string read_import_file(const std::string& path);

}  // namespace penmime
