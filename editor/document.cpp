#include "document.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <stdexcept>

#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/set_tables.h"

namespace penmime::editor {
namespace {

// The set's mesh, shared with the renderer that draws it.
std::shared_ptr<const SkinnedMesh> read_mesh(MotionSetDb& set) {
  std::optional<SkinnedMesh> mesh = set.mesh();
  return mesh ? std::make_shared<const SkinnedMesh>(std::move(*mesh)) : nullptr;
}

// Where the editor keeps its private copy of the set at `path`: a folder of
// its own, removed with the Document.
std::string working_copy_path(const std::string& path) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() /
                       ("penmime-editor-" + std::to_string(getpid()) + "-" +
                        std::to_string(std::hash<std::string>{}(fs::absolute(path).string())));
  return (dir / fs::path(path).filename()).string();
}

MotionSetDb working_copy_of(const std::string& path) {
  const std::string working = working_copy_path(path);
  std::filesystem::create_directories(std::filesystem::path(working).parent_path());
  return make_working_copy(path, working);
}

SetContents read_contents(MotionSetDb& set) {
  SetContents c;
  c.clips = set.clips();
  c.examples = set.examples();
  for (const ClipRecord& clip : c.clips) c.contacts[clip.id] = set.contacts(clip.id);
  for (const ExampleRecord& e : c.examples) {
    c.keyframes[e.id] = set.keyframes(e.id);
    c.parameters[e.id] = set.parameters(e.id);
  }
  return c;
}

}  // namespace

Document::Document(const std::string& path) try
    : path_(path),
      working_(working_copy_of(path)),
      path_state_(tables_fingerprint(working_.db())),
      contents_(read_contents(working_)),
      mesh_(read_mesh(working_)),
      undo_(undo_step(working_)),
      redo_(redo_step(working_)),
      saved_state_(state_id()) {
} catch (const std::exception& e) {
  // The copy is the editor's business: a refusal names the user's file, and
  // leaves no copy behind.
  const std::string working = working_copy_path(path);
  std::error_code ignored;
  std::filesystem::remove_all(std::filesystem::path(working).parent_path(), ignored);
  throw std::runtime_error(naming_output(e.what(), working, path));
}

Document::~Document() {
  namespace fs = std::filesystem;
  std::error_code ignored;
  fs::remove_all(fs::path(working_.path()).parent_path(), ignored);
}

const Clip& Document::clip(int64_t clip_id) {
  auto it = clips_.find(clip_id);
  if (it == clips_.end()) it = clips_.emplace(clip_id, working_.load_clip(clip_id)).first;
  return it->second;
}

void Document::apply(const Edit& edit) {
  const int64_t before = state_id();
  {
    // The pipeline's edits inside join this step: the editor's edit is undone as one.
    HistoryTransaction step(working_, edit.name);
    edit.apply(working_);
    step.commit();
  }
  const std::optional<HistoryStep> now = undo_step(working_);
  if (!now || now->id == before) return;  // nothing changed: the history is as it was
  changed(edit.touches_clips);
}

void Document::undo() {
  replayed(undo_edit(working_));
}

void Document::redo() {
  replayed(redo_edit(working_));
}

void Document::replayed(const std::optional<ReplayedStep>& step) {
  if (!step) return;
  const auto touched = [&](const char* table) {
    return std::find(step->tables.begin(), step->tables.end(), table) != step->tables.end();
  };
  changed(touched("clip") || touched("mesh") || touched("joint"));
}

void Document::changed(bool clips) {
  if (clips) {
    clips_.clear();  // an undone import may give a clip id to another clip later
    mesh_ = read_mesh(working_);
  }
  contents_ = read_contents(working_);
  undo_ = undo_step(working_);
  redo_ = redo_step(working_);
  ++revision_;
}

void Document::save() {
  path_state_ = save_working_copy(working_, path_, path_state_);
  saved_state_ = state_id();
}

void Document::save_as(const std::string& path) {
  path_state_ = save_working_copy_as(working_, path, {path_, working_.path()});
  path_ = path;
  saved_state_ = state_id();
}

const Validation& Document::validation() {
  if (validated_revision_ != revision_) {
    validation_ = validate_set(working_);
    validated_revision_ = revision_;
  }
  return validation_;
}

}  // namespace penmime::editor
