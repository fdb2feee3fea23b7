#include "panel_layout.h"

#include <algorithm>
#include <utility>

namespace penmime::editor {
namespace {

// What the display shows where no panel is.
const ImVec4 kDisplayClear(0.1f, 0.1f, 0.11f, 1);

// Overlapping by more than a pixel each way: windows of the default layout
// touch, and their edges may fall on fractions of a pixel.
bool overlap(const PanelLayout::Window& a, const PanelLayout::Window& b) {
  return std::min(a.max.x, b.max.x) - std::max(a.min.x, b.min.x) > 1 &&
         std::min(a.max.y, b.max.y) - std::max(a.min.y, b.min.y) > 1;
}

bool overlaps_another(const std::vector<PanelLayout::Window>& windows, const std::string& name) {
  const auto self = std::find_if(windows.begin(), windows.end(),
                                 [&](const PanelLayout::Window& w) { return w.name == name; });
  if (self == windows.end()) return true;  // not seen yet: drawn as ImGui would
  return std::any_of(windows.begin(), windows.end(), [&](const PanelLayout::Window& w) {
    return &w != &*self && overlap(w, *self);
  });
}

}  // namespace

ImVec4 panel_clear_color() {
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  const auto over = [&](float c, float under) { return c * bg.w + under * (1 - bg.w); };
  return {over(bg.x, kDisplayClear.x), over(bg.y, kDisplayClear.y), over(bg.z, kDisplayClear.z), 1};
}

void start_panel_layout(PanelLayout& layout) {
  std::swap(layout.previous, layout.current);
  layout.current.clear();
}

bool begin_panel(PanelLayout& layout, const char* name, ImGuiWindowFlags flags) {
  if (!overlaps_another(layout.previous, name)) flags |= ImGuiWindowFlags_NoBackground;
  const bool open = ImGui::Begin(name, nullptr, flags);
  const ImVec2 min = ImGui::GetWindowPos(), size = ImGui::GetWindowSize();
  layout.current.push_back({name, min, ImVec2(min.x + size.x, min.y + size.y)});
  return open;
}

}  // namespace penmime::editor
