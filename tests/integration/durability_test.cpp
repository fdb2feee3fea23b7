// Nothing lost (DESIGN §4): `penmime set add` and `set analyze` killed with
// SIGKILL at random moments leave the set as it was before or as it is after,
// never in between; a reader working beside a writer never sees half an edit;
// concurrent writers of one output each leave a whole set or fail; SIGINT,
// SIGTERM and SIGHUP leave no temporary behind.

#include <signal.h>
#include <sqlite3.h>
#include <string.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <atomic>
#include <chrono>
#include <filesystem>
#include <functional>
#include <random>
#include <set>
#include <thread>

#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

// One row, one column, as text.
std::string query(sqlite3* db, const char* sql) {
  sqlite3_stmt* s = nullptr;
  if (sqlite3_prepare_v2(db, sql, -1, &s, nullptr) != SQLITE_OK) return sqlite3_errmsg(db);
  std::string out = sqlite3_step(s) == SQLITE_ROW
                        ? reinterpret_cast<const char*>(sqlite3_column_text(s, 0))
                        : sqlite3_errmsg(db);
  sqlite3_finalize(s);
  return out;
}

// What a consistent set looks like after any edit: every clip has contacts
// and examples, every example keyframes and parameters.
struct SetState {
  std::string integrity, clips, clips_without_examples, clips_without_contacts,
      examples_without_keyframes, examples_without_parameters;
};

SetState read_state(sqlite3* db) {
  return {query(db, "PRAGMA integrity_check"),
          query(db, "SELECT count(*) FROM clip"),
          query(db,
                "SELECT count(*) FROM clip c WHERE NOT EXISTS "
                "(SELECT 1 FROM example e WHERE e.clip_id = c.id)"),
          query(db,
                "SELECT count(*) FROM clip c WHERE NOT EXISTS "
                "(SELECT 1 FROM contact k WHERE k.clip_id = c.id)"),
          query(db,
                "SELECT count(*) FROM example e WHERE NOT EXISTS "
                "(SELECT 1 FROM keyframe k WHERE k.example_id = e.id)"),
          query(db,
                "SELECT count(*) FROM example e WHERE NOT EXISTS "
                "(SELECT 1 FROM parameter p WHERE p.example_id = e.id)")};
}

class Durability : public ::testing::Test {
 protected:
  void SetUp() override {
    for (const char* name : {"walk", "run", "dash", "walk-back"}) {
      const std::string f =
          test::shared_data(std::string("mocap/bandai-1/dataset-1_") + name + "_feminine_001.bvh");
      if (f.empty()) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/mocap";
      files_.push_back(f);
    }
    dir_ = test::fresh_test_dir("durability");
    base_ = (dir_ / "base.pmset.sqlite").string();
    ASSERT_EQ(run({"set", "new", base_, "--name", "durability"}, -1), 0);
    ASSERT_EQ(
        run({"set", "add", base_, files_[0], "--module", "locomotion", "--cycles", "middle"}, -1),
        0);
  }
  void TearDown() override { fs::remove_all(dir_); }

  // Runs penmime with `args`; kills it with SIGKILL after `kill_after_us`
  // microseconds unless that is negative. Returns the exit code, or -1 when killed.
  int run(const std::vector<std::string>& args, long kill_after_us) {
    return test::run_penmime_child(args, {.kill_after_us = kill_after_us});
  }

  std::vector<std::string> add_args(const std::string& set) const {
    std::vector<std::string> a{"set", "add", set};
    a.insert(a.end(), files_.begin() + 1, files_.end());
    a.insert(a.end(), {"--module", "locomotion", "--cycles", "every"});
    return a;
  }

  long duration_us(const std::vector<std::string>& args) {
    const auto start = std::chrono::steady_clock::now();
    EXPECT_EQ(run(args, -1), 0);
    return std::chrono::duration_cast<std::chrono::microseconds>(std::chrono::steady_clock::now() -
                                                                 start)
        .count();
  }

