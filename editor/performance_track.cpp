// The recorded performance as a track: a bar as long as its motion, a
// playhead dragged to scrub the figure through it, and in and out markers
// dragged (or set at the playhead) to trim it.

#include "performance_track.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "frame_axis.h"
#include "pen_input.h"

namespace penmime::editor {
namespace {

constexpr float kTrackHeight = 24, kMarkerWidth = 10, kButtonWidth = 18;
constexpr ImU32 kTrimColor = IM_COL32(240, 200, 80, 255);

// The trim with its first (`in`) or last frame moved to `frame`; the other
// end stays put, and the trim keeps at least one frame.
FrameRange moved_end(FrameRange trim, bool in, int frame) {
  if (in)
    trim.first = std::min(frame, trim.last - 1);
  else
    trim.last = std::max(frame, trim.first + 1);
  return trim;
}

// A trim marker: a bracket with an invisible button over it that drags its
// end of the trim, the figure showing the frame it is dragged to.
void trim_marker(EditorState& state, const FrameAxis& axis, float top, bool in) {
  PenPreview& preview = state.preview.preview;
  const auto marked = [&] { return in ? preview.trim().first : preview.trim().last; };
  const float x = axis.x(marked());
  ImGui::SetCursorScreenPos(ImVec2(x - kMarkerWidth / 2, top));
  ImGui::InvisibleButton(in ? "in" : "out", ImVec2(kMarkerWidth, kTrackHeight));
  name_item(state.widgets, in ? "Pen/in marker" : "Pen/out marker");
  if (ImGui::IsItemActive() && ImGui::IsMouseDragging(ImGuiMouseButton_Left, 1)) {
    preview.set_trim(
        moved_end(preview.trim(), in, int(std::lround(axis.frame(ImGui::GetIO().MousePos.x)))));
    scrub_to(state, marked());
  }
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("%s %.2f s\ndrag to trim", in ? "in" : "out", marked() / kPerformanceFps);
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const float tick = in ? 5 : -5, bottom = top + kTrackHeight;
  draw->AddLine(ImVec2(x, top), ImVec2(x, bottom), kTrimColor, 2);
  draw->AddLine(ImVec2(x, top + 1), ImVec2(x + tick, top + 1), kTrimColor, 2);
  draw->AddLine(ImVec2(x, bottom - 1), ImVec2(x + tick, bottom - 1), kTrimColor, 2);
}

void bar(ImDrawList* draw, const FrameAxis& axis, float top, FrameRange trim) {
  const float bottom = top + kTrackHeight;
  draw->AddRectFilled(ImVec2(axis.x0, top), ImVec2(axis.x0 + axis.width, bottom),
                      IM_COL32(32, 33, 37, 255), 3);
  draw->AddRectFilled(ImVec2(axis.x(trim.first), top + 3), ImVec2(axis.x(trim.last), bottom - 3),
                      IM_COL32(80, 120, 170, 200));
  // A tick each second, to read lengths off the bar.
  for (int frame = 0; frame < axis.frame_count; frame += int(kPerformanceFps))
    draw->AddLine(ImVec2(axis.x(frame), bottom - 6), ImVec2(axis.x(frame), bottom),
                  IM_COL32(160, 160, 160, 255));
}

// "[" or "]": the trim's first or last frame set at the playhead, as an
// editor's I and O keys mark them.
void set_at_playhead(EditorState& state, bool in) {
  PreviewState& p = state.preview;
  ImGui::BeginDisabled(p.source != PenSource::replay);  // no playhead otherwise
  if (ImGui::Button(in ? "[" : "]", ImVec2(kButtonWidth, kTrackHeight))) {
    p.preview.set_trim(moved_end(p.preview.trim(), in, int(std::lround(replay_frame(p)))));
  }
  name_item(state.widgets, in ? "Pen/Set in" : "Pen/Set out");
  if (ImGui::IsItemHovered(ImGuiHoveredFlags_AllowWhenDisabled))
    ImGui::SetTooltip(in ? "set in at the playhead" : "set out at the playhead");
  ImGui::EndDisabled();
}

// The trim as numbers, inside the bar: one row for the whole track.
void trim_text(ImDrawList* draw, const FrameAxis& axis, float top, FrameRange trim) {
  const std::string text =
      trim_seconds(trim) + ", " + std::to_string(trim.last - trim.first + 1) + " frames";
  const ImVec2 size = ImGui::CalcTextSize(text.c_str());
  const ImVec2 at(axis.x0 + std::max((axis.width - size.x) / 2, 0.0f),
                  top + (kTrackHeight - size.y) / 2);
  draw->PushClipRect(ImVec2(axis.x0, top), ImVec2(axis.x0 + axis.width, top + kTrackHeight), true);
  draw->AddText(at, IM_COL32(235, 235, 235, 255), text.c_str());
  draw->PopClipRect();
}

}  // namespace

std::string trim_seconds(const FrameRange& trim) {
  char text[64];
  std::snprintf(text, sizeof text, "%.2f-%.2f s", trim.first / kPerformanceFps,
                trim.last / kPerformanceFps);
  return text;
}

void performance_track(EditorState& state) {
  PreviewState& p = state.preview;
  set_at_playhead(state, true);
  ImGui::SameLine();
  ImDrawList* draw = ImGui::GetWindowDrawList();
  const ImVec2 origin = ImGui::GetCursorScreenPos();
  const float room =
      ImGui::GetContentRegionAvail().x - kButtonWidth - ImGui::GetStyle().ItemSpacing.x;
  // Room for the markers' brackets either side of the bar.
  const FrameAxis axis{origin.x + kMarkerWidth / 2, std::max(room - kMarkerWidth, 50.0f),
                       p.preview.performance_frames() + 1};
  const FrameRange trim = p.preview.trim();
  bar(draw, axis, origin.y, trim);
  trim_text(draw, axis, origin.y, trim);
  // The markers before the bar's own button, so that they take the hover over it.
  trim_marker(state, axis, origin.y, true);
  trim_marker(state, axis, origin.y, false);
  ImGui::SetCursorScreenPos(ImVec2(axis.x0, origin.y));
  ImGui::InvisibleButton("track", ImVec2(axis.width, kTrackHeight));
  name_item(state.widgets, "Pen/track");
  if (ImGui::IsItemActive())
    scrub_to(state, int(std::lround(axis.frame(ImGui::GetIO().MousePos.x))));
  if (ImGui::IsItemHovered())
    ImGui::SetTooltip("%.2f s\ndrag to scrub",
                      axis.frame(ImGui::GetIO().MousePos.x) / kPerformanceFps);
  if (p.source == PenSource::replay) {
    const float x = axis.x(replay_frame(p));
    draw->AddLine(ImVec2(x, origin.y - 2), ImVec2(x, origin.y + kTrackHeight + 2),
                  IM_COL32(255, 255, 255, 230), 2);
  }
  ImGui::SameLine(0, kMarkerWidth / 2 + ImGui::GetStyle().ItemSpacing.x);
  set_at_playhead(state, false);
}

}  // namespace penmime::editor
