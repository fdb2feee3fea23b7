// Nothing lost when writing fails (DESIGN §2 "files written to a temp name and
// renamed"): `penmime export` killed at random moments never leaves a corrupt
// package under the final name; a read-only folder or a full disk gives one
// clear line and exit code 2, and the previous package or set is intact.

#include <signal.h>
#include <sqlite3.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <thread>

#include "penmime/package.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

using test::ChildOptions;
using test::file_contents;
using test::kNobody;
using test::temporary_files;

struct ChildResult {
  int exit_code = -1;  // -1 when killed
  std::string err;
};

// Every row of every table as text: equal dumps mean equal sets.
std::string dump(const std::string& path) {
  sqlite3* db = nullptr;
  EXPECT_EQ(sqlite3_open_v2(path.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  std::string out;
  const auto each_row = [&](const std::string& sql, auto&& row) {
    sqlite3_stmt* s = nullptr;
    EXPECT_EQ(sqlite3_prepare_v2(db, sql.c_str(), -1, &s, nullptr), SQLITE_OK) << sql;
    while (sqlite3_step(s) == SQLITE_ROW) row(s);
    sqlite3_finalize(s);
  };
  std::vector<std::string> tables;
  each_row("SELECT name FROM sqlite_master WHERE type = 'table' ORDER BY name",
           [&](sqlite3_stmt* s) {
             tables.push_back(reinterpret_cast<const char*>(sqlite3_column_text(s, 0)));
           });
  for (const std::string& table : tables) {
    out += "table " + table + "\n";
    each_row("SELECT * FROM \"" + table + "\"", [&](sqlite3_stmt* s) {
      for (int c = 0; c < sqlite3_column_count(s); ++c) {
        const void* blob = sqlite3_column_blob(s, c);
        out.append(static_cast<const char*>(blob ? blob : ""), sqlite3_column_bytes(s, c));
        out += '|';
      }
      out += '\n';
    });
  }
  sqlite3_stmt* s = nullptr;
  sqlite3_prepare_v2(db, "PRAGMA integrity_check", -1, &s, nullptr);
  out += sqlite3_step(s) == SQLITE_ROW ? reinterpret_cast<const char*>(sqlite3_column_text(s, 0))
                                       : "no integrity_check result";
  sqlite3_finalize(s);
  sqlite3_close(db);
  return out;
}

class Failure : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_test_dir("failure");
    set_ = (dir_ / "studio.pmset.sqlite").string();
    ASSERT_TRUE(fs::exists(PENMIME_STUDIO_SET)) << PENMIME_STUDIO_SET;
    fs::copy_file(PENMIME_STUDIO_SET, set_);
  }
  void TearDown() override {
    fs::permissions(dir_, fs::perms::owner_all, fs::perm_options::add);
    for (const auto& entry : fs::recursive_directory_iterator(dir_))
      if (entry.is_directory()) fs::permissions(entry, fs::perms::owner_all, fs::perm_options::add);
    fs::remove_all(dir_);
  }

 public:
  // Public: the read-only checks below run it for several fixtures.
  // Its stderr kept; SOURCE_DATE_EPOCH 1 unless `options` says otherwise.
  ChildResult run(const std::vector<std::string>& args, ChildOptions options = {}) {
    options.stderr_path = (dir_ / "stderr.txt").string();
    if (options.source_date_epoch.empty()) options.source_date_epoch = "1";
    const int exit_code = test::run_penmime_child(args, options);
    return {exit_code, file_contents(options.stderr_path)};
  }

 protected:
  // Files in `folder` whose name holds the writer's temporary suffix.
  fs::path dir_;
  std::string set_;
};

// One line, naming the file that could not be written.
void expect_one_line_about(const std::string& err, const std::string& path) {
  EXPECT_EQ(std::count(err.begin(), err.end(), '\n'), 1) << err;
  EXPECT_NE(err.find(path), std::string::npos) << err;
}

