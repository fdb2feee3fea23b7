// A motion-set database is untrusted input like any file (issue 21 items 5,
// 10): rows the schema's checks should have kept out (a hand-edited file, a
// tool that bypassed them) are refused when read, with one line naming the
// set and exit code 2, never a crash or a bare bad_alloc. Each case corrupts
// a copy of the studio set with SQL, checks switched off where needed.

#include <sqlite3.h>
#include <sys/stat.h>

#include <cstring>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "penmime/pipeline/motion_set_db.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using test::run_penmime;

class HostileSet : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = test::fresh_test_dir("hostile-set");
    set_ = (dir_ / "studio.pmset.sqlite").string();
    out_ = test::fresh_test_dir("hostile-set-out");
    ASSERT_TRUE(fs::exists(PENMIME_STUDIO_SET)) << PENMIME_STUDIO_SET;
    fs::copy_file(PENMIME_STUDIO_SET, set_);
  }
  void TearDown() override {
    fs::remove_all(dir_);
    fs::remove_all(out_);
  }

  // Runs `sql` on the copy with CHECK constraints and foreign keys off.
  void corrupt(const std::string& sql) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(set_.c_str(), &db), SQLITE_OK);
    char* error = nullptr;
    const std::string all =
        "PRAGMA ignore_check_constraints = ON; PRAGMA foreign_keys = OFF; " + sql;
    EXPECT_EQ(sqlite3_exec(db, all.c_str(), nullptr, nullptr, &error), SQLITE_OK)
        << (error ? error : "") << "\n"
        << sql;
    sqlite3_free(error);
    sqlite3_close(db);
  }

  // Float `index` of the first clip's frames becomes `bits` (written through
  // the C API: SQL's || would turn the BLOB into text).
  void corrupt_first_float(uint32_t bits, size_t index = 0) {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(set_.c_str(), &db), SQLITE_OK);
    sqlite3_stmt* s = nullptr;
    sqlite3_prepare_v2(db, "SELECT id, frames FROM clip ORDER BY id LIMIT 1", -1, &s, nullptr);
    ASSERT_EQ(sqlite3_step(s), SQLITE_ROW);
    const int64_t id = sqlite3_column_int64(s, 0);
    std::string frames(static_cast<const char*>(sqlite3_column_blob(s, 1)),
                       sqlite3_column_bytes(s, 1));
    sqlite3_finalize(s);
    std::memcpy(frames.data() + index * sizeof bits, &bits, sizeof bits);
    sqlite3_prepare_v2(db, "UPDATE clip SET frames = ? WHERE id = ?", -1, &s, nullptr);
    sqlite3_bind_blob(s, 1, frames.data(), int(frames.size()), SQLITE_TRANSIENT);
    sqlite3_bind_int64(s, 2, id);
    EXPECT_EQ(sqlite3_step(s), SQLITE_DONE);
    sqlite3_finalize(s);
    sqlite3_close(db);
  }

  // Every command that reads or edits the set refuses it with one line about
  // it, and leaves the file as it was: the rows are checked when it is opened.
  void expect_every_read_refused(const std::string& part) {
    const std::string set = "'" + set_ + "'";
    const std::string package = "'" + (dir_ / "out.pmpkg").string() + "'";
    const std::string before = test::file_contents(set_);
    const std::vector<std::string> commands{
        "set info --json " + set,
        "export " + set + " -o " + package,
        "set validate " + set,
        "set config " + set + " speed_gain 0.5",
        "set param " + set + " walk speed 1",
        "set param " + set + " walk speed --clear",
        "set mark " + set + " --auto",
        "set mark " + set + " --auto --example walk",
        "set analyze " + set,
        "set unborrow " + set,
        "set add " + set + " '" + test::fixture("stick_figure.bvh") + "' --units 0.01"};
    for (const std::string& command : commands) {
      const test::CommandResult r = run_penmime(command);
      EXPECT_EQ(r.exit_code, 2) << command << ": " << r.err;
      EXPECT_EQ(std::count(r.err.begin(), r.err.end(), '\n'), 1) << command << ": " << r.err;
      EXPECT_NE(r.err.find(set_ + ": the set is damaged: "), std::string::npos)
          << command << ": " << r.err;
      EXPECT_NE(r.err.find(part), std::string::npos) << command << ": " << r.err;
    }
    EXPECT_FALSE(fs::exists(dir_ / "out.pmpkg"));
    EXPECT_TRUE(test::file_contents(set_) == before) << "the set changed";
  }

  // A check every open makes, read or write: one command of each refuses the
  // set with one line naming it, and the file stays as it was.
  void expect_open_refused(const std::string& part) {
    const std::string before = test::file_contents(set_);
    for (const std::string& command :
         {"set info '" + set_ + "'", "set config '" + set_ + "' speed_gain 0.5"}) {
      const test::CommandResult r = run_penmime(command);
      test::expect_refused(r, set_ + ": the set is damaged: " + part, command);
    }
    EXPECT_TRUE(test::file_contents(set_) == before) << "the set changed";
  }

  // The -wal bytes a writer that crashed after running `sql` on `database`
  // (WAL mode, no checkpoint) leaves; `database` itself is left as it was.
  static std::string wal_of(const std::string& database, const std::string& sql) {
    sqlite3* db = nullptr;
    EXPECT_EQ(sqlite3_open(database.c_str(), &db), SQLITE_OK);
    const std::string all = "PRAGMA journal_mode = WAL; PRAGMA wal_autocheckpoint = 0; " + sql;
    EXPECT_EQ(sqlite3_exec(db, all.c_str(), nullptr, nullptr, nullptr), SQLITE_OK) << sql;
    const std::string wal = test::file_contents(database + "-wal");
    EXPECT_FALSE(wal.empty());
    sqlite3_close(db);
    return wal;
  }

  // Runs each of `commands` on the set: it exits `exit_code` and leaves the
  // set's folder exactly as it found it (the same names, the same bytes).
  void expect_folder_kept(const std::vector<std::string>& commands, int exit_code) {
    const std::map<std::string, std::string> before = test::folder_listing(dir_);
    for (const std::string& command : commands) {
      const test::CommandResult r = run_penmime(command);
      EXPECT_EQ(r.exit_code, exit_code) << command << ": " << r.err;
      if (exit_code == 2) test::expect_refused(r, set_, command);
      const std::map<std::string, std::string> after = test::folder_listing(dir_);
      for (const auto& [name, bytes] : after)
        if (!before.count(name)) ADD_FAILURE() << command << " made " << name;
      for (const auto& [name, bytes] : before)
        if (!after.count(name))
          ADD_FAILURE() << command << " removed " << name;
        else if (after.at(name) != bytes)
          ADD_FAILURE() << command << " changed " << name;
    }
  }

  // The read-only commands, writing what they write outside the set's folder.
  std::vector<std::string> reading_commands() const {
    const std::string set = "'" + set_ + "'";
    return {"set info " + set, "set info --json " + set, "set validate " + set,
            "export " + set + " -o '" + (out_ / "out.pmpkg").string() + "'"};
  }

  fs::path dir_;
  std::string set_;
  fs::path out_;
};

