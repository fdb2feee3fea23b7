// Timeline: transport and scrubbing, contact bars per foot, example ranges
// as coloured spans, and the selected example's keyframes as draggable markers.

#include <algorithm>
#include <cmath>

#include "frame_axis.h"
#include "panels.h"

namespace penmime::editor {
namespace {

constexpr float kLabelWidth = 80, kSpanRow = 20, kFootRow = 14, kKeyRow = 26;

const char* short_name(KeyframeKind kind) {
  switch (kind) {
    case KeyframeKind::left_down:
      return "LD";
    case KeyframeKind::left_up:
      return "LU";
    case KeyframeKind::right_down:
      return "RD";
    case KeyframeKind::right_up:
      return "RU";
    case KeyframeKind::takeoff:
      return "TO";
    case KeyframeKind::landing:
      return "LA";
  }
  return "?";
}

ImU32 keyframe_color(KeyframeKind kind) {
  switch (kind) {
    case KeyframeKind::left_down:
    case KeyframeKind::left_up:
      return IM_COL32(90, 170, 255, 255);
    case KeyframeKind::right_down:
    case KeyframeKind::right_up:
      return IM_COL32(255, 150, 60, 255);
    default:
      return IM_COL32(120, 220, 120, 255);
  }
}

void transport(EditorState& state, const ClipRecord& clip) {
  if (ImGui::Button(state.playing ? "Pause" : "Play", ImVec2(56, 0)))
    state.playing = !state.playing;
  name_item(state.widgets, "Timeline/Play");
  ImGui::SameLine();
  if (ImGui::ArrowButton("back", ImGuiDir_Left))
    state.frame = std::max(0.0, std::floor(state.frame) - 1);
  name_item(state.widgets, "Timeline/back");
  ImGui::SameLine();
  if (ImGui::ArrowButton("forward", ImGuiDir_Right))
    state.frame = std::min<double>(clip.frame_count - 1, std::floor(state.frame) + 1);
  name_item(state.widgets, "Timeline/forward");
  ImGui::SameLine();
  ImGui::SetNextItemWidth(-260);
  float frame = static_cast<float>(state.frame);
  if (ImGui::SliderFloat("##frame", &frame, 0, float(clip.frame_count - 1), "frame %.0f"))
    state.frame = frame;
  name_item(state.widgets, "Timeline/frame");
  ImGui::SameLine();
  ImGui::Text("%.2f s / %.2f s  %s", state.frame * clip.frame_time,
              (clip.frame_count - 1) * clip.frame_time, clip.name.c_str());
}

void row_label(ImDrawList* draw, ImVec2 origin, float y, const char* text) {
  draw->AddText(ImVec2(origin.x + 4, y), IM_COL32(180, 180, 180, 255), text);
}

void example_spans(EditorState& state, ImDrawList* draw, const FrameAxis& axis, float y) {
  for (const ExampleRecord& e : state.document->contents().examples) {
    if (e.clip_id != state.clip_id) continue;
    const bool selected = e.name == state.example;
    const ImVec2 a(axis.x(e.first_frame), y + 2), b(axis.x(e.last_frame), y + kSpanRow - 2);
    draw->AddRectFilled(a, b, module_color(e.module, selected ? 0.95f : 0.55f), 3);
    if (selected) draw->AddRect(a, b, IM_COL32_WHITE, 3, 0, 2);
    draw->PushClipRect(a, b, true);
    draw->AddText(ImVec2(a.x + 4, a.y + 1), IM_COL32(20, 20, 20, 255), e.name.c_str());
    draw->PopClipRect();
  }
}

void contact_bars(EditorState& state, ImDrawList* draw, const FrameAxis& axis, float y) {
  const auto found = state.document->contents().contacts.find(state.clip_id);
  if (found == state.document->contents().contacts.end()) return;
  for (const FootContact& c : found->second) {
    const float row = y + (c.foot == Foot::left ? 0 : kFootRow);
    draw->AddRectFilled(
        ImVec2(axis.x(c.first_frame), row + 2), ImVec2(axis.x(c.last_frame), row + kFootRow - 2),
        c.foot == Foot::left ? IM_COL32(90, 170, 255, 200) : IM_COL32(255, 150, 60, 200));
  }
}

// Markers are invisible buttons so that each can be dragged; the move
// becomes one edit when the mouse is released.
void keyframe_markers(EditorState& state, const ExampleRecord& e, ImDrawList* draw,
                      const FrameAxis& axis, float y, float canvas_top, float canvas_bottom) {
  const std::vector<ClipKeyframe>& keyframes = state.document->contents().keyframes.at(e.id);
  for (int k = 0; k < static_cast<int>(keyframes.size()); ++k) {
    const bool dragging = state.drag.index == k;
    const double frame = dragging ? state.drag.frame : keyframes[k].frame;
    const float x = axis.x(frame);
    ImGui::SetCursorScreenPos(ImVec2(x - 8, y));
    ImGui::PushID(k);
    ImGui::InvisibleButton("key", ImVec2(16, kKeyRow));
    name_item(state.widgets, "Timeline/keyframe " + std::to_string(k));
    if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 1)) {
      // Whole frames, strictly between the neighbours and inside the range.
      const double lo = k > 0 ? keyframes[k - 1].frame + 1 : e.first_frame;
      const double hi = k + 1 < int(keyframes.size()) ? keyframes[k + 1].frame - 1 : e.last_frame;
      state.drag = {k, std::clamp(std::round(axis.frame(ImGui::GetIO().MousePos.x)), lo, hi)};
      state.frame = state.drag.frame;
    }
    if (ImGui::IsItemDeactivated() && dragging) {
      if (state.drag.frame != keyframes[k].frame)
        request_edit(state, move_keyframe(e.name, k, state.drag.frame));
      state.drag = {};
    } else if (ImGui::IsItemClicked(ImGuiMouseButton_Left)) {
      state.frame = keyframes[k].frame;
    }
    if (ImGui::IsItemClicked(ImGuiMouseButton_Right))
      request_edit(state, delete_keyframe(e.name, k));
    if (ImGui::IsItemHovered())
      ImGui::SetTooltip("%s at frame %.1f\ndrag to move, right-click to delete",
                        std::string(keyframe_name(keyframes[k].kind)).c_str(), frame);
    ImGui::PopID();
    const ImU32 color = keyframe_color(keyframes[k].kind);
    draw->AddLine(ImVec2(x, canvas_top), ImVec2(x, canvas_bottom), color & 0x60FFFFFF);
    draw->AddTriangleFilled(ImVec2(x - 6, y + 2), ImVec2(x + 6, y + 2), ImVec2(x, y + 12), color);
    draw->AddText(ImVec2(x - 7, y + 12), color, short_name(keyframes[k].kind));
  }
}

