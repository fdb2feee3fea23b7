#pragma once
// A new motion set (`set new`, `build`) is made whole under a temporary name
// and then moved onto its output, so concurrent writers of one output each
// leave a complete set or fail, and a failure leaves nothing behind.

#include <functional>
#include <string>

namespace penmime {

// Calls `make(path)` to make the set at a path inside a private temporary
// folder beside `output` (file_write.h), where SQLite's -wal, -shm and
// -journal of it and of any set made beside it stay too; then moves the set
// onto `output`, replacing a set already there only when `replace`. Errors
// name `output`, not the temporary; the folder is removed in every case.
void write_set_atomically(const std::string& output, bool replace,
                          const std::function<void(const std::string& path)>& make);

}  // namespace penmime
