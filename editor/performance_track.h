#pragma once
// The recorded performance as a track in the pen preview panel (DESIGN §9).

#include "editor_state.h"

namespace penmime::editor {

// A bar as long as the performance between "[" and "]" (set in and out at
// the playhead): the playhead scrubs it, the in and out markers trim what
// Export, Save and Replay use.
void performance_track(EditorState& state);

}  // namespace penmime::editor