TEST_F(HostileSet, TheCopyReadsUnchanged) {
  const test::CommandResult r = run_penmime("set info '" + set_ + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
}

TEST_F(HostileSet, AnExampleWhoseLastFrameRunsPastItsClip) {
  corrupt("UPDATE example SET last_frame = 100000 WHERE id = (SELECT MIN(id) FROM example)");
  expect_every_read_refused("'s last frame (its clip has ");
}

TEST_F(HostileSet, AModuleKindOutsideTheSchemasList) {
  corrupt("UPDATE module SET kind = 'dance' WHERE id = (SELECT MIN(id) FROM module)");
  expect_every_read_refused("module kind 'dance' is not one of the schema's");
  const test::CommandResult analyze = run_penmime("set analyze '" + set_ + "'");
  EXPECT_EQ(analyze.exit_code, 2) << analyze.err;
}

TEST_F(HostileSet, FrameCountsNear2To31And2To63) {
  for (const char* count : {"2147483647", "2147483648", "9223372036854775807", "-1"}) {
    SetUp();
    corrupt(std::string("UPDATE clip SET frame_count = ") + count);
    expect_every_read_refused("frame count is ");
    TearDown();
  }
}

// fuzz_motion_set's first find: 2.7e-322 s reached the blending (SEGV).
TEST_F(HostileSet, FrameTimesOutsideTheLimits) {
  for (const char* seconds : {"2.7e-322", "1e-300", "1e300"}) {
    SetUp();
    corrupt(std::string("UPDATE clip SET frame_time = ") + seconds);
    expect_every_read_refused("s is outside 1e-4 to 10 s");
    TearDown();
  }
}

TEST_F(HostileSet, AFramesBlobOfTheWrongSize) {
  corrupt("UPDATE clip SET frames = substr(frames, 1, 100)");
  expect_every_read_refused("a frames BLOB of a wrong size");
}

TEST_F(HostileSet, NonFiniteFramesAndValues) {
  corrupt_first_float(0x7fc00000);  // NaN
  expect_every_read_refused("a rotation that is not a unit quaternion");
}

TEST_F(HostileSet, AJointWhoseParentComesAfterIt) {
  corrupt("UPDATE joint SET parent = 1000 WHERE idx = 3");
  expect_every_read_refused("joint 3's parent is 1000");
}

TEST_F(HostileSet, UnknownKeyframeKindsAndParameterNames) {
  corrupt("UPDATE keyframe SET kind = 'cartwheel'");
  expect_every_read_refused("kind 'cartwheel' is not one of the schema's");
  SetUp();
  corrupt("UPDATE parameter SET name = 'wobble' WHERE rowid = (SELECT MIN(rowid) FROM parameter)");
  expect_every_read_refused("'wobble' is not one of the schema's");
}

// Found by the fifth adversarial pass: `height` (a jump's) on the standing
// example 'stand' was shown by `set info` and went into the package.
TEST_F(HostileSet, AParameterOfAnotherModule) {
  corrupt(
      "INSERT INTO parameter(example_id, name, value, source) SELECT e.id, 'height', 0.1, "
      "'computed' FROM example e WHERE e.name = 'stand'");
  expect_every_read_refused(
      "example 'stand' has a parameter 'height', which is no parameter of module standing");
}

TEST_F(HostileSet, ConfigAndParameterValuesOutOfBounds) {
  corrupt("INSERT OR REPLACE INTO config(key, value) VALUES ('speed_gain', 1e308)");
  expect_every_read_refused("config: speed_gain: 1e+308 is outside 0 to 1");
  SetUp();
  corrupt("UPDATE parameter SET value = 1e999");  // +infinity
  expect_every_read_refused("'s value is not a finite number");
}

// Rows the schema's CHECKs, its foreign keys or the package's limits forbid,
// found by the adversarial pass: each was exported (or edited) before.
TEST_F(HostileSet, RowsTheSchemaOrTheLimitsForbid) {
  const struct {
    const char* sql;
    const char* part;
  } cases[] = {
      {"UPDATE parameter SET value = 10001", "a parameter value must be a number from -10000"},
      {"UPDATE parameter SET source = 'magic'", "of an unknown source"},
      {"UPDATE example SET mirrored = 5", "has a bad mirrored flag"},
      {"UPDATE example SET module_id = 999 WHERE name = 'walk'", "a missing module or clip"},
      {"UPDATE example SET clip_id = 999 WHERE name = 'walk'", "a missing module or clip"},
      {"DELETE FROM module WHERE kind = 'jump'", "a missing module or clip"},
      {"UPDATE example SET name = '' WHERE name = 'walk'", "'s name is empty"},
      {"UPDATE example SET name = 'wa' || char(27) || 'lk' WHERE name = 'walk'",
       "has a control character"},
      {"UPDATE example SET name = CAST(x'77ff6c6b' AS TEXT) WHERE name = 'walk'",
       "is not valid UTF-8"},
      {"UPDATE clip SET name = 'c' || char(7)", "'s name has a control character"},
      {"INSERT INTO config(key, value) VALUES ('speed' || char(7), 1)",
       "config key with a control character"},
      {"UPDATE keyframe SET idx = -1 WHERE idx = 0", "keyframe indices with gaps"},
      {"UPDATE keyframe SET frame = 1e308 WHERE idx = 1", "out of order or outside its clip"},
      {"UPDATE keyframe SET frame = -50 WHERE idx = 0", "out of order or outside its clip"},
      {"UPDATE keyframe SET frame = (SELECT k.frame - 0.5 FROM keyframe k WHERE k.example_id = "
       "keyframe.example_id AND k.idx = 0) WHERE idx = 1",
       "out of order or outside its clip"},
      {"UPDATE contact SET foot = 'middle' WHERE rowid = (SELECT MIN(rowid) FROM contact)",
       "is of foot 'middle'"},
      {"UPDATE contact SET last_frame = 100000", "a foot contact outside its clip"},
      {"UPDATE joint SET idx = 100 WHERE idx = (SELECT MAX(idx) FROM joint)",
       "the joints' indices are not 0 to"},
      {"UPDATE joint SET offset_y = 1e308 WHERE idx = 2", "joint 2's offset is beyond ±10000 m"},
      {"UPDATE clip SET world_frame = '{'", "'s world_frame is not JSON"},
      {"UPDATE meta SET value = 'set' || char(27) WHERE key = 'name'",
       "the set's name has a control character"},
  };
  for (const auto& [sql, part] : cases) {
    SCOPED_TRACE(sql);
    SetUp();
    corrupt(sql);
    expect_every_read_refused(part);
    TearDown();
  }
}

// Through writable_schema a table loses STRICT (and then holds '43abc' as a
// frame count), a column is renamed, or a table gains a CHECK or DEFAULT of
// its own: the tables must be the schema's.
TEST_F(HostileSet, TablesThatAreNotTheSchemas) {
  const struct {
    const char* sql;
    const char* part;
  } cases[] = {
      {"PRAGMA writable_schema = ON; UPDATE sqlite_master SET sql = replace(sql, ') STRICT', ')') "
       "WHERE name = 'clip'",
       "its table 'clip' differs from the schema's"},
      {"ALTER TABLE clip RENAME COLUMN frames TO f", "its table 'clip' differs from the schema's"},
      {"DROP TABLE borrowed", "its table 'borrowed' is missing"},
      // A CHECK of the file's own runs on every write (adversarial pass 6: one
      // of randomblob(9e8) took 2.85 GB per `set config`).
      {"PRAGMA writable_schema = ON; UPDATE sqlite_master SET sql = replace(sql, 'value REAL NOT "
       "NULL', 'value REAL NOT NULL CHECK (length(randomblob(16)) = 16)') WHERE name = 'config'",
       "its table 'config' differs from the schema's"},
      {"PRAGMA writable_schema = ON; UPDATE sqlite_master SET sql = replace(sql, 'value REAL NOT "
       "NULL', 'value REAL NOT NULL DEFAULT (randomblob(16))') WHERE name = 'config'",
       "its table 'config' differs from the schema's"},
  };
  for (const auto& [sql, part] : cases) {
    SCOPED_TRACE(sql);
    SetUp();
    corrupt(sql);
    expect_open_refused(part);
    TearDown();
  }
}

// A UNIQUE index on config(value) made `set config` update the row of another
// key whose value was the same, exit 0 and store nothing.
TEST_F(HostileSet, AnIndexPenmimeDoesNotMake) {
  corrupt(
      "CREATE UNIQUE INDEX ux ON config(value); INSERT OR REPLACE INTO config VALUES ('turn_gain', "
      "0.5); "
      "DELETE FROM config WHERE key = 'speed_gain'");
  expect_open_refused("'ux' is an index penmime does not make");
}

// An older set was migrated and committed before it was checked: a trigger
// of its own emptied every clip during the migration, and a damaged set was
// rewritten as the current version, then refused.
TEST_F(HostileSet, AnOlderSetIsCheckedBeforeItIsMigrated) {
  const std::string version_2 = test::older_schema_sql(2);
  corrupt(version_2 + "CREATE TRIGGER tr AFTER UPDATE ON meta BEGIN DELETE FROM clip; END");
  expect_open_refused("'tr' is a trigger or view penmime does not make");
  TearDown();
  SetUp();
  corrupt(version_2 + "INSERT INTO config VALUES ('speed_gain', 5)");
  const std::string before = test::file_contents(set_);
  test::expect_refused(run_penmime("set config '" + set_ + "' turn_gain 0.5"),
                       set_ + ": the set is damaged: config: speed_gain: 5 is outside");
  EXPECT_TRUE(test::file_contents(set_) == before) << "the set changed";
}

// The migration commits with the command's edit, and not without one.
TEST_F(HostileSet, AnOlderSetIsMigratedWithTheEdit) {
  corrupt(test::older_schema_sql(2));
  const std::string before = test::file_contents(set_);
  EXPECT_EQ(run_penmime("set config '" + set_ + "' no_such_key 0.5").exit_code, 2);
  EXPECT_TRUE(test::file_contents(set_) == before) << "a refused edit migrated the set";
  EXPECT_EQ(run_penmime("set config '" + set_ + "' speed_gain 0.5").exit_code, 0);
  EXPECT_EQ(MotionSetDb::open(set_, false).config().speed_gain, 0.5f);
}

// A -wal or -shm that was a link or folder gave SQLite's "unable to open
// database file", and a FIFO -wal gave "disk I/O error" and was deleted.
TEST_F(HostileSet, SideFilesThatAreNotRegularFiles) {
  const fs::path outside = dir_ / "outside";
  test::write_text(outside, "x");
  const std::string before = test::file_contents(set_);
  const struct {
    const char* suffix;
    std::function<void(const fs::path&)> make;
    const char* command;
  } cases[] = {
      {"-wal", [&](const fs::path& p) { fs::create_symlink(outside, p); }, "set config"},
      {"-wal", [](const fs::path& p) { fs::create_symlink("gone", p); }, "set config"},
      {"-wal", [](const fs::path& p) { ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0); }, "set config"},
      {"-shm", [](const fs::path& p) { fs::create_directory(p); }, "set config"},
      {"-shm", [&](const fs::path& p) { fs::create_symlink(outside, p); }, "set info"},
      {"-journal", [](const fs::path& p) { ASSERT_EQ(::mkfifo(p.c_str(), 0600), 0); }, "set info"},
  };
  for (const auto& [suffix, make, command] : cases) {
    const fs::path side = set_ + suffix;
    SCOPED_TRACE(std::string(command) + " " + suffix);
    make(side);
    const std::string args = command == std::string("set info") ? "" : " speed_gain 0.5";
    test::expect_refused(run_penmime(std::string(command) + " '" + set_ + "'" + args),
                         set_ + ": its side file " + side.string() + " is not a regular file");
    EXPECT_TRUE(fs::exists(fs::symlink_status(side))) << "the side file was removed";
    fs::remove(side);
  }
  EXPECT_TRUE(test::file_contents(set_) == before) << "the set changed";
  EXPECT_EQ(test::file_contents(outside), "x");
}

