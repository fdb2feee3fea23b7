// The set's edit history (set_history.h): every set-edit function is one
// step, undo and redo bring back every row exactly, in a later process too,
// and a history that no longer fits the set is refused without a change.

#include <gtest/gtest.h>

#include <filesystem>

#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/set_history.h"
#include "penmime/pipeline/set_tables.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

// Every row of the set's own tables (the history's left out), as text,
// BLOBs by size and hash.
std::string dump(MotionSetDb& set) {
  return dump_tables(set.db());
}

std::vector<std::string> step_names(MotionSetDb& set) {
  std::vector<std::string> out;
  for (const HistoryStep& s : history(set)) out.push_back(s.name + (s.undone ? " (undone)" : ""));
  return out;
}

class SetHistory : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_SET))
      GTEST_SKIP() << "the studio set is not built: " PENMIME_STUDIO_SET;
    dir_ = test::fresh_test_dir("history");
    path_ = (dir_ / "studio.pmset.sqlite").string();
    fs::copy_file(PENMIME_STUDIO_SET, path_);
    // The built set's own history (its recipe's edits) stays behind this test's.
    MotionSetDb set = MotionSetDb::open(path_, true);
    built_steps_ = history(set).size();
  }
  void TearDown() override { fs::remove_all(dir_); }

  fs::path dir_;
  std::string path_;
  size_t built_steps_ = 0;
};

TEST_F(SetHistory, EachEditIsAStepUndoneAndRedoneRowForRowInALaterProcess) {
  std::vector<std::string> states;
  {
    MotionSetDb set = MotionSetDb::open(path_, true);
    states.push_back(dump(set));
    set_manual_parameter(set, "walk_slow", "speed", 2.5);
    states.push_back(dump(set));
    delete_example(set, "walk");
    states.push_back(dump(set));
    set_example_range(set, "walk_fast", {6, 30});
    states.push_back(dump(set));
    clear_manual_parameter(set, "walk_slow", "speed");
    states.push_back(dump(set));
  }
  // Another process, as the editor's next session or a `penmime set` command would be.
  MotionSetDb set = MotionSetDb::open(path_, true);
  std::vector<std::string> names = step_names(set);
  ASSERT_EQ(names.size(), built_steps_ + 4);
  EXPECT_EQ(std::vector<std::string>(names.end() - 4, names.end()),
            (std::vector<std::string>{"speed of walk_slow", "delete walk", "range of walk_fast",
                                      "computed speed of walk_slow"}));
  for (int k = 4; k > 0; --k) {
    ASSERT_TRUE(undo_step(set).has_value());
    const std::optional<ReplayedStep> undone = undo_edit(set);
    ASSERT_TRUE(undone.has_value());
    EXPECT_TRUE(undone->step.undone);
    EXPECT_TRUE(dump(set) == states[k - 1]) << "undo of " << undone->step.name;
  }
  EXPECT_EQ(redo_step(set)->name, "speed of walk_slow");
  for (int k = 1; k <= 4; ++k) {
    const std::optional<ReplayedStep> redone = redo_edit(set);
    ASSERT_TRUE(redone.has_value());
    EXPECT_TRUE(dump(set) == states[k]) << "redo of " << redone->step.name;
  }
  EXPECT_FALSE(redo_edit(set).has_value()) << "nothing left to redo";
}

TEST_F(SetHistory, UndoingDeleteBringsBackTheExampleWithItsKeyframesAndParameters) {
  MotionSetDb set = MotionSetDb::open(path_, true);
  const std::string before = dump(set);
  const ExampleRecord walk = *set.find_example("walk");
  delete_example(set, "walk");  // the cascade takes its keyframes and parameters
  const std::optional<ReplayedStep> undone = undo_edit(set);
  ASSERT_TRUE(undone.has_value());
  EXPECT_EQ(undone->tables, (std::vector<std::string>{"example", "keyframe", "parameter"}));
  EXPECT_TRUE(dump(set) == before);
  EXPECT_EQ(set.find_example("walk")->id, walk.id) << "the same id";
  EXPECT_FALSE(set.keyframes(walk.id).empty());
}

