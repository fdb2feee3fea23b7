#include "widget_map.h"

#include <cstring>
#include <utility>
#include <vector>

namespace penmime::editor {

void start_widget_frame(WidgetMap& map) {
  std::swap(map.previous, map.current);
  map.current.clear();
}

// An item scrolled out of its window is not on screen: a script cannot aim at it.
void name_item(WidgetMap& map, std::string_view name) {
  if (map.recording && ImGui::IsItemVisible())
    name_rect(map, name, ImGui::GetItemRectMin(), ImGui::GetItemRectMax());
}

void name_rect(WidgetMap& map, std::string_view name, ImVec2 min, ImVec2 max) {
  if (map.recording)
    map.current.insert_or_assign(std::string(name), ImVec4(min.x, min.y, max.x, max.y));
}

bool combo(WidgetMap& map, std::string_view name, const char* label, int* current,
           const char* items) {
  std::vector<const char*> list;
  for (const char* item = items; *item; item += std::strlen(item) + 1) list.push_back(item);
  // Every list the editor offers (modules and "clips only", keyframe kinds,
  // parameters) fits whole, with no scrolling to find an item.
  const bool open =
      ImGui::BeginCombo(label, *current >= 0 && *current < int(list.size()) ? list[*current] : "",
                        ImGuiComboFlags_HeightLarge);
  name_item(map, name);
  if (!open) return false;
  bool changed = false;
  for (int k = 0; k < int(list.size()); ++k) {
    ImGui::PushID(k);
    if (ImGui::Selectable(list[k], k == *current) && k != *current) *current = k, changed = true;
    if (k == *current) ImGui::SetItemDefaultFocus();
    name_item(map, std::string(name) + "/" + list[k]);
    ImGui::PopID();
  }
  ImGui::EndCombo();
  return changed;
}

}  // namespace penmime::editor