TEST_F(Failure, KilledExportNeverLeavesACorruptPackage) {
  const fs::path out = dir_ / "out.pmpkg";
  // The old package and the new one differ in their build time only.
  ASSERT_EQ(run({"export", set_, "-o", out.string()}, {.source_date_epoch = "1"}).exit_code, 0);
  const std::string old_bytes = file_contents(out);
  const auto start = std::chrono::steady_clock::now();
  ASSERT_EQ(run({"export", set_, "-o", out.string()}, {.source_date_epoch = "2"}).exit_code, 0);
  const long full = long(std::chrono::duration_cast<std::chrono::microseconds>(
                             std::chrono::steady_clock::now() - start)
                             .count());
  const std::string new_bytes = file_contents(out);
  ASSERT_NE(old_bytes, new_bytes);

  std::mt19937 random(2026);
  // Up to twice the measured time: a loaded machine (the suite runs two at
  // a time) slows the killed runs, and some must still finish.
  std::uniform_int_distribution<long> moment(0, full * 2);
  int absent = 0, old = 0, replaced = 0;
  for (int i = 0; i < 30; ++i) {
    const bool had_old = i % 2 == 1;  // half the runs replace a package, half write a new one
    fs::remove(out);
    if (had_old) std::ofstream(out, std::ios::binary) << old_bytes;
    const long at = moment(random);
    SCOPED_TRACE("run " + std::to_string(i) + " killed after " + std::to_string(at) + " us of " +
                 std::to_string(full));
    run({"export", set_, "-o", out.string()}, {.kill_after_us = at, .source_date_epoch = "2"});
    if (!fs::exists(out)) {
      EXPECT_FALSE(had_old) << "the old package vanished";
      ++absent;
      continue;
    }
    const std::string bytes = file_contents(out);
    if (bytes == new_bytes) {
      ++replaced;
    } else {
      EXPECT_EQ(bytes, old_bytes) << "neither the old nor the new package";
      EXPECT_TRUE(had_old);
      ++old;
    }
    const PackageLoadResult loaded = load_package_file(out.string());
    EXPECT_TRUE(loaded) << loaded.error;
  }
  // The kill moments spread over the whole export: both outcomes happen.
  EXPECT_GT(absent + old, 0);
  EXPECT_GT(replaced, 0);
  // Killed writers leave their temporary files; the next export removes them.
  ASSERT_EQ(run({"export", set_, "-o", out.string()}).exit_code, 0);
  EXPECT_EQ(temporary_files(dir_), std::vector<std::string>{});
}

TEST_F(Failure, ExportIntoAReadOnlyFolderSaysSoAndWritesNothing) {
  // The unprivileged child must reach the set and its WAL files.
  if (getuid() == 0) {
    ASSERT_EQ(chown(dir_.c_str(), kNobody, kNobody), 0);
    ASSERT_EQ(chown(set_.c_str(), kNobody, kNobody), 0);
  }
  const fs::path locked = dir_ / "read-only";
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read |
                              fs::perms::others_exec);
  const std::string out = (locked / "out.pmpkg").string();
  const ChildResult r = run({"export", set_, "-o", out}, {.unprivileged = true});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_line_about(r.err, out);
  EXPECT_TRUE(fs::is_empty(locked));
}

TEST_F(Failure, ExportOnAFullDiskKeepsTheOldPackage) {
  const fs::path out = dir_ / "out.pmpkg";
  ASSERT_EQ(run({"export", set_, "-o", out.string()}).exit_code, 0);
  const std::string old_bytes = file_contents(out);
  // Room for a quarter of the package: the write fails with EFBIG part way
  // (penmime ignores SIGXFSZ, which once killed it and left the temporary).
  const ChildResult r = run({"export", set_, "-o", out.string()},
                            {.file_size_limit = old_bytes.size() / 4, .source_date_epoch = "2"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_line_about(r.err, out.string());
  EXPECT_NE(r.err.find("File too large"), std::string::npos) << r.err;
  EXPECT_EQ(file_contents(out), old_bytes);
  EXPECT_EQ(temporary_files(dir_), std::vector<std::string>{});
}

TEST_F(Failure, SetAddOnAFullDiskKeepsTheSet) {
  const std::string small = (dir_ / "small.pmset.sqlite").string();
  const std::string clips = PENMIME_STUDIO_CLIPS;
  ASSERT_EQ(run({"set", "new", small, "--name", "full-disk"}).exit_code, 0);
  ASSERT_EQ(run({"set", "add", small, clips + "/stand.bvh", "--module", "standing"}).exit_code, 0);
  const std::string before = dump(small);
  ASSERT_NE(before.find("\nok"), std::string::npos) << "integrity_check of the set before the add";
  // 64 KiB: room for the set's shared-memory index, not for the new clip's pages.
  const ChildResult r = run(
      {"set", "add", small, clips + "/walk.bvh", "--module", "locomotion", "--cycles", "middle"},
      {.file_size_limit = 64 * 1024});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_line_about(r.err, small);
  EXPECT_EQ(dump(small), before);
}

// ---- read-only media (issue 21 item 6) ---------------------------------

// A folder that cannot be written: the read-only commands work (the set is
// opened immutable: a WAL set is otherwise read through a -shm file beside
// it), a command that writes says the location is read-only.
void expect_read_only_location_works(Failure& f, const std::string& set, const fs::path& out,
                                     const ChildOptions& options) {
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"set", "info", set}, {"set", "validate", set}}) {
    const ChildResult r = f.run(args, options);
    EXPECT_EQ(r.exit_code, 0) << args[1] << ": " << r.err;
  }
  const ChildResult exported = f.run({"export", set, "-o", out.string()}, options);
  EXPECT_EQ(exported.exit_code, 0) << exported.err;
  EXPECT_TRUE(fs::exists(out));
  const ChildResult config = f.run({"set", "config", set, "speed_gain", "0.03"}, options);
  EXPECT_EQ(config.exit_code, 2) << config.err;
  expect_one_line_about(config.err, set);
  EXPECT_NE(config.err.find("read-only"), std::string::npos) << config.err;
}

