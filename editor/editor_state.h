#pragma once
// What the editor shows and where the user is, apart from the set itself
// (which only the Document holds): one struct the panels read and write.

#include <imgui.h>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>

#include "camera.h"
#include "coverage_shading.h"
#include "document.h"
#include "file_browser.h"
#include "import_job.h"
#include "panel_layout.h"
#include "preview_state.h"
#include "widget_map.h"

namespace penmime::editor {

struct KeyframeDrag {
  int index = -1;    // keyframe of the selected example being dragged, -1 for none
  double frame = 0;  // where it is now; the move is one edit on release
};

// The fields of the import and new-example forms, kept between frames.
struct ImportForm {
  char path[1024] = "";
  int module = 0;  // 0: clips only; k: module k - 1
  bool one_cycle = false;
  FileBrowser browser;  // Import > Browse...
};
struct NewExampleForm {
  char name[128] = "";
  int module = 0;
};

struct EditorState {
  std::unique_ptr<Document> document;
  int64_t clip_id = 0;  // the clip in the viewport and the timeline, 0 for none
  std::string example;  // the selected example, "" for none
  double frame = 0;     // current clip frame, fractional while playing
  bool playing = false;
  Camera camera;
  bool follow = true;        // the camera target follows the figure
  bool show_mesh = true;     // the set's skinned mesh, when it has one, rather than the skeleton
  bool frame_figure = true;  // frame the figure at the next draw (F)
  KeyframeDrag drag;
  ModuleKind plot_module = ModuleKind::locomotion;
  ModuleKind plot_followed = ModuleKind::locomotion;  // the figure's module the plot last followed
  // Per module, indices into module_parameters() of the plot's x and y.
  int plot_axes[kModuleKindCount][2] = {{0, 1}, {0, 1}, {0, 1}, {0, 1}, {0, 1},
                                        {0, 1}, {0, 1}, {0, 1}, {0, 1}};
  ImGuiTextFilter plot_filter;       // names of the examples the plot labels and lists
  CoverageShading coverage_shading;  // of the parameter-space plot, kept between frames
  int new_keyframe_kind = 0;
  char open_path[1024] = "";  // File > Open
  FileBrowser open_browser;
  char save_as_path[1024] = "";           // File > Save As
  std::string save_as_error;              // why the last Save As failed, shown in its dialog
  char export_path[1024] = "";            // File > Export package
  std::string export_error;               // why the last export failed, shown in its dialog
  std::unique_ptr<ImportJob> import_job;  // while set, the Document is the job's
  ImportForm import_form;
  NewExampleForm new_example;
  // Edits asked for by this frame's widgets, applied after the panels, so no
  // panel holds a record of the set across the change it asked for.
  std::vector<Edit> requested_edits;
  std::string status;    // the last refusal or result, for the status line
  PreviewState preview;  // the pen preview (viewport mode, pen source, recording)
  PanelLayout panel_layout;
  WidgetMap widgets;  // where the named widgets are, while an input script plays
};

// The record of the example called `name`, or nullptr.
const ExampleRecord* find_example(EditorState& state, const std::string& name);
// The selected example's record, if it still exists.
const ExampleRecord* selected_example(EditorState& state);
void select_example(EditorState& state, const ExampleRecord& e);
// Asks for `edit`, applied at the end of the frame by apply_requested_edits().
void request_edit(EditorState& state, Edit edit);
// Applies the frame's edits in order, putting a refusal in the status line
// instead of throwing.
void apply_requested_edits(EditorState& state);
// The current clip's record (nullptr without one).
const ClipRecord* current_clip(EditorState& state);
// Moves the current frame on by `dt` seconds while playing, looping over the
// selected example's range, or the whole clip.
void advance_playback(EditorState& state, double dt);
ImU32 module_color(ModuleKind module, float alpha = 1);

}  // namespace penmime::editor