// A reading command opened the set read-only, and SQLite left the -wal and
// -shm it made for the read beside the set. A writer's side files, in use,
// stay where they are.
TEST_F(HostileSet, ReadingCommandsLeaveNoSideFiles) {
  const std::string set = "'" + set_ + "'";
  const std::string package = "'" + (dir_ / "out.pmpkg").string() + "'";
  const std::string before = test::file_contents(set_);
  for (const std::string& command :
       {"set info " + set, "set info --json " + set, "set validate " + set,
        "export " + set + " -o " + package, "set config " + set + " speed_gain 0.5"}) {
    EXPECT_EQ(run_penmime(command).exit_code, 0) << command;
    for (const char* suffix : {"-wal", "-shm", "-journal"})
      EXPECT_FALSE(fs::exists(set_ + suffix)) << command << " left " << suffix;
    if (!command.starts_with("set config"))
      EXPECT_TRUE(test::file_contents(set_) == before) << command << " changed the set";
  }
  sqlite3* writer = nullptr;
  ASSERT_EQ(sqlite3_open(set_.c_str(), &writer), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(writer, "PRAGMA journal_mode = WAL; SELECT count(*) FROM clip", nullptr,
                         nullptr, nullptr),
            SQLITE_OK);
  ASSERT_TRUE(fs::exists(set_ + "-wal"));
  EXPECT_EQ(run_penmime("set info " + set).exit_code, 0);
  EXPECT_TRUE(fs::exists(set_ + "-wal")) << "a writer's -wal was removed";
  EXPECT_TRUE(fs::exists(set_ + "-shm")) << "a writer's -shm was removed";
  EXPECT_EQ(sqlite3_exec(writer, "SELECT count(*) FROM clip", nullptr, nullptr, nullptr),
            SQLITE_OK);
  sqlite3_close(writer);
}

