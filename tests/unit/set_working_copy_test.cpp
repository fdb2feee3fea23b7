// Editing through a working copy (set_working_copy.h): a save writes the
// copy's rows into the set, and refuses, writing nothing, when another
// program changed the set since the copy was made or last saved; Save As
// writes a new set and never over an existing file or an input.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>

#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/set_history.h"
#include "penmime/pipeline/set_tables.h"
#include "penmime/pipeline/set_working_copy.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

std::string file_bytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

double parameter(const std::string& path, const std::string& example, Parameter name) {
  MotionSetDb set = MotionSetDb::open(path, false);
  for (const ParameterRecord& p : set.parameters(set.find_example(example)->id))
    if (p.name == name) return p.value;
  return -1;
}

class SetWorkingCopy : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_SET))
      GTEST_SKIP() << "the studio set is not built: " PENMIME_STUDIO_SET;
    dir_ = test::fresh_test_dir("working-copy");
    path_ = (dir_ / "studio.pmset.sqlite").string();
    working_path_ = (dir_ / "work" / "studio.pmset.sqlite").string();
    fs::copy_file(PENMIME_STUDIO_SET, path_);
    fs::create_directories(dir_ / "work");
  }
  void TearDown() override { fs::remove_all(dir_); }

  // What another program does while the copy is open: one `penmime set param`.
  void edit_on_disk() {
    MotionSetDb set = MotionSetDb::open(path_, true);
    set_manual_parameter(set, "walk", "duck", 0.07);
  }

  fs::path dir_;
  std::string path_, working_path_;
};

TEST_F(SetWorkingCopy, ASaveWritesTheCopyAndTheNextExpectsWhatItSaved) {
  MotionSetDb working = make_working_copy(path_, working_path_);
  uint64_t state = tables_fingerprint(working.db());
  set_manual_parameter(working, "walk_slow", "speed", 2.5);
  state = save_working_copy(working, path_, state);
  EXPECT_DOUBLE_EQ(parameter(path_, "walk_slow", Parameter::speed), 2.5);
  {
    MotionSetDb saved = MotionSetDb::open(path_, false);
    EXPECT_EQ(dump_tables(saved.db()), dump_tables(working.db()));
    EXPECT_EQ(tables_fingerprint(saved.db()), state);
  }
  set_manual_parameter(working, "walk_slow", "speed", 2.75);
  ASSERT_NO_THROW(state = save_working_copy(working, path_, state));
  EXPECT_DOUBLE_EQ(parameter(path_, "walk_slow", Parameter::speed), 2.75);
}

TEST_F(SetWorkingCopy, ASaveOverAnotherProgramsEditIsRefusedAndWritesNothing) {
  MotionSetDb working = make_working_copy(path_, working_path_);
  const uint64_t state = tables_fingerprint(working.db());
  set_manual_parameter(working, "walk_slow", "speed", 2.5);
  edit_on_disk();
  const std::string before = file_bytes(path_);
  try {
    save_working_copy(working, path_, state);
    FAIL() << "the save overwrote another program's edit";
  } catch (const SetChangedOnDisk& e) {
    EXPECT_NE(std::string(e.what()).find(path_ + " changed on disk since it was opened"),
              std::string::npos)
        << e.what();
  }
  EXPECT_TRUE(file_bytes(path_) == before) << "a refused save wrote to the set";
  EXPECT_DOUBLE_EQ(parameter(path_, "walk", Parameter::duck), 0.07);
  EXPECT_NE(parameter(path_, "walk_slow", Parameter::speed), 2.5);
  // An undo on disk changes the set too: the rows are not those of the copy either.
  {
    MotionSetDb set = MotionSetDb::open(path_, true);
    undo_edit(set);
  }
  EXPECT_THROW(save_working_copy(working, path_, state), SetChangedOnDisk);
}

// An older set is migrated in its first save's transaction: the copy's
// state, taken after migrating the copy, is the migrated set's, so the save
// goes through; a refused one leaves the older file as it was.
TEST_F(SetWorkingCopy, AnOlderSetMigratesWithItsSaveOrNotAtAll) {
  Database(path_, Database::Mode::read_write).exec(test::older_schema_sql(1));
  const std::string older = file_bytes(path_);
  MotionSetDb working = make_working_copy(path_, working_path_);
  EXPECT_TRUE(file_bytes(path_) == older) << "making the copy wrote to the set";
  uint64_t state = tables_fingerprint(working.db());
  set_manual_parameter(working, "walk_slow", "speed", 2.5);
  {
    // Changed on disk: the older schema's own tables, by a tool that does not migrate.
    Database db(path_, Database::Mode::read_write);
    db.exec("UPDATE parameter SET value = value + 1");
  }
  const std::string changed = file_bytes(path_);
  EXPECT_THROW(save_working_copy(working, path_, state), SetChangedOnDisk);
  EXPECT_TRUE(file_bytes(path_) == changed) << "the refused save migrated the set";

  fs::remove(working_path_);
  fs::copy_file(PENMIME_STUDIO_SET, path_, fs::copy_options::overwrite_existing);
  Database(path_, Database::Mode::read_write).exec(test::older_schema_sql(1));
  working = make_working_copy(path_, working_path_);
  state = tables_fingerprint(working.db());
  set_manual_parameter(working, "walk_slow", "speed", 2.5);
  ASSERT_NO_THROW(state = save_working_copy(working, path_, state));
  EXPECT_DOUBLE_EQ(parameter(path_, "walk_slow", Parameter::speed), 2.5);
  MotionSetDb saved = MotionSetDb::open(path_, false);  // current: no migration needed
  EXPECT_EQ(tables_fingerprint(saved.db()), state);
}

TEST_F(SetWorkingCopy, SaveAsWritesANewSetNeverOverAnExistingFileOrAnInput) {
  MotionSetDb working = make_working_copy(path_, working_path_);
  set_manual_parameter(working, "walk_slow", "speed", 2.5);
  edit_on_disk();
  const std::string other = (dir_ / "mine.pmset.sqlite").string();
  const uint64_t state = save_working_copy_as(working, other, {path_, working_path_});
  EXPECT_DOUBLE_EQ(parameter(other, "walk_slow", Parameter::speed), 2.5);
  EXPECT_DOUBLE_EQ(parameter(path_, "walk", Parameter::duck), 0.07) << "the other edit stays";
  {
    MotionSetDb saved = MotionSetDb::open(other, false);
    EXPECT_EQ(tables_fingerprint(saved.db()), state);
  }
  // The new set is the one saved to from now on.
  set_manual_parameter(working, "walk_slow", "speed", 2.75);
  EXPECT_NO_THROW(save_working_copy(working, other, state));
  EXPECT_DOUBLE_EQ(parameter(other, "walk_slow", Parameter::speed), 2.75);

  const std::string before = file_bytes(path_);
  EXPECT_THROW(save_working_copy_as(working, path_, {path_, working_path_}), FileWriteError);
  EXPECT_THROW(save_working_copy_as(working, other, {path_, working_path_}), ImportError)
      << "an existing set is not replaced";
  EXPECT_TRUE(file_bytes(path_) == before);
  for (const fs::directory_entry& f : fs::directory_iterator(dir_))
    EXPECT_FALSE(f.path().filename().string().starts_with(".penmime-"))
        << "a temporary was left: " << f.path();
}

}  // namespace
}  // namespace penmime
