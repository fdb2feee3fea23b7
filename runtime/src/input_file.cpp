#include "penmime/input_file.h"

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <new>
#include <string_view>

#include "penmime/input_limits.h"

namespace penmime {

std::string read_input_file(const std::string& path, std::string& contents) {
  // Opened without blocking (a FIFO without a writer), then checked through
  // its descriptor: the file checked is the file read.
  const int fd = ::open(path.c_str(), O_RDONLY | O_NONBLOCK | O_CLOEXEC | O_NOCTTY);
  if (fd < 0) return errno == ENOENT ? "no such file" : "cannot open the file";
  const auto refuse = [fd](const char* reason) {
    ::close(fd);
    return std::string(reason);
  };
  struct stat status;
  if (::fstat(fd, &status) != 0) return refuse("cannot read the file");
  if (!S_ISREG(status.st_mode))
    return refuse(S_ISDIR(status.st_mode) ? "is a folder, not a file" : "not a regular file");
  const uintmax_t size = uintmax_t(status.st_size);
  if (size > kMaxInputBytes) return refuse("larger than 1 GiB: refused");
  try {
    contents.resize(size);
  } catch (const std::bad_alloc&) {
    return refuse("not enough memory to read the file");
  }
  // A file that changed size meanwhile is read as far as it went, never beyond its size.
  size_t done = 0;
  while (done < size) {
    const ssize_t n = ::read(fd, contents.data() + done, size - done);
    if (n < 0 && errno == EINTR) continue;
    if (n < 0) return refuse("cannot read the file");
    if (n == 0) break;
    done += size_t(n);
  }
  contents.resize(done);
  ::close(fd);
  return "";
}

std::string_view without_bom(std::string_view text) {
  if (text.starts_with("\xEF\xBB\xBF")) text.remove_prefix(3);
  return text;
}

}  // namespace penmime
