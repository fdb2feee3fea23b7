#include "editor_state.h"

#include <cmath>

namespace penmime::editor {

const ExampleRecord* find_example(EditorState& state, const std::string& name) {
  if (!state.document || name.empty()) return nullptr;
  for (const ExampleRecord& e : state.document->contents().examples)
    if (e.name == name) return &e;
  return nullptr;
}

const ExampleRecord* selected_example(EditorState& state) {
  return find_example(state, state.example);
}

void select_example(EditorState& state, const ExampleRecord& e) {
  state.example = e.name;
  if (state.clip_id != e.clip_id) state.frame_figure = true;
  state.clip_id = e.clip_id;
  state.frame = e.first_frame;
  state.drag = {};
}

void request_edit(EditorState& state, Edit edit) {
  state.requested_edits.push_back(std::move(edit));
}

void apply_requested_edits(EditorState& state) {
  std::vector<Edit> edits = std::move(state.requested_edits);
  state.requested_edits.clear();
  if (!state.document) return;
  for (const Edit& edit : edits) try {
      state.document->apply(edit);
      state.status = "done: " + edit.name;
    } catch (const std::exception& e) {
      state.status = edit.name + ": " + e.what();
    }
}

const ClipRecord* current_clip(EditorState& state) {
  if (!state.document) return nullptr;
  for (const ClipRecord& c : state.document->contents().clips)
    if (c.id == state.clip_id) return &c;
  return nullptr;
}

void advance_playback(EditorState& state, double dt) {
  const ClipRecord* clip = current_clip(state);
  if (!clip || !state.playing) return;
  const ExampleRecord* e = selected_example(state);
  const double first = e ? e->first_frame : 0;
  const double last = e ? e->last_frame : clip->frame_count - 1;
  state.frame += dt / clip->frame_time;
  if (state.frame > last || state.frame < first)
    state.frame =
        first + std::fmod(std::max(state.frame - first, 0.0), std::max(last - first, 1.0));
}

ImU32 module_color(ModuleKind module, float alpha) {
  // Hues spread around the wheel, one per module, equally bright.
  const float hue = static_cast<float>(module) / kModuleKindCount;
  float r, g, b;
  ImGui::ColorConvertHSVtoRGB(hue, 0.55f, 0.85f, r, g, b);
  return ImGui::ColorConvertFloat4ToU32(ImVec4(r, g, b, alpha));
}

}  // namespace penmime::editor
