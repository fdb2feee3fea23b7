#pragma once
// Reading a whole file a user named (pen traces, packages, every importer):
// what is not a regular file is refused before it is read (a FIFO without a
// writer would block, /dev/zero never ends), and so is a file larger than
// kMaxInputBytes. The check is made on the file opened, so a name swapped for
// another file between the check and the read cannot slip past it. A UTF-8
// byte-order mark at the start is dropped.

#include <string>
#include <string_view>

namespace penmime {

// The file's bytes in `contents`, or the reason it was refused ("not a regular
// file", "cannot open the file", ...), without the path.
std::string read_input_file(const std::string& path, std::string& contents);

// `text` without a leading UTF-8 byte-order mark.
std::string_view without_bom(std::string_view text);

}  // namespace penmime
