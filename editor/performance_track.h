#pragma once
// The recorded performance as a track in the pen preview panel (DESIGN §9).

#include <string>

#include "editor_state.h"

namespace penmime::editor {

// The trim in seconds, as the track and the status line say it: "0.50-2.00 s".
std::string trim_seconds(const FrameRange& trim);

// A bar as long as the performance between "[" and "]" (set in and out at
// the playhead): the playhead scrubs it, the in and out markers trim what
// Export, Save and Replay use.
void performance_track(EditorState& state);

}  // namespace penmime::editor
