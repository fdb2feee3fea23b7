#include "penmime/pipeline/file_write.h"

#include <dirent.h>
#include <fcntl.h>
#include <signal.h>
#include <stdlib.h>
#include <sys/stat.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <cerrno>
#include <charconv>
#include <cstring>
#include <filesystem>
#include <stdexcept>

#include "penmime/pipeline/sqlite.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kTemporaryPrefix = ".penmime-";

// The temporaries a signal handler removes: fixed slots, since the handler
// may neither allocate nor lock. A few are alive at once (synth: its folder
// and the file being written in it).
std::array<std::atomic<const Temporary*>, 32> g_registered{};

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

bool is_dot_or_dot_dot(const char* name) {
  return name[0] == '.' && (name[1] == '\0' || (name[1] == '.' && name[2] == '\0'));
}

// What the open folder `dir` holds, folders too, with only calls a signal
// handler may make. Entries removed while reading may shift the listing, so
// it is read again until nothing more is removed.
void remove_contents(int dir) {
  alignas(dirent64) char buffer[4096];
  for (bool removed = true; removed && ::lseek(dir, 0, SEEK_SET) == 0;) {
    removed = false;
    for (ssize_t n; (n = ::getdents64(dir, buffer, sizeof buffer)) > 0;)
      for (ssize_t at = 0; at < n;) {
        const auto* entry = reinterpret_cast<const dirent64*>(buffer + at);
        at += entry->d_reclen;
        if (is_dot_or_dot_dot(entry->d_name)) continue;
        if (::unlinkat(dir, entry->d_name, 0) == 0) {
          removed = true;
        } else if (errno == EISDIR) {
          const int sub =
              ::openat(dir, entry->d_name, O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
          if (sub >= 0) {
            remove_contents(sub);
            ::close(sub);
          }
          removed |= ::unlinkat(dir, entry->d_name, AT_REMOVEDIR) == 0;
        }
      }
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

// Where the link at `path` leads, link after link (a relative one from its
// own folder), whether anything is there or not.
std::string link_destination(const std::string& path) {
  fs::path p = fs::absolute(path);
  for (int hop = 0; hop < 40; ++hop) {  // the kernel stops at 40 too
    std::error_code ec;
    if (!fs::is_symlink(fs::symlink_status(p, ec))) break;
    const fs::path target = fs::read_symlink(p, ec);
    if (ec) break;
    p = target.is_absolute() ? target : p.parent_path() / target;
  }
  return resolved(p.string()).string();
}

}  // namespace

Temporary::Temporary(const std::string& output, Kind kind) : kind_(kind) {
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
  for (size_t i = 0; i < g_registered.size() && slot_ < 0; ++i) {
    const Temporary* none = nullptr;
    if (g_registered[i].compare_exchange_strong(none, this)) slot_ = static_cast<int>(i);
  }
}

Temporary::~Temporary() {
  if (fd_ >= 0) ::close(fd_);
  if (path_.empty()) return;
  forget();
  std::error_code ignored;
  fs::remove_all(path_, ignored);
}

int Temporary::close_file() {
  const int result = ::close(fd_);
  fd_ = -1;
  return result;
}

void Temporary::moved_into_place() {
  forget();
  path_.clear();
}

void Temporary::forget() {
  if (slot_ >= 0) g_registered[slot_].store(nullptr);
  slot_ = -1;
}

void Temporary::on_signal(int signal) {
  for (const std::atomic<const Temporary*>& slot : g_registered) {
    const Temporary* t = slot.load();
    if (t == nullptr) continue;
    if (t->kind_ == Kind::folder) {
      if (const int dir = ::open(t->path_.c_str(), O_RDONLY | O_DIRECTORY | O_NOFOLLOW | O_CLOEXEC);
          dir >= 0) {
        remove_contents(dir);
        ::close(dir);
      }
      ::rmdir(t->path_.c_str());
    } else {
      ::unlink(t->path_.c_str());
    }
  }
  ::raise(signal);  // SA_RESETHAND restored the default: the process dies of it when this returns
}

void Temporary::remove_on_signals() {
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    struct sigaction action {};
    // A signal ignored when penmime started (nohup) stays ignored.
    if (::sigaction(signal, nullptr, &action) != 0 || action.sa_handler == SIG_IGN) continue;
    action.sa_handler = on_signal;
    action.sa_flags = SA_RESETHAND;
    sigemptyset(&action.sa_mask);
    ::sigaction(signal, &action, nullptr);
  }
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
  const bool link = ::lstat(output.c_str(), &out) == 0 && S_ISLNK(out.st_mode);
  if (!link && ::stat(output.c_str(), &out) == 0 && !S_ISREG(out.st_mode))
    throw FileWriteError(output + ": not a regular file; an output is written only as a file");
  // A dangling link resolves to nothing on disk: where it points is compared too.
  const std::string destination = link ? link_destination(output) : output;
  for (const std::string& input : inputs)
    // A motion set's side files are part of it, even before SQLite makes
    // them; beside the file a link names, too, where SQLite puts them.
    for (const std::string side : kDatabaseFileSuffixes) {
      if (input.empty()) continue;
      const std::string beside_target = resolved(input).string() + side;
      const auto names = [&](const std::string& path) {
        return same_file(path, input + side) || same_file(path, beside_target);
      };
      const std::string file =
          side.empty() ? "the input " + input : "the " + side + " file of the input " + input;
      std::string which;
      if (names(output))
        which = !side.empty()     ? "is " + file
                : input == output ? "is also an input of this command"
                                  : "is the same file as " + file;
      else if (link && names(destination))
        which = "is a symbolic link to " + file;
      else
        continue;
      throw FileWriteError(output + ": " + which + "; choose another output");
    }
  // Renamed over, a link would be replaced by the file: an output is a new
  // file or a regular one, never a link (even to a regular file).
  if (link)
    throw FileWriteError(
        output + ": is a symbolic link; an output is written only as a new or regular file");
}

}  // namespace penmime
