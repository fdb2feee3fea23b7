#pragma once
// The editor's edits as undoable commands, independent of any widget: each
// one makes its change through the pipeline in a single transaction, and
// throws (SetEditError with a line for the user) without changing anything
// when the set cannot take it. Document::apply() records what undo needs.

#include <functional>
#include <optional>
#include <string>

#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/set_edits.h"

namespace penmime::editor {

struct Edit {
  std::string name;            // shown as "Undo <name>"
  bool touches_clips = false;  // may add or remove clips: undo must record the clip table
  std::function<void(MotionSetDb&)> apply;
};

// Examples are named by their (unique) names, as in `penmime set`.
Edit set_range(const std::string& example, int first_frame, int last_frame);
Edit set_module(const std::string& example, ModuleKind module);
Edit add_example(int64_t clip_id, ModuleKind module, int first_frame, int last_frame,
                 const std::string& name);
Edit delete_example(const std::string& example);

Edit move_keyframe(const std::string& example, int index, double frame);
Edit add_keyframe(const std::string& example, const ClipKeyframe& keyframe);
Edit delete_keyframe(const std::string& example, int index);
// Keyframes proposed from contacts, for one example or (empty) all of them.
Edit auto_mark(const std::optional<std::string>& example);

Edit set_parameter(const std::string& example, Parameter parameter, double value);
Edit clear_parameter(const std::string& example, Parameter parameter);

// `progress` hears of each file as it is read (for a progress bar).
Edit import_clips(const AddRequest& request, Progress progress = {});
// Contacts and computed parameters again, as `penmime set analyze`.
Edit analyze();

}  // namespace penmime::editor
