#pragma once
// The editor's panels: each draws one ImGui window from the Document and the
// EditorState, and changes the set only through actions (run_edit).

#include "editor_state.h"
#include "renderer.h"

namespace penmime::editor {

void clips_panel(EditorState& state);
// The running import's progress; when it ends, its result goes to the status line.
void import_progress(EditorState& state);
void timeline_panel(EditorState& state);
void examples_panel(EditorState& state);
// The set's problems, each a click away from its example and frame.
void validation_messages(EditorState& state, const Validation& validation);
// File > Export package: the validation report first, then the package of the set as it is now.
void export_dialog(EditorState& state, bool open);
// File > Save As: the set as it is now, to a new file the editor then edits.
void save_as_dialog(EditorState& state, bool open);
void parameter_space_panel(EditorState& state);
void viewport_panel(EditorState& state, Renderer& renderer);
// Pen source, recording and the motion parameters while previewing.
void pen_panel(EditorState& state);

}  // namespace penmime::editor