// Checked before the families run, whether or not one fails.
TEST_F(Failure, GesturesFailuresInAReadOnlyFolderSaysItIsReadOnly) {
  const fs::path locked = dir_ / "read-only";
  fs::create_directory(locked);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::others_read |
                              fs::perms::others_exec);
  for (const fs::path& folder : {locked, locked / "f"}) {
    const ChildResult r = run({"gestures", PENMIME_STUDIO_PACKAGE, "--failures", folder.string()},
                              {.unprivileged = true});
    EXPECT_EQ(r.exit_code, 2) << r.err;
    expect_one_line_about(r.err, folder.string());
    EXPECT_NE(r.err.find("read-only"), std::string::npos) << r.err;
  }
  EXPECT_TRUE(fs::is_empty(locked));
}

TEST_F(Failure, ASetInAReadOnlyFolderIsReadAndNotWritten) {
  const fs::path locked = dir_ / "read-only";
  fs::create_directory(locked);
  const std::string set = (locked / "studio.pmset.sqlite").string();
  fs::copy_file(set_, set);
  fs::permissions(set, fs::perms::owner_read | fs::perms::group_read | fs::perms::others_read);
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read |
                              fs::perms::others_exec);
  // The package goes to a folder the unprivileged child may write.
  const fs::path out_dir = dir_ / "out";
  fs::create_directory(out_dir);
  fs::permissions(out_dir, fs::perms::all);
  if (getuid() == 0) ASSERT_EQ(chmod(dir_.c_str(), 0755), 0);
  expect_read_only_location_works(*this, set, out_dir / "studio.pmpkg", {.unprivileged = true});
  EXPECT_EQ(temporary_files(locked), std::vector<std::string>{});
  EXPECT_EQ(fs::directory_iterator(locked)->path().filename(), "studio.pmset.sqlite");
}

// Changes still in a -wal need a -shm that a read-only folder cannot get:
// the commands say so instead of "not a penmime motion set" (R1), and change nothing.
TEST_F(Failure, PendingChangesInAReadOnlyFolderAreNamedAsTheReason) {
  const fs::path locked = dir_ / "read-only";
  fs::create_directory(locked);
  const std::string set = (locked / "studio.pmset.sqlite").string();
  fs::copy_file(set_, set);
  std::ofstream(set + "-wal", std::ios::binary) << std::string(4096, 'w');
  fs::permissions(locked, fs::perms::owner_read | fs::perms::owner_exec | fs::perms::group_read |
                              fs::perms::group_exec | fs::perms::others_read |
                              fs::perms::others_exec);
  if (getuid() == 0) ASSERT_EQ(chmod(dir_.c_str(), 0755), 0);
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"set", "info", set},
        {"set", "validate", set},
        {"export", set, "-o", (dir_ / "p.pmpkg").string()}}) {
    const ChildResult r = run(args, {.unprivileged = true});
    EXPECT_EQ(r.exit_code, 2) << args[0] << ": " << r.err;
    expect_one_line_about(r.err, set);
    EXPECT_NE(r.err.find("-wal cannot be read in a read-only folder"), std::string::npos) << r.err;
  }
  EXPECT_FALSE(fs::exists(set + "-shm"));
}

