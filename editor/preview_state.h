#pragma once
// What the pen preview keeps between frames (DESIGN §9): whether the viewport
// previews the figure or plays clips, the chosen pen source and its state,
// and the forms of the record panel.

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "pen_emulation.h"
#include "pen_preview.h"
#include "tablet_source.h"

namespace penmime::editor {

enum class PenSource { mouse, gamepad, tablet, replay };
inline constexpr const char* kPenSourceNames = "Mouse\0Gamepad\0Tablet\0Replay\0";

// The parameter-space plot driving the figure instead of the pen (while it is dragged).
struct PlotDrive {
  ModuleKind module;
  ParameterValues parameters;
};

struct PreviewState {
  bool active = false;  // the viewport shows the pen preview, not clip playback
  PenPreview preview;
  PenSource source = PenSource::mouse;
  MousePen mouse;
  MouseInput mouse_input;  // gathered by the viewport, taken by the next update
  GamepadPen gamepad;
  std::string gamepad_name;              // of the gamepad in use, "" when none is connected
  std::unique_ptr<TabletSource> tablet;  // opened when chosen
  // The replay's playhead, seconds into the performance; held, it stays
  // where the track was scrubbed to or where a replay without loop ended.
  double replay_elapsed = 0;
  bool replay_held = false;
  bool loop = false;             // the replay wraps from the trim's last frame to its first
  std::vector<PenSample> fresh;  // the samples of this frame
  PenSample pen;                 // the latest sample, for the gizmos
  std::optional<PlotDrive> plot_drive;
  char motion_path[1024] = "performance.bvh";
  char trace_path[1024] = "performance.pen.csv";
};

}  // namespace penmime::editor
