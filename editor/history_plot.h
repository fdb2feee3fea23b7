#pragma once
// A History drawn as one polyline, for the live plots of the pen preview and
// of the parameter space.

#include <imgui.h>

#include "pen_preview.h"

namespace penmime::editor {

// Draws `h`, oldest sample at the left, into the rectangle at `origin` of
// `size` pixels, with `lo` at its bottom edge and `hi` at its top (values
// beyond are clamped to the edges).
void add_history_line(ImDrawList* draw, const History& h, ImVec2 origin, ImVec2 size, float lo,
                      float hi, ImU32 color, float thickness);

// The value of `h` under screen column `x` of the rectangle, for a tooltip.
float history_value_at(const History& h, float origin_x, float width, float x);

}  // namespace penmime::editor
