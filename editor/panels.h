#pragma once
// The editor's panels: each draws one ImGui window from the Document and the
// EditorState, and changes the set only through actions (run_edit).

#include "editor_state.h"
#include "renderer.h"

namespace penmime::editor {

void clips_panel(EditorState& state);
void timeline_panel(EditorState& state);
void examples_panel(EditorState& state);
void parameter_space_panel(EditorState& state);
void viewport_panel(EditorState& state, Renderer& renderer);

}  // namespace penmime::editor
