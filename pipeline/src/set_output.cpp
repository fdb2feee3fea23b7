#include "penmime/pipeline/set_output.h"

#include <unistd.h>

#include <cerrno>
#include <cstring>
#include <filesystem>

#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/sqlite.h"

namespace penmime {
namespace {

// `e` again, of its own type, with `temp` spelled as `output` in its message.
template <class Error>
[[noreturn]] void rethrow_naming(const Error& e, const std::string& temp,
                                 const std::string& output) {
  throw Error(naming_output(e.what(), temp, output));
}

void make_naming_output(const std::function<void(const std::string&)>& make,
                        const std::string& temp, const std::string& output) {
  try {
    make(temp);
  } catch (const ImportError& e) {
    rethrow_naming(e, temp, output);
  } catch (const SetEditError& e) {
    rethrow_naming(e, temp, output);
  } catch (const DatabaseError& e) {
    rethrow_naming(e, temp, output);
  } catch (const FileWriteError& e) {
    rethrow_naming(e, temp, output);
  }
}

// link() fails on an existing name where rename() would replace it: of two
// concurrent `set new`, one makes the set and the other is told it exists.
void place(const std::string& temp, const std::string& output, bool replace) {
  namespace fs = std::filesystem;
  if (replace) {
    // The old set's WAL must not outlive it: it would be replayed into the new file.
    for (const char* side : kSideFileSuffixes) fs::remove(output + side);
    if (::rename(temp.c_str(), output.c_str()) == 0) return;
  } else if (::link(temp.c_str(), output.c_str()) == 0) {
    return;
  } else if (errno == EEXIST) {
    throw ImportError(output + ": already exists");
  }
  throw FileWriteError(output + ": cannot move the set into place: " + std::strerror(errno));
}

}  // namespace

void write_set_atomically(const std::string& output, bool replace,
                          const std::function<void(const std::string& path)>& make) {
  // A link (dangling or not) is never replaced by a new set.
  if (!replace && std::filesystem::exists(std::filesystem::symlink_status(output)))
    throw ImportError(output + ": already exists");
  const Temporary folder(output, Temporary::Kind::folder);
  // A short name inside, whatever the output's: SQLite adds -journal to it.
  const std::string temp = folder.path() + "/set.pmset.sqlite";
  make_naming_output(make, temp, output);
  place(temp, output, replace);
}

}  // namespace penmime
