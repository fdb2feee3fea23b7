#pragma once
// Drives the preview each frame: keeps the runtime set in step with the
// document, reads the chosen pen source and advances the figure.

#include "editor_state.h"

namespace penmime::editor {

// Switches the viewport to the pen preview (camera behind the figure, as the
// tablet is seen: DESIGN §2) or back to clip playback.
void set_preview(EditorState& state, bool active);
// Chooses where pen samples come from; a replay starts the figure again.
void choose_source(EditorState& state, PenSource source);
// Replays the performance from `frame` (of kPerformanceFps) on.
void replay_from(EditorState& state, int frame);
// Shows the performance held at `frame`: the track's playhead dragged there.
void scrub_to(EditorState& state, int frame);
// The replay's playhead in frames of the performance.
double replay_frame(const PreviewState& p);
// Advances the preview by `dt` seconds; `now` is the pen clock (seconds).
void advance_preview(EditorState& state, double dt, double now);

}  // namespace penmime::editor