TEST_F(SetHistory, AnImportIsUndoneWithTheSkeletonItGaveTheSet) {
  const std::string empty_path = (dir_ / "empty.pmset.sqlite").string();
  MotionSetDb set = MotionSetDb::create(empty_path, "empty");
  const std::string empty = dump(set);
  AddRequest request;
  request.files = {std::string(PENMIME_STUDIO_CLIPS) + "/walk.bvh"};
  request.module = ModuleKind::locomotion;
  add_to_set(set, request);
  const std::string imported = dump(set);
  ASSERT_EQ(step_names(set), (std::vector<std::string>{"import " + request.files[0]}));
  const std::optional<ReplayedStep> undone = undo_edit(set);
  ASSERT_TRUE(undone.has_value());
  EXPECT_TRUE(dump(set) == empty) << "no clip, joint, example or contact left";
  EXPECT_TRUE(set.skeleton().names.empty());
  redo_edit(set);
  EXPECT_TRUE(dump(set) == imported) << "the clip's frames back byte for byte";
}

TEST_F(SetHistory, NoStepForAnEditThatChangesNothingOrIsRefused) {
  MotionSetDb set = MotionSetDb::open(path_, true);
  const ExampleRecord walk = *set.find_example("walk");
  set_keyframes(set, "walk", set.keyframes(walk.id));  // the keyframes it has
  EXPECT_THROW(set_manual_parameter(set, "nobody", "speed", 1), SetEditError);
  EXPECT_THROW(set_manual_parameter(set, "walk", "height", 1), SetEditError);
  EXPECT_EQ(history(set).size(), built_steps_);
}

TEST_F(SetHistory, ANewEditDiscardsTheUndoneSteps) {
  MotionSetDb set = MotionSetDb::open(path_, true);
  set_manual_parameter(set, "walk", "speed", 2);
  set_manual_parameter(set, "walk", "speed", 3);
  undo_edit(set);
  ASSERT_TRUE(redo_step(set).has_value());
  const int64_t undone_id = redo_step(set)->id;
  delete_example(set, "run");
  EXPECT_FALSE(redo_step(set).has_value()) << "no redo past a new edit";
  EXPECT_GT(undo_step(set)->id, undone_id) << "ids are never reused";
  EXPECT_EQ(undo_step(set)->name, "delete run");
}

TEST_F(SetHistory, AnEditMadeOfEditsIsOneStep) {
  MotionSetDb set = MotionSetDb::open(path_, true);
  const std::string before = dump(set);
  HistoryTransaction step(set, "two speeds");
  set_manual_parameter(set, "walk", "speed", 2);
  set_manual_parameter(set, "run", "speed", 4);
  step.commit();
  EXPECT_EQ(undo_step(set)->name, "two speeds");
  EXPECT_EQ(history(set).size(), built_steps_ + 1);
  undo_edit(set);
  EXPECT_TRUE(dump(set) == before);
}

TEST_F(SetHistory, AHistoryTheSetNoLongerFitsIsRefusedWithoutAChange) {
  MotionSetDb set = MotionSetDb::open(path_, true);
  add_example(set, "walk_again", ModuleKind::standing, set.find_example("walk")->clip_id, {0, 20});
  // Deleted behind the history's back (no step records it).
  set.db().prepare("DELETE FROM example WHERE name = 'walk_again'").run();
  const std::string before = dump(set);
  EXPECT_THROW(undo_edit(set), SetEditError);
  EXPECT_TRUE(dump(set) == before);
  EXPECT_EQ(undo_step(set)->name, "add example walk_again") << "the step is still there";
}

TEST_F(SetHistory, OnlyTheLastStepsAreKept) {
  MotionSetDb set = MotionSetDb::open(path_, true);
  for (int k = 0; k < kHistorySteps + 5; ++k)
    set_manual_parameter(set, "walk", "speed", 1 + 0.01 * k);
  const std::vector<HistoryStep> steps = history(set);
  EXPECT_EQ(steps.size(), size_t(kHistorySteps));
  EXPECT_EQ(steps.back().name, "speed of walk");
}

}  // namespace
}  // namespace penmime
