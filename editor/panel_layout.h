#pragma once
// Which panels need a background of their own.
//
// A frame starts with a clear in the colour a panel's background gives, so a
// panel that no other panel overlaps is drawn without one: its pixels are
// filled already. Under a software rasteriser every ImGui pixel costs a texel
// fetch and a blend, and the backgrounds of the tiled panels were a quarter
// of a pen-preview frame. A panel overlapping another (the user moved or
// resized it) keeps its background, and so does the other: neither shows
// through.

#include <imgui.h>

#include <string>
#include <vector>

namespace penmime::editor {

struct PanelLayout {
  struct Window {
    std::string name;
    ImVec2 min, max;
  };
  std::vector<Window> previous, current;  // the panels of the last frame, and of this one so far
};

// The colour to clear a frame with: the window background over the display's clear colour.
ImVec4 panel_clear_color();
// At the start of each frame, before the first begin_panel.
void start_panel_layout(PanelLayout& layout);
// ImGui::Begin for a panel: without its background where, in the last frame,
// it overlapped no other panel; records its window. End it with ImGui::End().
bool begin_panel(PanelLayout& layout, const char* name, ImGuiWindowFlags flags = 0);

}  // namespace penmime::editor
