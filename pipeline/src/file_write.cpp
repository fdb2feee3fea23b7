#include "penmime/pipeline/file_write.h"

#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace penmime {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kTemporaryPrefix = ".penmime-";

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw FileWriteError(path + ": " + what + ": " + std::strerror(errno));
}

fs::path folder_of(const std::string& path) {
  const fs::path parent = fs::path(path).parent_path();
  return parent.empty() ? "." : parent;
}

mode_t current_umask() {
  const mode_t mask = ::umask(0);  // reading it means setting it
  ::umask(mask);
  return mask;
}

// A writer killed (SIGKILL, a crash) between making its temporary and
// renaming it leaves `.penmime-PID-XXXXXX` behind. Those of processes that are
// gone are removed; one of a live process may still be written.
void remove_stale_temporaries(const fs::path& folder) {
  std::error_code ec;
  for (fs::directory_iterator it(folder, ec), end; !ec && it != end; it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!name.starts_with(kTemporaryPrefix)) continue;
    pid_t pid = 0;
    const char* digits = name.data() + kTemporaryPrefix.size();
    const auto [rest, error] = std::from_chars(digits, name.data() + name.size(), pid);
    if (error != std::errc() || *rest != '-' || pid <= 0) continue;
    std::error_code ignored;
    if (::kill(pid, 0) != 0 && errno == ESRCH) fs::remove_all(it->path(), ignored);
  }
}

// The file a path names however spelled, whether it exists or not: a
// relative path is made absolute first, since weakly_canonical leaves one
// whose first part does not exist as it is.
fs::path resolved(const std::string& path) {
  std::error_code ec;
  const fs::path absolute = fs::absolute(path, ec);
  const fs::path canonical = fs::weakly_canonical(absolute, ec);
  return ec ? absolute.lexically_normal() : canonical;
}

}  // namespace

Temporary::Temporary(const std::string& output, Kind kind) {
  const fs::path folder = folder_of(output);
  remove_stale_temporaries(folder);
  std::string name =
      (folder / (std::string(kTemporaryPrefix) + std::to_string(::getpid()) + "-XXXXXX")).string();
  // mkstemp and mkdtemp create exclusively (O_EXCL: never through a link),
  // but private to the user; an output gets the mode of any new file.
  const mode_t mode = (kind == Kind::file ? 0666 : 0777) & ~current_umask();
  if (kind == Kind::file) {
    fd_ = ::mkostemp(name.data(), O_CLOEXEC);
    if (fd_ < 0 || ::fchmod(fd_, mode) != 0) fail(output, "cannot create temporary file");
  } else if (::mkdtemp(name.data()) == nullptr || ::chmod(name.c_str(), mode) != 0) {
    fail(output, "cannot create temporary folder");
  }
  path_ = std::move(name);
}

Temporary::~Temporary() {
  if (fd_ >= 0) ::close(fd_);
  if (path_.empty()) return;
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

int Temporary::close_file() {
  const int result = ::close(fd_);
  fd_ = -1;
  return result;
}

void Temporary::moved_into_place() {
  path_.clear();
}

std::string naming_output(std::string message, const std::string& temp, const std::string& output) {
  for (size_t at = message.find(temp); at != std::string::npos;
       at = message.find(temp, at + output.size()))
    message.replace(at, temp.size(), output);
  return message;
}

void write_file_atomically(const std::string& path, std::string_view contents) {
  Temporary temp(path, Temporary::Kind::file);
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(temp.fd(), contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) fail(path, "cannot write");
    done += static_cast<size_t>(n);
  }
  if (::fsync(temp.fd()) != 0 || temp.close_file() != 0) fail(path, "cannot flush");
  if (::rename(temp.path().c_str(), path.c_str()) != 0)
    fail(path, "cannot rename temporary file into place");
  temp.moved_into_place();
  // The rename itself reaches the disk with the folder. The file is in place
  // whatever this returns, so a folder that cannot be synced is no failure.
  if (const int dir = ::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
}

bool same_file(const std::string& a, const std::string& b) {
  if (a.empty() || b.empty()) return false;
  if (resolved(a) == resolved(b)) return true;
  struct stat x {};
  struct stat y {};
  return ::stat(a.c_str(), &x) == 0 && ::stat(b.c_str(), &y) == 0 && x.st_dev == y.st_dev &&
         x.st_ino == y.st_ino;
}

void check_output_path(const std::string& output, const std::vector<std::string>& inputs) {
  if (output.empty()) throw FileWriteError("an output path is empty; name a file");
  struct stat out {};
  if (::stat(output.c_str(), &out) == 0 && !S_ISREG(out.st_mode))
    throw FileWriteError(output + ": not a regular file; an output is written only as a file");
  for (const std::string& input : inputs)
    // A motion set's side files are part of it, even before SQLite makes them.
    for (const std::string side : {"", "-wal", "-shm", "-journal"}) {
      if (input.empty() || !same_file(output, input + side)) continue;
      const std::string which = !side.empty()     ? "is the " + side + " file of the input " + input
                                : input == output ? "is also an input of this command"
                                                  : "is the same file as the input " + input;
      throw FileWriteError(output + ": " + which + "; choose another output");
    }
}

}  // namespace penmime
