#include "panel_layout.h"

#include <imgui_internal.h>

#include <algorithm>
#include <cstdio>
#include <string_view>

namespace penmime::editor {
namespace {

constexpr float kMinSide = 200, kMinBottom = 110, kMiddleShare = 0.4f;

// Drags a splitter of `id` over the rectangle; returns the mouse motion along its axis.
float splitter(const char* id, ImVec2 min, ImVec2 max, bool vertical) {
  ImGui::SetCursorScreenPos(min);
  ImGui::InvisibleButton(id, ImVec2(std::max(max.x - min.x, 1.0f), std::max(max.y - min.y, 1.0f)));
  const bool active = ImGui::IsItemActive();
  if (active || ImGui::IsItemHovered())
    ImGui::SetMouseCursor(vertical ? ImGuiMouseCursor_ResizeEW : ImGuiMouseCursor_ResizeNS);
  if (active || ImGui::IsItemHovered())
    ImGui::GetWindowDrawList()->AddRectFilled(
        min, max,
        ImGui::GetColorU32(active ? ImGuiCol_SeparatorActive : ImGuiCol_SeparatorHovered));
  if (!active) return 0;
  const ImVec2 delta = ImGui::GetIO().MouseDelta;
  return vertical ? delta.x : delta.y;
}

void* read_open(ImGuiContext*, ImGuiSettingsHandler* handler, const char* name) {
  return std::string_view(name) == "Panels" ? handler->UserData : nullptr;
}

void read_line(ImGuiContext*, ImGuiSettingsHandler*, void* entry, const char* line) {
  PanelSizes& s = *static_cast<PanelSizes*>(entry);
  float v = 0;
  // Values the file cannot mean (negative, absurd) are left at what they were.
  if (std::sscanf(line, "Left=%f", &v) == 1 && v > 0 && v < 1e5f) s.left = v;
  if (std::sscanf(line, "Right=%f", &v) == 1 && v > 0 && v < 1e5f) s.right = v;
  if (std::sscanf(line, "Bottom=%f", &v) == 1 && v > 0 && v < 1e5f) s.bottom = v;
  if (std::sscanf(line, "LeftSplit=%f", &v) == 1 && v > 0 && v < 1) s.left_split = v;
}

void write_all(ImGuiContext*, ImGuiSettingsHandler* handler, ImGuiTextBuffer* out) {
  const PanelSizes& s = *static_cast<const PanelSizes*>(handler->UserData);
  out->appendf("[%s][Panels]\nLeft=%.0f\nRight=%.0f\nBottom=%.0f\nLeftSplit=%.3f\n\n",
               handler->TypeName, s.left, s.right, s.bottom, s.left_split);
}

// The width the two side columns may take together.
float side_room(ImVec2 area) {
  return std::max(area.x * (1 - kMiddleShare) - 2 * kGutter, 2 * kMinSide);
}

}  // namespace

PanelSizes fitted(const PanelSizes& sizes, ImVec2 area) {
  PanelSizes s = sizes;
  // The side columns give way first, in proportion, down to their minimum.
  const float sides = side_room(area);
  s.left = std::max(s.left, kMinSide), s.right = std::max(s.right, kMinSide);
  if (s.left + s.right > sides) {
    const float scale = sides / (s.left + s.right);
    s.left = std::max(s.left * scale, kMinSide), s.right = std::max(s.right * scale, kMinSide);
    // A column held at its minimum leaves the rest to the other.
    if (s.left + s.right > sides) (s.left > s.right ? s.left : s.right) = sides - kMinSide;
  }
  s.bottom = std::clamp(s.bottom, kMinBottom, std::max(area.y * 0.6f, kMinBottom));
  s.left_split = std::clamp(s.left_split, 0.15f, 0.85f);
  return s;
}

PanelRects panel_rects(const PanelSizes& sizes, ImVec2 origin, ImVec2 area) {
  const PanelSizes s = fitted(sizes, area);
  const float x0 = origin.x, y0 = origin.y, x1 = origin.x + area.x, y1 = origin.y + area.y;
  const float left = x0 + s.left, right = x1 - s.right, bottom = y1 - s.bottom;
  const float split = y0 + (area.y - kGutter) * s.left_split;
  PanelRects r;
  r.clips = {ImVec2(x0, y0), ImVec2(left, split)};
  r.examples = {ImVec2(x0, split + kGutter), ImVec2(left, y1)};
  r.viewport = {ImVec2(left + kGutter, y0), ImVec2(right - kGutter, bottom)};
  r.bottom = {ImVec2(left + kGutter, bottom + kGutter), ImVec2(right - kGutter, y1)};
  r.parameters = {ImVec2(right, y0), ImVec2(x1, y1)};
  return r;
}

ImVec4 panel_clear_color() {
  // What the display shows where no panel is, under the window background.
  const ImVec4 under(0.1f, 0.1f, 0.11f, 1);
  const ImVec4 bg = ImGui::GetStyle().Colors[ImGuiCol_WindowBg];
  const auto over = [&](float c, float u) { return c * bg.w + u * (1 - bg.w); };
  return {over(bg.x, under.x), over(bg.y, under.y), over(bg.z, under.z), 1};
}

void register_layout_settings(PanelLayout& layout) {
  ImGuiSettingsHandler handler;
  handler.TypeName = "PenmimeLayout";
  handler.TypeHash = ImHashStr("PenmimeLayout");
  handler.ReadOpenFn = read_open;
  handler.ReadLineFn = read_line;
  handler.WriteAllFn = write_all;
  handler.UserData = &layout.sizes;
  ImGui::GetCurrentContext()->SettingsHandlers.push_back(handler);
}

void begin_workspace(PanelLayout& layout) {
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  ImGui::SetNextWindowPos(viewport->WorkPos);
  ImGui::SetNextWindowSize(viewport->WorkSize);
  ImGui::PushStyleVar(ImGuiStyleVar_WindowPadding, ImVec2(0, 0));
  ImGui::PushStyleVar(ImGuiStyleVar_WindowBorderSize, 0);
  ImGui::Begin("##workspace", nullptr,
               ImGuiWindowFlags_NoDecoration | ImGuiWindowFlags_NoBackground |
                   ImGuiWindowFlags_NoBringToFrontOnFocus | ImGuiWindowFlags_NoSavedSettings |
                   ImGuiWindowFlags_NoMove | ImGuiWindowFlags_NoNavFocus);
  ImGui::PopStyleVar(2);
  layout.rects = panel_rects(layout.sizes, viewport->WorkPos, viewport->WorkSize);
}

void end_workspace(PanelLayout& layout) {
  const PanelRects& r = layout.rects;
  const ImGuiViewport* viewport = ImGui::GetMainViewport();
  PanelSizes s = fitted(layout.sizes, viewport->WorkSize);
  const PanelSizes before = s;
  // A column grows into the middle, up to its share, never into the other column.
  const float room = side_room(viewport->WorkSize);
  s.left = std::min(s.left + splitter("##split left", ImVec2(r.clips.max.x, r.clips.min.y),
                                      ImVec2(r.viewport.min.x, r.examples.max.y), true),
                    room - s.right);
  s.right =
      std::min(s.right - splitter("##split right", ImVec2(r.viewport.max.x, r.parameters.min.y),
                                  ImVec2(r.parameters.min.x, r.parameters.max.y), true),
               room - s.left);
  s.bottom -= splitter("##split bottom", ImVec2(r.viewport.min.x, r.viewport.max.y),
                       ImVec2(r.viewport.max.x, r.bottom.min.y), false);
  const float column = r.examples.max.y - r.clips.min.y - kGutter;
  s.left_split += splitter("##split clips", ImVec2(r.clips.min.x, r.clips.max.y),
                           ImVec2(r.clips.max.x, r.examples.min.y), false) /
                  std::max(column, 1.0f);
  // Only a drag changes what the user chose: a smaller window fits it, not forgets it.
  if (!(s == before)) {
    layout.sizes = fitted(s, viewport->WorkSize);
    ImGui::MarkIniSettingsDirty();
  }
  ImGui::End();
}

bool begin_panel(PanelLayout& layout, const char* name, ImGuiWindowFlags flags, bool titled) {
  ImGui::SetCursorScreenPos(layout.next.min);
  const bool open = ImGui::BeginChild(name, layout.next.size(), false,
                                      flags | ImGuiWindowFlags_AlwaysUseWindowPadding);
  if (titled) {
    ImGui::TextDisabled("%s", name);
    ImGui::Separator();
  }
  return open;
}

void end_panel() {
  ImGui::EndChild();
}

}  // namespace penmime::editor
