// The editor's command layer without a window: every edit applies, undo
// brings back every row of the set exactly, redo re-applies, a refused edit
// changes nothing, and only save() writes the original file.

#include <gtest/gtest.h>

#include <filesystem>

#include "actions.h"
#include "document.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/set_tables.h"
#include "test_support.h"

namespace penmime::editor {
namespace {

namespace fs = std::filesystem;

class EditorActions : public ::testing::Test {
 protected:
  // One real set (the bandai-feminine recipe) for the whole suite; each test
  // edits its own copy of it.
  static void SetUpTestSuite() {
    if (test::shared_data("mocap/bandai-1").empty()) return;
    dir_ = fs::temp_directory_path() / ("editor-actions-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    built_ = (dir_ / "built.pmset.sqlite").string();
    const test::CommandResult r =
        test::run_penmime("build '" PENMIME_RECIPES "/bandai_feminine.json' --data '" +
                          test::shared_data("mocap") + "' -o '" + built_ + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    if (built_.empty()) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA;
    path_ = (dir_ / (std::string(testing::UnitTest::GetInstance()->current_test_info()->name()) +
                     ".pmset.sqlite"))
                .string();
    fs::copy_file(built_, path_, fs::copy_options::overwrite_existing);
    doc_ = std::make_unique<Document>(path_);
  }

  std::string dump() { return dump_tables(doc_->set().db()); }
  const ExampleRecord& example(const std::string& name) {
    for (const ExampleRecord& e : doc_->contents().examples)
      if (e.name == name) return e;
    throw std::runtime_error("no example " + name);
  }

  // Applies `edit`, expecting a change that undo reverses row for row and redo repeats.
  void round_trip(const Edit& edit) {
    SCOPED_TRACE(edit.name);
    const std::string before = dump();
    ASSERT_NO_THROW(doc_->apply(edit));
    const std::string after = dump();
    EXPECT_FALSE(after == before) << "the edit changed nothing";
    ASSERT_TRUE(doc_->can_undo());
    EXPECT_EQ(doc_->undo_name(), edit.name);
    doc_->undo();
    EXPECT_TRUE(dump() == before) << "undo did not restore every row";
    ASSERT_TRUE(doc_->can_redo());
    doc_->redo();
    EXPECT_TRUE(dump() == after) << "redo did not re-apply the edit";
    doc_->undo();
  }

  // `edit` must throw and leave the set and the history untouched.
  void refused(const Edit& edit) {
    SCOPED_TRACE(edit.name);
    const std::string before = dump();
    const int revision = doc_->revision();
    EXPECT_ANY_THROW(doc_->apply(edit));
    EXPECT_TRUE(dump() == before) << "a refused edit changed the set";
    EXPECT_EQ(doc_->revision(), revision);
  }

  static inline fs::path dir_;
  static inline std::string built_;
  std::string path_;
  std::unique_ptr<Document> doc_;
};

TEST_F(EditorActions, ExampleEditsUndoAndRedoExactly) {
  const ExampleRecord walk = example("walk");
  round_trip(set_range("walk", walk.first_frame + 2, walk.last_frame - 2));
  round_trip(set_module("walk", ModuleKind::standing));
  round_trip(delete_example("walk"));
  round_trip(add_example(walk.clip_id, ModuleKind::standing, walk.first_frame, walk.last_frame,
                         "walk_standing"));
  round_trip(set_parameter("walk", Parameter::speed, 1.25));
}

TEST_F(EditorActions, AnalyzeUndoesAndAnEditThatChangesNothingLeavesNoHistory) {
  // Analysis proposes keyframes for an example that has none.
  const size_t keyframes = doc_->contents().keyframes.at(example("walk").id).size();
  for (size_t k = 0; k < keyframes; ++k) doc_->apply(delete_keyframe("walk", 0));
  round_trip(analyze());
  doc_->redo();
  const std::string analysed = dump();
  const int revision = doc_->revision();
  doc_->apply(analyze());  // analysing again finds the same contacts and parameters
  EXPECT_TRUE(dump() == analysed);
  EXPECT_EQ(doc_->revision(), revision);
  EXPECT_EQ(doc_->undo_name(), "analyze");
  doc_->undo();
  EXPECT_NE(doc_->undo_name(), "analyze") << "the second analysis left a step in the history";
}

TEST_F(EditorActions, KeyframeEditsUndoAndRedoExactly) {
  const ExampleRecord walk = example("walk");
  const std::vector<ClipKeyframe> keyframes = doc_->contents().keyframes.at(walk.id);
  ASSERT_GE(keyframes.size(), 2u);
  round_trip(move_keyframe("walk", 0, (keyframes[0].frame + keyframes[1].frame) / 2));
  round_trip(delete_keyframe("walk", 1));
  round_trip(add_keyframe("walk", {keyframes[0].frame + 1, KeyframeKind::left_up}));
  // Auto-mark changes nothing on a freshly marked example; after a move it puts the keyframe back.
  doc_->apply(move_keyframe("walk", 0, keyframes[0].frame + 1));
  round_trip(auto_mark("walk"));
}

TEST_F(EditorActions, ClearingAManualParameterUndoes) {
  doc_->apply(set_parameter("run", Parameter::speed, 9));
  round_trip(clear_parameter("run", Parameter::speed));
}

TEST_F(EditorActions, ImportUndoRemovesTheClipAndRedoBringsItBack) {
  AddRequest request;
  request.files = {test::shared_data("mocap/bandai-1/dataset-1_walk_normal_001.bvh")};
  request.module = ModuleKind::locomotion;
  const size_t clips = doc_->contents().clips.size();
  round_trip(import_clips(request));
  EXPECT_EQ(doc_->contents().clips.size(), clips);
  doc_->redo();
  EXPECT_EQ(doc_->contents().clips.size(), clips + 1);
}

TEST_F(EditorActions, RefusedEditsChangeNothing) {
  const std::string opened_undo = doc_->undo_name();  // the build's last step
  const ExampleRecord walk = example("walk");
  const int clip_last = [&] {
    for (const ClipRecord& c : doc_->contents().clips)
      if (c.id == walk.clip_id) return c.frame_count - 1;
    return 0;
  }();
  refused(set_range("walk", walk.first_frame, clip_last + 5));
  refused(set_range("walk", 10, 5));
  refused(set_range("nobody", 0, 10));
  refused(move_keyframe("walk", 0, walk.last_frame + 50));
  refused(delete_keyframe("walk", 999));
  refused(set_parameter("walk", Parameter::height, 1.0));  // not a locomotion parameter
  refused(add_example(walk.clip_id, ModuleKind::locomotion, walk.first_frame, walk.last_frame,
                      "walk_again"));                                      // overlaps "walk"
  refused(add_example(walk.clip_id, ModuleKind::standing, 0, 10, "run"));  // name taken
  AddRequest missing;
  missing.files = {(dir_ / "no-such-file.bvh").string()};
  refused(import_clips(missing));
  EXPECT_EQ(doc_->undo_name(), opened_undo) << "a refused edit left a step";
  EXPECT_FALSE(doc_->can_redo());
  EXPECT_FALSE(doc_->dirty());
}

TEST_F(EditorActions, OnlySaveWritesTheOriginal) {
  const auto original_dump = [&] {
    MotionSetDb set = MotionSetDb::open(path_, false);
    return dump_tables(set.db());
  };
  const std::string opened = original_dump();
  EXPECT_TRUE(dump() == opened);
  doc_->apply(delete_example("dash"));
  EXPECT_TRUE(doc_->dirty());
  EXPECT_TRUE(original_dump() == opened) << "the original changed before save";
  doc_->save();
  EXPECT_FALSE(doc_->dirty());
  EXPECT_TRUE(original_dump() == dump()) << "save did not write the working state";
  doc_->undo();
  EXPECT_TRUE(doc_->dirty());
  EXPECT_TRUE(dump() == opened);
  doc_->redo();
  EXPECT_FALSE(doc_->dirty());
}

// `penmime set param` while the editor has the set open: Save leaves that
// edit on disk and refuses, the editor's edits still unsaved; Save As keeps
// them in a new file, which the Document then saves to.
TEST_F(EditorActions, SaveNeverOverwritesAnEditMadeOnDiskAndSaveAsKeepsTheSession) {
  doc_->apply(delete_example("dash"));
  const test::CommandResult outside = test::run_penmime("set param '" + path_ + "' walk duck 0.07");
  ASSERT_EQ(outside.exit_code, 0) << outside.err;
  const auto on_disk = [](const std::string& path) {
    MotionSetDb set = MotionSetDb::open(path, false);
    return dump_tables(set.db());
  };
  const std::string edited = on_disk(path_);
  EXPECT_THROW(doc_->save(), SetChangedOnDisk);
  EXPECT_TRUE(doc_->dirty());
  EXPECT_TRUE(on_disk(path_) == edited) << "the refused save wrote to the set";
  {
    MotionSetDb set = MotionSetDb::open(path_, false);
    EXPECT_TRUE(set.find_example("dash").has_value());
  }
  const std::string mine = (dir_ / "SaveAs-mine.pmset.sqlite").string();
  fs::remove(mine);
  ASSERT_NO_THROW(doc_->save_as(mine));
  EXPECT_EQ(doc_->path(), mine);
  EXPECT_FALSE(doc_->dirty());
  EXPECT_TRUE(on_disk(mine) == dump());
  EXPECT_TRUE(on_disk(path_) == edited) << "Save As wrote to the set it came from";
  doc_->undo();
  EXPECT_NO_THROW(doc_->save()) << "the new file is the one saved to";
  EXPECT_TRUE(on_disk(mine) == dump());
  EXPECT_THROW(doc_->save_as(path_), ImportError) << "Save As replaced an existing set";
  EXPECT_THROW(doc_->save_as(mine), FileWriteError) << "Save As wrote over its own set";
  fs::remove(mine);
}

TEST_F(EditorActions, ManyUndosReturnToTheOpenedState) {
  const std::string opened = dump();
  doc_->apply(set_parameter("walk", Parameter::speed, 2));
  doc_->apply(delete_example("run"));
  doc_->apply(auto_mark(std::nullopt));
  doc_->apply(set_range("dash", example("dash").first_frame + 1, example("dash").last_frame));
  // Back to the opened state (the built set's own history lies behind it).
  for (int k = 0; k < 4 && doc_->dirty(); ++k) doc_->undo();
  EXPECT_FALSE(doc_->dirty());
  EXPECT_TRUE(dump() == opened);
}

}  // namespace
}  // namespace penmime::editor
