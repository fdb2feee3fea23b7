#pragma once
// Where the named widgets were drawn, so that a script of input events
// (input_script.h) can aim at "Viewport/Clips" rather than at a pixel that
// moves when the layout changes. Recorded only while a script plays.

#include <imgui.h>

#include <map>
#include <string>

namespace penmime::editor {

struct WidgetMap {
  bool recording = false;
  std::map<std::string, ImVec4, std::less<>> previous, current;  // x0, y0, x1, y1 by name
};

// At the start of a frame: the widgets of the last frame become the ones to aim at.
void start_widget_frame(WidgetMap& map);
// Records the last ImGui item's rectangle under `name` ("Window/what"),
// when it is visible.
void name_item(WidgetMap& map, std::string_view name);
// A rectangle under `name` ("Window/what").
void name_rect(WidgetMap& map, std::string_view name, ImVec2 min, ImVec2 max);
// ImGui::Combo over `items` (each ended by '\0', as ImGui::Combo takes them),
// named `name` and its open list's items "name/item"; a list of up to 20
// items opens whole.
bool combo(WidgetMap& map, std::string_view name, const char* label, int* current,
           const char* items);

}  // namespace penmime::editor
