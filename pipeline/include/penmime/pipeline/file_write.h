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

// A new file or folder beside an output, to be renamed onto it once whole.
// It is made exclusively (a name that exists, a planted link included, is
// never opened) under a short hidden name, `.penmime-PID-XXXXXX`, which fits
// whatever the output's own name, with the mode a new file or folder gets
// (umask). It is removed when destroyed, unless moved into place, and when
// SIGINT, SIGTERM or SIGHUP stops the process. Making one first removes the
// temporaries that killed writers (PIDs that are gone) left in the folder.
class Temporary {
 public:
  enum class Kind { file, folder };
  // Throws FileWriteError("output: reason").
  Temporary(const std::string& output, Kind kind);
  Temporary(const Temporary&) = delete;
  Temporary& operator=(const Temporary&) = delete;
  ~Temporary();

  const std::string& path() const { return path_; }
  int fd() const { return fd_; }  // the open file (Kind::file)
  int close_file();               // ::close's result
  void moved_into_place();        // renamed onto the output: no longer removed

  // Main calls it once: removes the registered temporaries on SIGINT,
  // SIGTERM and SIGHUP, then dies of the signal as before.
  static void remove_on_signals();

 private:
  static void on_signal(int signal);
  void forget();

  std::string path_;
  Kind kind_;
  int fd_ = -1;
  int slot_ = -1;
};

// `message` with the temporary's path spelled as the output it stands for,
// the name the user gave.
std::string naming_output(std::string message, const std::string& temp, const std::string& output);

// Throws FileWriteError("path: reason") when the file cannot be written; the
// previous file at `path`, if any, is then left untouched.
void write_file_atomically(const std::string& path, std::string_view contents);

// Whether two paths name one file however spelled: ".." and links resolved,
// whether the file exists yet or not, and by device and inode when it does
// (hard links).
bool same_file(const std::string& a, const std::string& b);

// An output must be a new file or a regular one, and none of the command's
// inputs nor their SQLite -wal, -shm or -journal files (same_file):
// throws FileWriteError("output: reason") before anything is written.
void check_output_path(const std::string& output, const std::vector<std::string>& inputs);

}  // namespace penmime
