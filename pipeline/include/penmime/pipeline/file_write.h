#pragma once
// Nothing lost: every file penmime writes goes to a temporary name beside the
// target, is flushed to disk, and is then renamed over the target, so a crash
// or a full disk never leaves a half-written file under the final name.

#include <string>
#include <string_view>

namespace penmime {

// Throws std::runtime_error("path: reason") when the file cannot be written;
// the previous file at `path`, if any, is then left untouched.
void write_file_atomically(const std::string& path, std::string_view contents);

}  // namespace penmime
