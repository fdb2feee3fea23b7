// The editor's tiled layout (editor/panel_layout.h): over window sizes from
// 1024x768 to 2560x1440 and sizes the user may have dragged to, the panels
// tile the area without overlapping, each keeps a usable size, and the sizes
// go through ImGui's ini file and back; an ini file's nonsense is ignored.

#include "panel_layout.h"

#include <gtest/gtest.h>
#include <imgui.h>

#include <array>
#include <string>

namespace {

using namespace penmime::editor;

bool overlap(const PanelRect& a, const PanelRect& b) {
  return std::min(a.max.x, b.max.x) > std::max(a.min.x, b.min.x) &&
         std::min(a.max.y, b.max.y) > std::max(a.min.y, b.min.y);
}

float area(const PanelRect& r) {
  return r.size().x * r.size().y;
}

TEST(PanelLayout, PanelsTileEveryWindowSizeWithUsableRoom) {
  const ImVec2 windows[] = {{1024, 768},  {1280, 720},  {1366, 768},  {1600, 900},
                            {1920, 1080}, {2560, 1440}, {1024, 1440}, {2560, 768}};
  const PanelSizes chosen[] = {{},
                               {900, 900, 700, 0.9f},  // dragged far open
                               {10, 10, 10, 0.01f},    // dragged shut
                               {600, 200, 300, 0.5f}};
  int layouts = 0;
  for (const ImVec2 window : windows)
    for (const PanelSizes& sizes : chosen) {
      const ImVec2 origin(0, 19), room(window.x, window.y - 19);
      const PanelRects r = panel_rects(sizes, origin, room);
      const std::array<PanelRect, 5> all = {r.clips, r.examples, r.viewport, r.bottom,
                                            r.parameters};
      float covered = 0;
      for (size_t a = 0; a < all.size(); ++a) {
        covered += area(all[a]);
        EXPECT_GE(all[a].min.x, origin.x);
        EXPECT_LE(all[a].max.x, origin.x + room.x);
        EXPECT_GE(all[a].min.y, origin.y);
        EXPECT_LE(all[a].max.y, origin.y + room.y);
        EXPECT_GE(all[a].size().x, 200) << window.x << "x" << window.y << " panel " << a;
        EXPECT_GE(all[a].size().y, 100) << window.x << "x" << window.y << " panel " << a;
        for (size_t b = a + 1; b < all.size(); ++b)
          EXPECT_FALSE(overlap(all[a], all[b])) << window.x << "x" << window.y;
      }
      // All but the gutters between the panels.
      EXPECT_GT(covered, 0.97f * room.x * room.y) << window.x << "x" << window.y;
      EXPECT_GE(r.viewport.size().x, 0.39f * window.x) << "the viewport keeps the middle";
      ++layouts;
    }
  EXPECT_EQ(layouts, 32);
}

TEST(PanelLayout, SizesThatFitAreKeptAsChosen) {
  const PanelSizes sizes{420, 300, 240, 0.3f};
  EXPECT_EQ(fitted(sizes, ImVec2(1920, 1060)), sizes);
  const PanelRects r = panel_rects(sizes, ImVec2(0, 20), ImVec2(1920, 1060));
  EXPECT_FLOAT_EQ(r.clips.size().x, 420);
  EXPECT_FLOAT_EQ(r.parameters.size().x, 300);
  EXPECT_FLOAT_EQ(r.bottom.max.y - r.viewport.max.y, 240);
}

class PanelLayoutIni : public ::testing::Test {
 protected:
  void SetUp() override {
    ImGui::CreateContext();
    ImGui::GetIO().IniFilename = nullptr;
    register_layout_settings(layout);
  }
  void TearDown() override { ImGui::DestroyContext(); }
  PanelLayout layout;
};

TEST_F(PanelLayoutIni, SizesGoThroughTheIniFileAndBack) {
  layout.sizes = {455, 333, 222, 0.625f};
  const std::string ini = ImGui::SaveIniSettingsToMemory();
  EXPECT_NE(ini.find("[PenmimeLayout][Panels]"), std::string::npos) << ini;
  layout.sizes = {};
  ImGui::LoadIniSettingsFromMemory(ini.c_str());
  EXPECT_EQ(layout.sizes, (PanelSizes{455, 333, 222, 0.625f}));
}

TEST_F(PanelLayoutIni, NonsenseInTheIniFileIsIgnored) {
  ImGui::LoadIniSettingsFromMemory(
      "[PenmimeLayout][Panels]\nLeft=-5\nRight=nan\nBottom=1e30\nLeftSplit=7\nWidth=3\n"
      "[PenmimeLayout][Other]\nLeft=500\n");
  EXPECT_EQ(layout.sizes, PanelSizes{});
}

}  // namespace