// `set config` on an empty set wrote SQLite's first page into it, and on a
// truncated one left a -wal and -shm: a set that is no whole SQLite file is
// refused before SQLite opens it.
TEST_F(HostileSet, ASetThatIsNoWholeSqliteFileIsRefusedUntouched) {
  const std::string whole = test::file_contents(set_);
  const struct {
    const char* what;
    std::string bytes;
    const char* part;
  } cases[] = {
      {"empty", "", "the file is empty"},
      {"shorter than a page", whole.substr(0, 100), "100 bytes, shorter than one database page"},
      {"cut mid-page", whole.substr(0, whole.size() / 2 + 100), "-byte pages (truncated?)"},
      {"cut at a page boundary", whole.substr(0, 8 * 4096), "its header gives (truncated?)"},
      {"no header", std::string(4096, 'x'), "no SQLite header"},
  };
  for (const auto& [what, bytes, part] : cases) {
    SCOPED_TRACE(what);
    test::write_text(set_, bytes);
    for (const std::string& command :
         {"set config '" + set_ + "' speed_gain 0.5", "set info '" + set_ + "'"}) {
      test::expect_refused(run_penmime(command),
                           set_ + ": not a penmime motion set, or a damaged one: ", command);
      EXPECT_NE(run_penmime(command).err.find(part), std::string::npos) << command;
      EXPECT_TRUE(test::file_contents(set_) == bytes) << command << " changed the set";
      for (const char* suffix : {"-wal", "-shm", "-journal"})
        EXPECT_FALSE(fs::exists(set_ + suffix)) << command << " left " << suffix;
    }
  }
}

