#pragma once
// The editor's tiled layout: clips over examples on the left, the viewport
// over the timeline (or the pen panel) in the middle, the parameter space on
// the right, with splitters in the gutters between them. The sizes are the
// user's, kept in ImGui's ini file ([PenmimeLayout][Panels]), and fitted to
// the window every frame so that each panel keeps a usable size from 1024x768
// up.
//
// The panels are child windows of one workspace window without background:
// the frame's clear has the window background's colour, so no pixel is
// filled twice (on a software rasteriser every ImGui pixel costs a texel
// fetch and a blend).

#include <imgui.h>

namespace penmime::editor {

// What the user chose, in pixels (the left split as the clips' share of the column).
struct PanelSizes {
  float left = 380, right = 320, bottom = 180;
  float left_split = 0.4f;
  bool operator==(const PanelSizes&) const = default;
};

struct PanelRect {
  ImVec2 min, max;
  ImVec2 size() const { return ImVec2(max.x - min.x, max.y - min.y); }
};
struct PanelRects {
  PanelRect clips, examples, viewport, bottom, parameters;
};

inline constexpr float kGutter = 6;  // pixels between panels, where the splitters are

// `sizes` made to fit an `area` of the window: the middle column keeps at least
// 40 % of the width, the side columns and the bottom row their minimum.
PanelSizes fitted(const PanelSizes& sizes, ImVec2 area);
// The panels' rectangles for fitted sizes over the area at `origin`.
PanelRects panel_rects(const PanelSizes& sizes, ImVec2 origin, ImVec2 area);

struct PanelLayout {
  PanelSizes sizes;  // as the user left them
  PanelRects rects;  // this frame's
  PanelRect next;    // where the next begin_panel goes
};

// The colour to clear a frame with: the window background's.
ImVec4 panel_clear_color();
// Keeps `layout.sizes` in ImGui's ini file; call once after ImGui::CreateContext().
void register_layout_settings(PanelLayout& layout);
// The workspace window under the menu bar; computes this frame's rectangles.
void begin_workspace(PanelLayout& layout);
// The splitters, then the end of the workspace window.
void end_workspace(PanelLayout& layout);
// A panel at `layout.next`, titled `name` unless `titled` is false; end it with end_panel().
bool begin_panel(PanelLayout& layout, const char* name, ImGuiWindowFlags flags = 0,
                 bool titled = true);
void end_panel();

}  // namespace penmime::editor
