#pragma once
// What the editor shows and holds at one frame, as JSON (`"state": FILE` in
// an input script): the mode, the selection, the camera, the pen preview's
// figure, the selected example's keyframes and parameters, the history, and
// where the named widgets are. Tests read it to see what a click did.

#include <string>

#include "editor_state.h"

namespace penmime::editor {

// Writes the report to `path` (a temporary name, then renamed); false on failure.
bool write_state_report(const std::string& path, EditorState& state, int frame);

}  // namespace penmime::editor
