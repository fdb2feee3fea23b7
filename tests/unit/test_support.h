#pragma once
// Helpers shared by the tests: where the data is, and running the command.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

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

}  // namespace penmime::test

#define PENMIME_SHARED_OR_SKIP(var, relative)               \
  std::string var = ::penmime::test::shared_data(relative); \
  if (var.empty()) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/" relative