  // Kills `args` (built for a fresh copy of the base set) at random moments
  // and checks each leftover set; returns how many ended before and after.
  std::pair<int, int> kill_repeatedly(
      const std::function<std::vector<std::string>(const std::string&)>& args,
      const std::string& clips_before, const std::string& clips_after,
      const std::function<bool(sqlite3*)>& is_after) {
    const std::string timing = (dir_ / "timing.pmset.sqlite").string();
    fs::copy_file(base_, timing);
    const long full = duration_us(args(timing));
    std::mt19937 random(12345);
    std::uniform_int_distribution<long> moment(0, full * 6 / 5);
    int before = 0, after = 0;
    // 100 for add and 100 for analyze: the 200 kill points issue 9 asks for.
    for (int i = 0; i < 100; ++i) {
      const std::string work = (dir_ / ("work" + std::to_string(i) + ".pmset.sqlite")).string();
      fs::copy_file(base_, work);
      const long at = moment(random);
      run(args(work), at);
      SCOPED_TRACE("killed after " + std::to_string(at) + " us of " + std::to_string(full));
      sqlite3* db = nullptr;
      EXPECT_EQ(sqlite3_open_v2(work.c_str(), &db, SQLITE_OPEN_READWRITE, nullptr), SQLITE_OK);
      const SetState s = read_state(db);
      EXPECT_EQ(s.integrity, "ok");
      EXPECT_TRUE(s.clips == clips_before || s.clips == clips_after) << s.clips;
      EXPECT_EQ(s.clips_without_examples, "0");
      EXPECT_EQ(s.clips_without_contacts, "0");
      EXPECT_EQ(s.examples_without_keyframes, "0");
      EXPECT_EQ(s.examples_without_parameters, "0");
      (is_after(db) ? after : before)++;
      sqlite3_close(db);
    }
    return {before, after};
  }

  std::vector<std::string> files_;
  fs::path dir_;
  std::string base_;
};

TEST_F(Durability, KilledAddLeavesTheSetBeforeOrAfter) {
  const auto [before, after] =
      kill_repeatedly([&](const std::string& set) { return add_args(set); }, "1", "4",
                      [](sqlite3* db) { return query(db, "SELECT count(*) FROM clip") == "4"; });
  // The kill moments spread over the whole run: both outcomes happen.
  EXPECT_GT(before, 0);
  EXPECT_GT(after, 0);
}

