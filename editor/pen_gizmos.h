#pragma once
// The pen preview's feedback over the viewport (the paper's Figures 4-5):
// the pen's tilt as a stick, the pen's velocity as an arrow under the figure,
// the figure's facing as an arrow, pressure bars (raw, low-pass = duck,
// high-pass = jump) and the current module and phase; in absolute mode, the
// floor point under the pen and the figure's goal as rings. Lines are projected
// with the viewport camera and drawn on ImGui's draw list, over the image.

#include <imgui.h>

#include "camera.h"
#include "preview_state.h"

namespace penmime::editor {

// `corner` and `size`: the viewport image on screen, in pixels.
void draw_pen_gizmos(const PreviewState& preview, const Camera& camera, ImVec2 corner, ImVec2 size);

}  // namespace penmime::editor