// Found by the fifth adversarial pass (C4): a set whose header is whole but
// whose first page is damaged was refused by `set config` and `set param`,
// which left the -wal and -shm SQLite had made; the refusal removes what the
// command made, and only that.
TEST_F(HostileSet, AWriteRefusingADamagedPageLeavesTheFolderAsItWas) {
  std::string bytes = test::file_contents(set_);
  bytes.replace(100, 16, std::string(16, '\xff'));  // page 1's b-tree header
  test::write_text(set_, bytes);
  const std::string set = "'" + set_ + "'";
  expect_folder_kept({"set config " + set + " speed_gain 0.5", "set param " + set + " walk speed 1",
                      "set info " + set},
                     2);
}

// C4: a -wal a crashed writer left (changes to apply), read by a read-only
// command, left a -shm behind; the change is read, and nothing is made.
TEST_F(HostileSet, ReadingASetWithALeftoverWalLeavesTheFolderAsItWas) {
  const std::string copy = (out_ / "copy.pmset.sqlite").string();
  fs::copy_file(set_, copy);
  test::write_text(set_ + "-wal",
                   wal_of(copy, "UPDATE meta SET value = 'renamed' WHERE key = 'name'"));
  expect_folder_kept(reading_commands(), 0);
  EXPECT_NE(run_penmime("set info '" + set_ + "'").out.find("motion set 'renamed'"),
            std::string::npos)
      << "the -wal's change was not read";
}

