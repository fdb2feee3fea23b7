// Importing from the editor: the file browser lists what can be opened, and a
// many-file import runs as a job that reports progress, lands as one
// undoable edit, and changes nothing when one of its files is bad.

#include <gtest/gtest.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <thread>

#include "directory_listing.h"
#include "document.h"
#include "import_job.h"
#include "penmime/pipeline/set_tables.h"
#include "test_support.h"

namespace penmime::editor {
namespace {

namespace fs = std::filesystem;

constexpr std::string_view kClipExtensions[] = {".bvh", ".gltf", ".glb"};

class TempDir {
 public:
  TempDir() : path_(fs::temp_directory_path() / ("editor-import-" + std::to_string(getpid()))) {
    fs::remove_all(path_);
    fs::create_directories(path_);
  }
  ~TempDir() { fs::remove_all(path_); }
  const fs::path& path() const { return path_; }

 private:
  fs::path path_;
};

void touch(const fs::path& path) {
  std::ofstream(path) << "x";
}

TEST(DirectoryListing, FoldersFirstThenOpenableFilesByName) {
  TempDir dir;
  touch(dir.path() / "walk.BVH");
  touch(dir.path() / "jump.bvh");
  touch(dir.path() / "robot.glb");
  touch(dir.path() / "notes.txt");
  touch(dir.path() / ".hidden.bvh");
  fs::create_directories(dir.path() / "takes");
  fs::create_directories(dir.path() / ".cache");
  std::vector<std::string> names;
  for (const DirectoryEntry& e : list_directory(dir.path(), kClipExtensions))
    names.push_back(e.name + (e.is_directory ? "/" : ""));
  EXPECT_EQ(names, (std::vector<std::string>{"takes/", "jump.bvh", "robot.glb", "walk.BVH"}));
  EXPECT_THROW(list_directory(dir.path() / "absent", kClipExtensions), fs::filesystem_error);
}

class ImportJobTest : public ::testing::Test {
 protected:
  void SetUp() override {
    set_ = (dir_.path() / "set.pmset.sqlite").string();
    const test::CommandResult r = test::run_penmime("set new '" + set_ + "' --name imports");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    doc_ = std::make_unique<Document>(set_);
  }
  // Waits for `job`, as the editor's frame loop does.
  static void wait(const ImportJob& job) {
    while (!job.finished()) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }

  TempDir dir_;
  std::string set_;
  std::unique_ptr<Document> doc_;
};

TEST_F(ImportJobTest, ImportsEveryFileAsOneUndoableEdit) {
  PENMIME_SHARED_OR_SKIP(bandai, "mocap/bandai-1");
  AddRequest request;
  for (const char* name : {"walk", "run", "dash"})
    request.files.push_back(bandai + "/dataset-1_" + name + "_feminine_001.bvh");
  const std::string before = dump_tables(doc_->set().db());
  ImportJob job(*doc_, request);
  EXPECT_EQ(job.total(), 3u);
  wait(job);
  ASSERT_EQ(job.error(), "");
  EXPECT_EQ(job.done(), 3u);
  EXPECT_EQ(doc_->contents().clips.size(), 3u);
  ASSERT_TRUE(doc_->can_undo());
  EXPECT_EQ(doc_->undo_name(), "import 3 files");
  // The first clip also fixed the set's skeleton: undo takes that back too.
  doc_->undo();
  EXPECT_TRUE(doc_->contents().clips.empty());
  EXPECT_TRUE(dump_tables(doc_->set().db()) == before);
}

TEST_F(ImportJobTest, ABadFileImportsNothingAndSaysWhich) {
  PENMIME_SHARED_OR_SKIP(bandai, "mocap/bandai-1");
  const fs::path broken = dir_.path() / "broken.bvh";
  std::ofstream(broken) << "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n";
  AddRequest request;
  request.files = {bandai + "/dataset-1_walk_feminine_001.bvh", broken.string()};
  const std::string before = dump_tables(doc_->set().db());
  ImportJob job(*doc_, request);
  wait(job);
  EXPECT_NE(job.error().find("broken.bvh"), std::string::npos) << job.error();
  EXPECT_TRUE(dump_tables(doc_->set().db()) == before);
  EXPECT_FALSE(doc_->can_undo());
}

}  // namespace
}  // namespace penmime::editor
