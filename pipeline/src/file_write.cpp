#include "penmime/pipeline/file_write.h"

#include <fcntl.h>
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <stdexcept>

namespace penmime {
namespace {

[[noreturn]] void fail(const std::string& path, const std::string& what) {
  throw FileWriteError(path + ": " + what + ": " + std::strerror(errno));
}

std::filesystem::path folder_of(const std::string& path) {
  const std::filesystem::path parent = std::filesystem::path(path).parent_path();
  return parent.empty() ? "." : parent;
}

}  // namespace

// A writer killed between creating its temporary file (or folder) and
// renaming it leaves `path.tmp-PID` behind. Those of processes that are gone
// are removed; one of a live process may still be written.
void remove_stale_temporaries(const std::string& path) {
  const std::string prefix = std::filesystem::path(path).filename().string() + ".tmp-";
  std::error_code ec;
  for (std::filesystem::directory_iterator it(folder_of(path), ec), end; !ec && it != end;
       it.increment(ec)) {
    const std::string name = it->path().filename().string();
    if (!name.starts_with(prefix)) continue;
    pid_t pid = 0;
    const char* digits = name.data() + prefix.size();
    const auto [rest, error] = std::from_chars(digits, name.data() + name.size(), pid);
    if (error != std::errc() || rest != name.data() + name.size() || pid <= 0) continue;
    std::error_code ignored;
    if (::kill(pid, 0) != 0 && errno == ESRCH) std::filesystem::remove_all(it->path(), ignored);
  }
}

void write_file_atomically(const std::string& path, std::string_view contents) {
  const std::string temp = path + ".tmp-" + std::to_string(::getpid());
  const int fd = ::open(temp.c_str(), O_WRONLY | O_CREAT | O_TRUNC | O_CLOEXEC, 0644);
  if (fd < 0) fail(path, "cannot create temporary file");
  size_t done = 0;
  while (done < contents.size()) {
    const ssize_t n = ::write(fd, contents.data() + done, contents.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int saved = errno;
      ::close(fd);
      ::unlink(temp.c_str());
      errno = saved;
      fail(path, "cannot write");
    }
    done += static_cast<size_t>(n);
  }
  if (::fsync(fd) != 0 || ::close(fd) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    errno = saved;
    fail(path, "cannot flush");
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int saved = errno;
    ::unlink(temp.c_str());
    errno = saved;
    fail(path, "cannot rename temporary file into place");
  }
  // The rename itself reaches the disk with the folder. The file is in place
  // whatever this returns, so a folder that cannot be synced is no failure.
  if (const int dir = ::open(folder_of(path).c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
      dir >= 0) {
    ::fsync(dir);
    ::close(dir);
  }
  remove_stale_temporaries(path);
}

void check_output_path(const std::string& output, const std::vector<std::string>& inputs) {
  if (output.empty()) throw FileWriteError("an output path is empty; name a file");
  // A set's -wal and -shm belong to it even before SQLite makes them.
  std::error_code ec;
  const std::filesystem::path wanted = std::filesystem::weakly_canonical(output, ec);
  for (const std::string& input : inputs)
    for (const char* side : {"-wal", "-shm"})
      if (!input.empty() && !ec && std::filesystem::weakly_canonical(input + side, ec) == wanted &&
          !ec)
        throw FileWriteError(output + ": is the " + side + " file of the input " + input +
                             "; choose another output");
  struct stat out {};
  if (::stat(output.c_str(), &out) != 0)
    return;  // a new file (or one that cannot be made: said when written)
  if (!S_ISREG(out.st_mode))
    throw FileWriteError(output + ": not a regular file; an output is written only as a file");
  for (const std::string& input : inputs)
    // A motion set's write-ahead log and shared memory are part of it.
    for (const std::string& part : {input, input + "-wal", input + "-shm"}) {
      struct stat in {};
      if (input.empty() || ::stat(part.c_str(), &in) != 0 || in.st_dev != out.st_dev ||
          in.st_ino != out.st_ino)
        continue;
      throw FileWriteError(output +
                           (part == output ? ": is also an input of this command"
                                           : ": is the same file as the input " + part) +
                           "; choose another output");
    }
}

}  // namespace penmime