// C4: a -wal of another database (a valid one, of a table of its own) made
// the set unreadable and left a -shm behind.
TEST_F(HostileSet, ReadingASetWithAnotherDatabasesWalLeavesTheFolderAsItWas) {
  const std::string other = (out_ / "other.sqlite").string();
  test::write_text(set_ + "-wal", wal_of(other, "CREATE TABLE t(x); INSERT INTO t VALUES (1)"));
  expect_folder_kept(reading_commands(), 2);
}

// C4: `set info` deleted a -shm it found (here garbage, as a crash can
// leave), and the other reading commands rewrote or deleted it too.
TEST_F(HostileSet, ReadingASetWithAGarbageShmLeavesTheFolderAsItWas) {
  test::write_text(set_ + "-shm", std::string(32768, '\xff'));
  expect_folder_kept(reading_commands(), 0);
}

// C4: `set borrow s --from l`, l a hard link of s, was refused ("nothing to
// borrow") but left l's -wal: SQLite opened the one database under two
// names. The set itself under another name is refused before it is opened.
TEST_F(HostileSet, BorrowingFromAHardLinkOfTheSetLeavesTheFolderAsItWas) {
  const fs::path link = dir_ / "link.pmset.sqlite";
  fs::create_hard_link(set_, link);
  expect_folder_kept({"set borrow '" + set_ + "' --from '" + link.string() + "' --module jump"}, 2);
  test::expect_refused(
      run_penmime("set borrow '" + set_ + "' --from '" + link.string() + "' --module jump"),
      link.string() + ": is the set " + set_ + " itself; nothing to borrow");
}

// A mesh of one triangle whose positions are NaN went into the package.
TEST_F(HostileSet, AMeshWithPositionsThatAreNotFinite) {
  std::string nan_floats;
  for (int k = 0; k < 9; ++k) nan_floats += "0000c07f";  // little-endian float NaN
  corrupt("INSERT INTO mesh VALUES (1, 'm.glb', '0', 3, 3, x'" + nan_floats +
          "', zeroblob(36), zeroblob(24), zeroblob(48), x'000000000100000002000000', "
          "zeroblob((SELECT COUNT(*) FROM joint) * 64))");
  expect_open_refused("its mesh: a position that is not finite");
}