TEST_F(Durability, KilledAnalyzeLeavesTheSetBeforeOrAfter) {
  ASSERT_EQ(run(add_args(base_), -1), 0);
  // Analysis after a manual edit of the contacts (each cut to one frame)
  // restores them: "after" is when the edit is gone.
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(base_.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(query(db, "SELECT count(*) FROM contact WHERE last_frame = first_frame"), "0");
  ASSERT_EQ(sqlite3_exec(db, "UPDATE contact SET last_frame = first_frame", nullptr, nullptr,
                         nullptr),
            SQLITE_OK);
  const std::string all = query(db, "SELECT count(*) FROM contact");
  sqlite3_close(db);
  const auto [before, after] = kill_repeatedly(
      [](const std::string& set) {
        return std::vector<std::string>{"set", "analyze", set};
      },
      "4", "4",
      [&all](sqlite3* db) {
        const std::string edited =
            query(db, "SELECT count(*) FROM contact WHERE last_frame = first_frame");
        EXPECT_TRUE(edited == "0" || edited == all)
            << edited << " of " << all << " contacts edited";
        return edited == all;
      });
  EXPECT_GT(before, 0);
  EXPECT_GT(after, 0);
}

TEST_F(Durability, ReaderBesideAWriterNeverSeesHalfAnEdit) {
  std::atomic<bool> writing{true};
  int reads = 0;
  std::thread reader([&] {
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open_v2(base_.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
    sqlite3_busy_timeout(db, 5000);
    while (writing) {
      // One read transaction: both counts from the same snapshot.
      sqlite3_exec(db, "BEGIN", nullptr, nullptr, nullptr);
      const std::string clips = query(db, "SELECT count(*) FROM clip");
      const std::string orphans = query(db,
                                        "SELECT count(*) FROM clip c WHERE NOT EXISTS "
                                        "(SELECT 1 FROM example e WHERE e.clip_id = c.id) OR NOT "
                                        "EXISTS (SELECT 1 FROM contact k WHERE k.clip_id = c.id)");
      sqlite3_exec(db, "COMMIT", nullptr, nullptr, nullptr);
      EXPECT_TRUE(clips == "1" || clips == "4") << clips;
      EXPECT_EQ(orphans, "0");
      ++reads;
    }
    sqlite3_close(db);
  });
  EXPECT_EQ(run(add_args(base_), -1), 0);
  writing = false;
  reader.join();
  EXPECT_GT(reads, 0);
}

// Found by the third adversarial pass: builds and `set new` of one output
// shared a fixed temporary name, so one could exit 0 with a clip missing.
// Each now works in a temporary of its own: every build leaves a whole set,
// and of two `set new` one makes the set and the other says it exists.
TEST(ConcurrentWriters, EachLeavesAWholeSetOrFailsCleanly) {
  const fs::path dir = test::fresh_test_dir("concurrent");
  fs::copy_file(test::fixture("stick_figure.bvh"), dir / "stick.bvh");
  const std::string recipe = (dir / "r.json").string(), set = (dir / "o.pmset.sqlite").string();
  test::write_text(recipe,
                   R"({"name": "c", "examples": [{"file": "stick.bvh", "module": "standing"}]})");
  const auto at_once = [](const std::vector<std::string>& args) {
    std::array<std::atomic<int>, 3> codes{};
    std::vector<std::thread> runs;
    for (std::atomic<int>& code : codes)
      runs.emplace_back([&] { code = test::run_penmime_child(args); });
    for (std::thread& t : runs) t.join();
    std::multiset<int> out;
    for (const std::atomic<int>& code : codes) out.insert(code);
    return out;
  };
  EXPECT_EQ(at_once({"build", recipe, "--data", dir.string(), "-o", set, "--force"}),
            (std::multiset<int>{0, 0, 0}));
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open_v2(set.c_str(), &db, SQLITE_OPEN_READONLY, nullptr), SQLITE_OK);
  EXPECT_EQ(query(db, "SELECT count(*) FROM clip"), "1");
  sqlite3_close(db);
  const std::string fresh = (dir / "n.pmset.sqlite").string();
  EXPECT_EQ(at_once({"set", "new", fresh, "--name", "n"}), (std::multiset<int>{0, 2, 2}));
  EXPECT_EQ(test::run_penmime_child({"set", "info", fresh}), 0);
  EXPECT_EQ(test::temporary_files(dir), std::vector<std::string>{});
  fs::remove_all(dir);
}

// Found by the third adversarial pass: SIGTERM and SIGHUP left the
// temporaries behind; like SIGINT, they now remove them (a folder with its
// files, and the file being written in it) before the process dies.
TEST(StoppedWriters, SignalsLeaveNoTemporaries) {
  const fs::path dir = test::fresh_test_dir("signals");
  for (const int signal : {SIGINT, SIGTERM, SIGHUP}) {
    SCOPED_TRACE(strsignal(signal));
    const int code = test::run_penmime_child({"synth", "-o", (dir / "clips").string()},
                                             {.kill_after_us = 100'000, .kill_signal = signal});
    EXPECT_EQ(code, -1) << "synth ended before the signal";
    EXPECT_FALSE(fs::exists(dir / "clips"));
    EXPECT_EQ(test::temporary_files(dir), std::vector<std::string>{});
  }
  fs::remove_all(dir);
}

}  // namespace
}  // namespace penmime
