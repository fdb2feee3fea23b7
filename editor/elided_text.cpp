#include "elided_text.h"

namespace penmime::editor {

std::string elided(std::string_view text, float width) {
  const char* begin = text.data();
  if (ImGui::CalcTextSize(begin, begin + text.size()).x <= width) return std::string(text);
  const float room = width - ImGui::CalcTextSize("...").x;
  // The longest prefix that leaves room for the dots (names are short: a linear search).
  size_t n = text.size();
  while (n > 0 && ImGui::CalcTextSize(begin, begin + n).x > room) --n;
  return std::string(text.substr(0, n)) + "...";
}

void text_elided(std::string_view text, float width) {
  if (width <= 0) width = ImGui::GetContentRegionAvail().x;
  const std::string shown = elided(text, width);
  ImGui::TextUnformatted(shown.c_str());
  if (shown.size() != text.size() && ImGui::IsItemHovered())
    ImGui::SetTooltip("%.*s", int(text.size()), text.data());
}

bool add_text_elided(ImDrawList* draw, ImVec2 at, ImU32 color, std::string_view text, float width) {
  const std::string shown = elided(text, width);
  draw->AddText(at, color, shown.c_str());
  return shown.size() != text.size();
}

}  // namespace penmime::editor
