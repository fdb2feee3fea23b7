#include "test_support.h"

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iterator>
#include <map>
#include <sstream>
#include <thread>

namespace penmime::test {

std::string shared_data(const std::string& relative) {
  const std::filesystem::path p = std::filesystem::path(PENMIME_SHARED_DATA) / relative;
  return std::filesystem::exists(p) ? p.string() : std::string();
}

std::string fixture(const std::string& relative) {
  return (std::filesystem::path(PENMIME_FIXTURES) / relative).string();
}

std::filesystem::path fresh_test_dir(const std::string& prefix) {
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() /
      ("penmime-" + prefix + "-" + std::to_string(::getpid()) + "-" +
       ::testing::UnitTest::GetInstance()->current_test_info()->name());
  std::filesystem::remove_all(dir);
  std::filesystem::create_directories(dir);
  return dir;
}

CommandResult run_penmime(const std::string& args) {
  const auto dir =
      std::filesystem::temp_directory_path() / ("penmime-test-" + std::to_string(::getpid()) + "-" +
                                                std::to_string(reinterpret_cast<uintptr_t>(&args)));
  std::filesystem::create_directories(dir);
  const std::string cmd = std::string("'") + PENMIME_CLI + "' " + args + " >'" +
                          (dir / "out").string() + "' 2>'" + (dir / "err").string() +
                          "' </dev/null";
  const int status = std::system(cmd.c_str());
  CommandResult r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  r.out = file_contents(dir / "out");
  r.err = file_contents(dir / "err");
  std::filesystem::remove_all(dir);
  return r;
}

int run_penmime_child(const std::vector<std::string>& args, const ChildOptions& options) {
  const pid_t pid = fork();
  if (pid == 0) {
    std::vector<char*> argv{const_cast<char*>("penmime")};
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    freopen("/dev/null", "w", stdout);
    freopen(options.stderr_path.empty() ? "/dev/null" : options.stderr_path.c_str(), "w", stderr);
    if (!options.source_date_epoch.empty())
      setenv("SOURCE_DATE_EPOCH", options.source_date_epoch.c_str(), 1);
    if (options.file_size_limit != RLIM_INFINITY) {
      // SIGXFSZ keeps its default here: penmime itself ignores it, so that
      // write() past the limit fails with EFBIG instead of killing it.
      const rlimit limit{options.file_size_limit, options.file_size_limit};
      if (setrlimit(RLIMIT_FSIZE, &limit) != 0) _exit(126);
    }
    if (options.unprivileged && getuid() == 0 && (setgid(kNobody) != 0 || setuid(kNobody) != 0))
      _exit(126);
    execv(PENMIME_CLI, argv.data());
    _exit(127);
  }
  if (options.kill_after_us >= 0) {
    std::this_thread::sleep_for(std::chrono::microseconds(options.kill_after_us));
    kill(pid, options.kill_signal);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::vector<std::string> temporary_files(const std::filesystem::path& folder) {
  std::vector<std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(folder))
    if (const std::string name = entry.path().filename().string();
        name.starts_with(".penmime-") || name.find(".tmp") != std::string::npos)
      found.push_back(name);
  return found;
}

std::map<std::string, std::string> folder_listing(const std::filesystem::path& folder) {
  std::map<std::string, std::string> found;
  for (const auto& entry : std::filesystem::directory_iterator(folder)) {
    const std::string name = entry.path().filename().string();
    if (entry.is_symlink())
      found[name] = "-> " + std::filesystem::read_symlink(entry.path()).string();
    else if (entry.is_regular_file())
      found[name] = file_contents(entry.path());
    else
      found[name] = "(not a regular file)";
  }
  return found;
}

std::vector<uint8_t> read_bytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string file_contents(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

std::string in_quotes(const std::filesystem::path& p) {
  return "'" + p.string() + "'";
}

void write_text(const std::filesystem::path& p, const std::string& text) {
  std::ofstream(p, std::ios::binary) << text;
}

void expect_refused(const CommandResult& r, const std::string& part, const std::string& command) {
  EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
  EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << command << ": " << r.err;
  EXPECT_NE(r.err.find(part), std::string::npos) << command << ": " << r.err;
}

std::string with_bvh_frames(const std::string& bvh,
                            const std::function<std::string(const std::string&)>& change) {
  std::istringstream in(bvh);
  std::string line, out;
  bool frames = false;
  while (std::getline(in, line)) {
    if (frames && !line.empty()) line = change(line);
    if (line.starts_with("Frame Time")) frames = true;
    out += line + "\n";
  }
  return out;
}

std::string older_schema_sql(int version) {
  std::string sql;
  if (version < 4) {
    for (const char* table : {"joint", "clip", "contact", "module", "example", "keyframe",
                              "parameter", "config", "mesh", "borrowed"})
      for (const char* op : {"insert", "delete", "update"})
        sql += std::string("DROP TRIGGER history_") + table + "_" + op + "; ";
    sql += "DROP TABLE history_value; DROP TABLE history_change; DROP TABLE history; ";
  }
  if (version < 3) sql += "DROP TABLE borrowed; ";
  if (version < 2) sql += "DROP TABLE mesh; ";
  return sql + "UPDATE meta SET value = '" + std::to_string(version) +
         "' WHERE key = 'schema_version'; ";
}

}  // namespace penmime::test
