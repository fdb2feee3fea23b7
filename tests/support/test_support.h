#pragma once
// Helpers shared by the tests: where the data is, and running the command.

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/resource.h>

#include <cstdint>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

namespace penmime::test {

// Path of a file under ../shared/data, or skips the test (visibly) when the
// shared data folder is absent. CI has it, so these tests run there.
std::string shared_data(const std::string& relative);
std::string fixture(const std::string& relative);

// An empty folder of its own for the running test:
// <tmp>/penmime-<prefix>-<pid>-<test name>, emptied if a crashed run left it.
std::filesystem::path fresh_test_dir(const std::string& prefix);

struct CommandResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};
// Runs the `penmime` command with `args` (already shell-quoted as needed).
CommandResult run_penmime(const std::string& args);

// How run_penmime_child runs the command.
struct ChildOptions {
  long kill_after_us = -1;  // kill_signal after this long; never when negative
  int kill_signal = SIGKILL;
  rlim_t file_size_limit = RLIM_INFINITY;
  bool unprivileged = false;      // as nobody when the test runs as root (root ignores modes)
  std::string source_date_epoch;  // SOURCE_DATE_EPOCH in the child's environment, unless empty
  std::string stderr_path;        // where its stderr goes; empty: /dev/null (stdout always)
};
inline constexpr uid_t kNobody = 65534;
// Runs `penmime` with `args` in a forked child, no shell between (the tests
// that kill it or limit it need its own pid). Returns its exit code, or -1
// when it was killed.
int run_penmime_child(const std::vector<std::string>& args, const ChildOptions& options = {});

// `p` in single quotes, for a command line.
std::string in_quotes(const std::filesystem::path& p);
// Writes `text` to `p` as it is (binary).
void write_text(const std::filesystem::path& p, const std::string& text);
// A refusal: exit code 2 and one line on stderr that contains `part`
// (`command` names the case in a failure).
void expect_refused(const CommandResult& r, const std::string& part,
                    const std::string& command = "");

// The BVH text `bvh` with every frame line (after "Frame Time") passed through `change`.
std::string with_bvh_frames(const std::string& bvh,
                            const std::function<std::string(const std::string&)>& change);

// The names of the temporary files and folders penmime left in `folder`
// (`.penmime-*`, and the `*.tmp*` of earlier versions).
std::vector<std::string> temporary_files(const std::filesystem::path& folder);

// Every entry of `folder`, by name: a file's bytes, where a link leads
// ("-> target"), or that it is something else. Equal listings are the same
// names holding the same bytes.
std::map<std::string, std::string> folder_listing(const std::filesystem::path& folder);

// A whole file, as bytes or as a string (empty when it cannot be read).
std::vector<uint8_t> read_bytes(const std::filesystem::path& path);
std::string file_contents(const std::filesystem::path& path);

// SQL that turns a set of the current schema into one of an older `version`
// (1: no mesh, 2: no borrowed clips, 3: no history), as older penmime made it.
std::string older_schema_sql(int version);

}  // namespace penmime::test

#define PENMIME_SHARED_OR_SKIP(var, relative)               \
  std::string var = ::penmime::test::shared_data(relative); \
  if (var.empty()) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/" relative
