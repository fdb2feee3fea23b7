// The editor's panels leave out their own background only where nothing
// could show through: a panel that tiles the window is drawn without one (the
// frame's clear has that colour), and panels that overlap keep theirs.

#include "panel_layout.h"

#include <gtest/gtest.h>
#include <imgui.h>

#include <array>

namespace {

using namespace penmime::editor;

struct Panel {
  const char* name;
  ImVec2 position, size;
};

// One ImGui frame of the panels, begun by begin_panel (or, with `layout`
// null, by ImGui::Begin: with backgrounds); per panel, the vertices its
// window holds right after (its decorations: background, title bar, border).
std::array<int, 2> draw_frame(PanelLayout* layout, const std::array<Panel, 2>& panels) {
  ImGui::NewFrame();
  if (layout) start_panel_layout(*layout);
  std::array<int, 2> vertices{};
  for (size_t k = 0; k < panels.size(); ++k) {
    ImGui::SetNextWindowPos(panels[k].position, ImGuiCond_Always);
    ImGui::SetNextWindowSize(panels[k].size, ImGuiCond_Always);
    if (layout)
      begin_panel(*layout, panels[k].name);
    else
      ImGui::Begin(panels[k].name);
    vertices[k] = ImGui::GetWindowDrawList()->VtxBuffer.Size;
    ImGui::End();
  }
  ImGui::Render();
  return vertices;
}

class PanelLayoutTest : public ::testing::Test {
 protected:
  void SetUp() override {
    ImGui::CreateContext();
    ImGuiIO& io = ImGui::GetIO();
    io.IniFilename = nullptr;
    io.DisplaySize = ImVec2(800, 600);
    unsigned char* pixels = nullptr;
    int width = 0, height = 0;
    io.Fonts->GetTexDataAsRGBA32(&pixels, &width, &height);
  }
  void TearDown() override { ImGui::DestroyContext(); }
  PanelLayout layout;
};

const std::array<Panel, 2> kTiled = {Panel{"left", {0, 0}, {400, 600}},
                                     Panel{"right", {400, 0}, {400, 600}}};

TEST_F(PanelLayoutTest, TiledPanelsLeaveTheirBackgroundToTheClear) {
  const std::array<int, 2> with_background = draw_frame(nullptr, kTiled);
  EXPECT_EQ(draw_frame(&layout, kTiled), with_background);  // not seen yet
  const std::array<int, 2> tiled = draw_frame(&layout, kTiled);
  for (int k = 0; k < 2; ++k) EXPECT_LT(tiled[k], with_background[k]) << kTiled[k].name;
}

TEST_F(PanelLayoutTest, OverlappingPanelsBothKeepTheirBackground) {
  const std::array<Panel, 2> overlapping = {Panel{"left", {0, 0}, {400, 600}},
                                            Panel{"right", {300, 100}, {400, 400}}};
  const std::array<int, 2> with_background = draw_frame(nullptr, overlapping);
  draw_frame(&layout, overlapping);
  EXPECT_EQ(draw_frame(&layout, overlapping), with_background);
}

TEST_F(PanelLayoutTest, APanelMovedOntoAnotherGetsItsBackgroundBack) {
  std::array<Panel, 2> moved = kTiled;
  moved[1].position = ImVec2(200, 0);
  const std::array<int, 2> with_background = draw_frame(nullptr, moved);
  draw_frame(&layout, kTiled);
  draw_frame(&layout, kTiled);
  draw_frame(&layout, moved);  // the overlap is seen at the end of this frame
  EXPECT_EQ(draw_frame(&layout, moved), with_background);
}

}  // namespace