// A tmpfs of its own under the test's folder, for the cases that need a
// file system of a given size or mode. Skips visibly without the right to mount.
class Tmpfs : public Failure {
 protected:
  void mount_tmpfs(const std::string& size) {
    mount_ = dir_ / "mount";
    fs::create_directory(mount_);
    if (std::system(
            ("mount -t tmpfs -o size=" + size + " tmpfs '" + mount_.string() + "' 2>/dev/null")
                .c_str()) != 0)
      GTEST_SKIP() << "cannot mount a tmpfs here (needs root and CAP_SYS_ADMIN)";
    mounted_ = true;
  }
  void TearDown() override {
    if (mounted_) std::system(("umount '" + mount_.string() + "'").c_str());
    Failure::TearDown();
  }
  fs::path mount_;
  bool mounted_ = false;
};

// Mounted read-only once the set is on it (a CD, a read-only share).
class ReadOnlyMount : public Tmpfs {
 protected:
  void SetUp() override {
    Failure::SetUp();
    mount_tmpfs("8m");
    if (!mounted_) return;
    fs::copy_file(set_, mount_ / "studio.pmset.sqlite");
    ASSERT_EQ(std::system(("mount -o remount,ro '" + mount_.string() + "'").c_str()), 0);
  }
};

TEST_F(ReadOnlyMount, ASetOnAReadOnlyMountIsReadAndNotWritten) {
  expect_read_only_location_works(*this, (mount_ / "studio.pmset.sqlite").string(),
                                  dir_ / "studio.pmpkg", {});
}

// ---- nothing partial on a full disk (issue 21 item 11) -------------------

// A 64 KiB tmpfs: too small for a new set.
class FullDisk : public Tmpfs {
 protected:
  void SetUp() override {
    Failure::SetUp();
    mount_tmpfs("64k");
  }
};

TEST_F(FullDisk, SetNewLeavesNothing) {
  // Fill the disk but a few KiB, so the new set's pages do not fit.
  const fs::path filler = mount_ / "filler";
  std::ofstream(filler, std::ios::binary) << std::string(56 * 1024, 'x');
  const std::string set = (mount_ / "new.pmset.sqlite").string();
  const ChildResult r = run({"set", "new", set, "--name", "full"});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_line_about(r.err, set);
  fs::remove(filler);
  EXPECT_EQ(fs::directory_iterator(mount_), fs::directory_iterator()) << "leftovers on the disk";
}

TEST_F(FullDisk, SynthLeavesNoPartialFolder) {
  const fs::path out = mount_ / "clips";
  const ChildResult r = run({"synth", "-o", out.string()});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_line_about(r.err, out.string());
  EXPECT_EQ(fs::directory_iterator(mount_), fs::directory_iterator()) << "leftovers on the disk";
}

// The same without mounting: a file size limit makes every write past it fail.
TEST_F(Failure, SetNewPastTheFileSizeLimitLeavesNothing) {
  const std::string set = (dir_ / "new.pmset.sqlite").string();
  const ChildResult r = run({"set", "new", set, "--name", "limited"}, {.file_size_limit = 4096});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_line_about(r.err, set);
  EXPECT_FALSE(fs::exists(set));
  EXPECT_EQ(temporary_files(dir_), std::vector<std::string>{});
}

// A synth killed before its rename leaves its temporary folder,
// .penmime-PID-XXXXXX (the second adversarial pass, S13): the next synth
// removes it once PID runs no more, and keeps the folder of a writer that
// still runs.
TEST_F(Failure, SynthRemovesTheFoldersOfKilledSynths) {
  const pid_t gone = fork();
  if (gone == 0) _exit(0);
  ASSERT_EQ(waitpid(gone, nullptr, 0), gone);
  const fs::path stale = dir_ / (".penmime-" + std::to_string(gone) + "-a1b2c3");
  const fs::path running = dir_ / (".penmime-" + std::to_string(getpid()) + "-a1b2c3");
  fs::create_directories(stale);
  test::write_text(stale / "walk.bvh", "HIERARCHY\n");
  fs::create_directories(running);
  ASSERT_EQ(run({"synth", "-o", (dir_ / "clips").string()}).exit_code, 0);
  EXPECT_FALSE(fs::exists(stale));
  EXPECT_TRUE(fs::exists(running));
}

TEST_F(Failure, SynthPastTheFileSizeLimitLeavesNoPartialFolder) {
  const fs::path out = dir_ / "clips";
  const ChildResult r = run({"synth", "-o", out.string()}, {.file_size_limit = 16 * 1024});
  EXPECT_EQ(r.exit_code, 2) << r.err;
  expect_one_line_about(r.err, out.string());
  EXPECT_FALSE(fs::exists(out));
  EXPECT_EQ(temporary_files(dir_), std::vector<std::string>{});
}

}  // namespace
}  // namespace penmime