void keyframe_tools(EditorState& state, const ExampleRecord* e) {
  ImGui::BeginDisabled(!e);
  std::string kinds;
  for (int k = 0; k < kKeyframeKindCount; ++k)
    kinds += std::string(keyframe_name(static_cast<KeyframeKind>(k))) + '\0';
  ImGui::SetNextItemWidth(110);
  combo(state.widgets, "Timeline/kind", "##kind", &state.new_keyframe_kind, kinds.c_str());
  ImGui::SameLine();
  if (ImGui::Button("Add keyframe here"))
    request_edit(state,
                 add_keyframe(e->name, {std::round(state.frame),
                                        static_cast<KeyframeKind>(state.new_keyframe_kind)}));
  name_item(state.widgets, "Timeline/Add keyframe here");
  ImGui::SameLine();
  if (ImGui::Button("Auto-mark example")) request_edit(state, auto_mark(e->name));
  name_item(state.widgets, "Timeline/Auto-mark example");
  ImGui::EndDisabled();
  ImGui::SameLine();
  if (ImGui::Button("Auto-mark all")) request_edit(state, auto_mark(std::nullopt));
  name_item(state.widgets, "Timeline/Auto-mark all");
  ImGui::SameLine();
  ImGui::TextDisabled(e ? "keyframes of %s" : "select an example to edit its keyframes",
                      e ? e->name.c_str() : "");
}

}  // namespace

void timeline_panel(EditorState& state) {
  begin_panel(state.panel_layout, "Timeline");
  const ClipRecord* clip = current_clip(state);
  if (!clip) {
    ImGui::TextDisabled("Select a clip or an example.");
    end_panel();
    return;
  }
  transport(state, *clip);
  const ExampleRecord* e = selected_example(state);
  if (e && e->clip_id != clip->id) e = nullptr;

  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float width = std::max(ImGui::GetContentRegionAvail().x, kLabelWidth + 50);
  const float height = kSpanRow + 2 * kFootRow + kKeyRow + 4;
  const FrameAxis axis{origin.x + kLabelWidth, width - kLabelWidth - 8, clip->frame_count};
  const float spans_y = origin.y, feet_y = spans_y + kSpanRow, keys_y = feet_y + 2 * kFootRow + 2;
  draw->AddRectFilled(ImVec2(axis.x0, origin.y), ImVec2(axis.x0 + axis.width, origin.y + height),
                      IM_COL32(32, 33, 37, 255));
  row_label(draw, origin, spans_y + 3, "examples");
  row_label(draw, origin, feet_y, "left foot");
  row_label(draw, origin, feet_y + kFootRow, "right foot");
  row_label(draw, origin, keys_y + 6, "keyframes");
  example_spans(state, draw, axis, spans_y);
  contact_bars(state, draw, axis, feet_y);
  if (e) keyframe_markers(state, *e, draw, axis, keys_y, origin.y, origin.y + height);

  // The canvas behind the markers: click or drag to scrub, click a span to select its example.
  ImGui::SetCursorScreenPos(ImVec2(axis.x0, origin.y));
  ImGui::InvisibleButton("scrub", ImVec2(axis.width, height));
  name_item(state.widgets, "Timeline/canvas");
  if (ImGui::IsItemActive()) state.frame = axis.frame(ImGui::GetIO().MousePos.x);
  if (ImGui::IsItemClicked() && ImGui::GetIO().MousePos.y < spans_y + kSpanRow)
    for (const ExampleRecord& other : state.document->contents().examples)
      if (other.clip_id == clip->id && state.frame >= other.first_frame &&
          state.frame <= other.last_frame)
        state.example = other.name;
  const float cursor = axis.x(state.frame);
  draw->AddLine(ImVec2(cursor, origin.y), ImVec2(cursor, origin.y + height),
                IM_COL32(255, 255, 255, 220), 2);
  keyframe_tools(state, e);
  end_panel();
}

}  // namespace penmime::editor