TEST_F(HostileSet, ABorrowedRecordOfAnAbsurdLegRatioOrAJointMapThatIsNoJson) {
  const struct {
    const char* values;
    const char* part;
  } cases[] = {
      {"1e308, '{}'", "borrowed clip 1's leg ratio 1e+308 is outside 1e-06 to 1e+06"},
      {"1, 'not json'", "borrowed clip 1's joint map is not JSON"},
  };
  for (const auto& [values, part] : cases) {
    SCOPED_TRACE(values);
    SetUp();
    corrupt(
        "INSERT INTO borrowed VALUES ((SELECT MIN(id) FROM clip), 'jump', 'studio', 'studio', "
        "'walk', " +
        std::string(values) + ")");
    expect_open_refused(part);
    TearDown();
  }
}

// Found by the fifth adversarial pass: a joint map or world frame 5,000 to
// 5,000,000 levels deep, or 50 MB long, was read (and parsed) whole. JSON a
// set stores nests at most 64 levels, like every JSON penmime reads, and is
// at most 1 MiB; both are checked before it is parsed.
TEST_F(HostileSet, StoredJsonTooDeepOrTooLong) {
  // 5000 '[' then 5000 ']': JSON, but 5000 levels deep.
  const std::string deep =
      "replace(hex(zeroblob(2500)), '00', '[[') || "
      "replace(hex(zeroblob(2500)), '00', ']]')";
  // A string of 2 MiB: JSON, but too long.
  const std::string longer = "'\"' || hex(zeroblob(1048576)) || '\"'";
  const std::string borrowed =
      "INSERT INTO borrowed VALUES ((SELECT MIN(id) FROM clip), 'jump', 'studio', 'studio', "
      "'walk', 1, ";
  const std::string world_frame =
      "UPDATE clip SET world_frame = %s WHERE id = (SELECT MIN(id) FROM clip)";
  const auto with = [](std::string sql, const std::string& json) {
    return sql.replace(sql.find("%s"), 2, json);
  };
  corrupt(borrowed + deep + ")");
  expect_every_read_refused("borrowed clip 1's joint map nests deeper than 64 levels");
  const std::string too_long = " is 2097154 bytes, more than the 1048576 a set's JSON may be";
  const struct {
    std::string sql;
    std::string part;
  } cases[] = {
      {borrowed + longer + ")", "borrowed clip 1's joint map" + too_long},
      {with(world_frame, deep), "clip 1's world_frame nests deeper than 64 levels"},
      {with(world_frame, longer), "clip 1's world_frame" + too_long},
  };
  for (const auto& [sql, part] : cases) {
    SCOPED_TRACE(part);
    SetUp();
    corrupt(sql);
    expect_open_refused(part);
    TearDown();
  }
}

TEST_F(HostileSet, OverlappingContactsOfOneFoot) {
  corrupt(
      "INSERT INTO contact SELECT clip_id, foot, first_frame + 1, last_frame FROM contact WHERE "
      "rowid = (SELECT MIN(rowid) FROM contact WHERE last_frame >= first_frame + 2)");
  expect_open_refused("'1' (a clip id) has overlapping contacts of one foot");
}

TEST_F(HostileSet, ASchemaVersionThatIsNotAWholeNumber) {
  for (const char* version : {"3 ", "3abc", "99999999999"}) {
    SCOPED_TRACE(version);
    SetUp();
    corrupt("UPDATE meta SET value = '" + std::string(version) + "' WHERE key = 'schema_version'");
    expect_open_refused("its schema_version '" + std::string(version) + "' is not a whole number");
    TearDown();
  }
}

// Valid rows, but an example of two frames whose keyframes lie outside it:
// export wrote it anyway, and run played it.
TEST_F(HostileSet, ExportRefusesWhatValidateRefuses) {
  corrupt("UPDATE example SET first_frame = 5, last_frame = 6 WHERE name = 'walk'");
  const test::CommandResult validate = run_penmime("set validate '" + set_ + "'");
  EXPECT_EQ(validate.exit_code, 1) << validate.out;
  const std::string package = (dir_ / "out.pmpkg").string();
  test::expect_refused(run_penmime("export '" + set_ + "' -o '" + package + "'"),
                       set_ + ": not exported: walk: frame ");
  EXPECT_FALSE(fs::exists(package));
}

