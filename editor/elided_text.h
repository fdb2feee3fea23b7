#pragma once
// Text that fits: a name longer than its room is cut with "..." and shown
// whole in a tooltip when hovered.

#include <imgui.h>

#include <string>
#include <string_view>

namespace penmime::editor {

// `text` cut to `width` pixels with "...", or whole when it fits.
std::string elided(std::string_view text, float width);
// ImGui::TextUnformatted of `text` elided to `width` (the rest of the line when <= 0).
void text_elided(std::string_view text, float width = 0);
// Draws `text` elided to `width` at `at`; returns whether it was cut.
bool add_text_elided(ImDrawList* draw, ImVec2 at, ImU32 color, std::string_view text, float width);

}  // namespace penmime::editor
