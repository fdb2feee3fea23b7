#pragma once
// Nothing lost: every file penmime writes goes to a temporary name beside the
// target, is flushed to disk, and is then renamed over the target, so a crash
// or a full disk never leaves a half-written file under the final name.

#include <stdexcept>
#include <string>
#include <string_view>
#include <vector>

namespace penmime {

// The output cannot be written (no permission, disk full, ...): the command
// line reports it as bad usage, exit code 2.
class FileWriteError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Throws FileWriteError("path: reason") when the file cannot be written; the
// previous file at `path`, if any, is then left untouched. Temporary files
// that killed writers left beside `path` are removed once it is written.
void write_file_atomically(const std::string& path, std::string_view contents);

// Removes the `path.tmp-PID` files and folders of writers that were killed
// (PID no longer runs) before they could rename them to `path`.
void remove_stale_temporaries(const std::string& path);

// An output must be a new file or a regular one, and none of the command's
// inputs nor their SQLite -wal/-shm files (the same file by device and
// inode, however spelled or linked):
// throws FileWriteError("output: reason") before anything is written.
void check_output_path(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace penmime
