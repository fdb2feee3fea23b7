#pragma once
// The open motion set. Edits go, each in one pipeline transaction, to a
// working copy of the file (set_working_copy.h); save() writes the working
// copy's content into the original in one transaction, so the original only
// ever holds saved states.
// Undo and redo are the set's own history (set_history.h): an edit is one
// step of it, saved with the set, so the next session, and `penmime set`,
// can undo what this one did, and this one what they did.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "actions.h"
#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/set_history.h"
#include "penmime/pipeline/set_validation.h"
#include "penmime/pipeline/set_working_copy.h"

namespace penmime::editor {

// What the panels show, read once per change of the set.
struct SetContents {
  std::vector<ClipRecord> clips;
  std::vector<ExampleRecord> examples;
  std::map<int64_t, std::vector<ClipKeyframe>> keyframes;      // by example id
  std::map<int64_t, std::vector<ParameterRecord>> parameters;  // by example id
  std::map<int64_t, std::vector<FootContact>> contacts;        // by clip id
};

class Document {
 public:
  // Opens `path` (a *.pmset.sqlite) for editing through a working copy.
  explicit Document(const std::string& path);
  Document(const Document&) = delete;
  ~Document();

  const std::string& path() const { return path_; }
  MotionSetDb& set() { return working_; }
  const SetContents& contents() { return contents_; }
  // Frames of a clip, loaded once per session.
  const Clip& clip(int64_t clip_id);
  // The set's skinned mesh (nullptr without one), read again when clips change.
  const std::shared_ptr<const SkinnedMesh>& mesh() const { return mesh_; }
  // Increases with every change of the set (edit, undo, redo).
  int revision() const { return revision_; }

  // Applies `edit` as one step of the history; on an exception nothing
  // changed and the history is as before.
  void apply(const Edit& edit);
  bool can_undo() const { return undo_.has_value(); }
  bool can_redo() const { return redo_.has_value(); }
  std::string undo_name() const { return undo_ ? undo_->name : ""; }
  std::string redo_name() const { return redo_ ? redo_->name : ""; }
  // Throws SetEditError, changing nothing, when the set cannot take the step back.
  void undo();
  void redo();

  bool dirty() const { return state_id() != saved_state_; }
  // Throws SetChangedOnDisk, saving nothing, when another program changed
  // the set since it was opened or last saved: its edit is not overwritten.
  void save();
  // Writes the set as it is to the new file `path`, which the Document then
  // stands for; never over an existing file nor the set's own.
  void save_as(const std::string& path);

  // validate_set() of the current state, computed again after each change.
  const Validation& validation();

 private:
  // The state the set is in: the last done step, 0 before any.
  int64_t state_id() const { return undo_ ? undo_->id : 0; }
  void replayed(const std::optional<ReplayedStep>& step);
  void changed(bool clips);

  std::string path_;
  MotionSetDb working_;      // the working copy (set_working_copy.h)
  uint64_t path_state_ = 0;  // the file's when opened or last saved (tables_fingerprint)
  SetContents contents_;
  std::map<int64_t, Clip> clips_;
  std::shared_ptr<const SkinnedMesh> mesh_;
  std::optional<HistoryStep> undo_, redo_;  // the set's, read again after each change
  int64_t saved_state_ = 0;
  int revision_ = 0, validated_revision_ = -1;
  Validation validation_;
};

}  // namespace penmime::editor