// A set that says version 2 but has version 3's borrowed table: migrating it
// failed with SQLite's "table borrowed already exists".
TEST_F(HostileSet, SqlitesOwnWordsNeverReachTheUser) {
  corrupt(test::older_schema_sql(3) + "UPDATE meta SET value = '2' WHERE key = 'schema_version'");
  const test::CommandResult r = run_penmime("set config '" + set_ + "' speed_gain 0.5");
  test::expect_refused(r, set_ + ": its tables are not those of a penmime set");
  EXPECT_EQ(r.err.find("borrowed"), std::string::npos) << r.err;
}

TEST_F(HostileSet, TranslationsBeyondThePackagesBoundsAndNonUnitRotations) {
  corrupt_first_float(0x4f000000);  // w = 2^31: not a unit quaternion
  expect_every_read_refused("a rotation that is not a unit quaternion");
  SetUp();
  corrupt_first_float(0x7f7fffff, 4);  // translation x = 3.4e38 m
  expect_every_read_refused("a translation of 3.402823e+38 m, beyond ±10000 m, at frame 0");
}

// `set param` and `set config` refuse the values a recipe may not hold either.
TEST_F(HostileSet, SetParamAndSetConfigRefuseValuesOutOfBounds) {
  const std::string info_before = run_penmime("set info --json '" + set_ + "'").out;
  const std::string set = "'" + set_ + "'";
  const test::CommandResult param = run_penmime("set param " + set + " walk speed 1e308");
  EXPECT_EQ(param.exit_code, 2) << param.err;
  EXPECT_NE(param.err.find("a parameter value must be a number from -10000 to 10000, found 1e+308"),
            std::string::npos)
      << param.err;
  for (const char* value : {"1e308", "nan", "-1", "inf"}) {
    const test::CommandResult config = run_penmime("set config " + set + " speed_gain " + value);
    EXPECT_EQ(config.exit_code, 2) << value << ": " << config.err;
    EXPECT_NE(config.err.find("config speed_gain: " +
                              std::string(value == std::string("1e308") ? "1e+308" : value) +
                              " is outside 0 to 1"),
              std::string::npos)
        << value << ": " << config.err;
    EXPECT_EQ(config.err.find("constraint"), std::string::npos) << config.err;
  }
  EXPECT_EQ(run_penmime("set info --json '" + set_ + "'").out, info_before);
}

// The history is the file's as much as its rows are: a step whose recorded
// values the set may not hold is refused when undone, and the set stays as
// it was (undo once wrote a parameter of 1e300 and exited 0, after which
// every command refused the set).
TEST_F(HostileSet, AnUndoThatWouldBringBackValuesTheSetMayNotHold) {
  const std::string set = "'" + set_ + "'";
  ASSERT_EQ(run_penmime("set param " + set + " walk speed 1").exit_code, 0);
  // The update's way back: the parameter row as it was (example_id, name,
  // value, source), then its key.
  corrupt(
      "UPDATE history_value SET value = 1e300 WHERE col = 2 AND change_id = (SELECT max(id) "
      "FROM history_change)");
  const std::string before = test::file_contents(set_);
  const test::CommandResult r = run_penmime("set undo " + set);
  test::expect_refused(
      r, set_ + ": the set is damaged: its history holds what the set may not: a parameter of ",
      "set undo");
  EXPECT_NE(r.err.find("a parameter value must be a number from -10000 to 10000"),
            std::string::npos)
      << r.err;
  EXPECT_TRUE(test::file_contents(set_) == before) << "the set changed";
  EXPECT_EQ(run_penmime("set info " + set).exit_code, 0);
}

// A step records only inside its edit's transaction. One the file leaves
// recording took the next `set config`'s changes (exit 0) and refused every
// undo after it ("an edit is under way").
TEST_F(HostileSet, AHistoryStepLeftRecording) {
  corrupt("UPDATE history SET state = 'recording' WHERE id = 1");
  expect_open_refused("'1' (a history step) is still recording, with no edit under way");
}

// A step's name comes from the file: `set history` prints its control
// characters escaped, so a file cannot drive the terminal (pass 6, finding 10).
TEST_F(HostileSet, HistoryNamesPrintWithTheirControlCharactersEscaped) {
  corrupt(
      "UPDATE history SET name = 'import' || char(27) || '[2J' || char(10) || 'x' WHERE id = 1");
  const test::CommandResult r = run_penmime("set history '" + set_ + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_EQ(r.out.find('\x1b'), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("import\\x1b[2J\\x0ax"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace penmime
