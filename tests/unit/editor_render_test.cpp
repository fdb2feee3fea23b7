// penmime-editor's viewport on a skinned glTF set (the robot recipe, built from
// the shared data): the skinned mesh is drawn, and covers clearly more of the
// viewport than the skeleton of the same frame drawn without it.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <unistd.h>

#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>

#include "editor_screenshots.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

class EditorRender : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (test::shared_data("gltf/RobotExpressive.glb").empty()) return;
    dir_ = fs::temp_directory_path() / ("editor-render-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    robot_ = (dir_ / "robot.pmset.sqlite").string();
    const test::CommandResult r =
        test::run_penmime("build '" PENMIME_MOTIONSETS "/robot/robot_expressive.json' --data '" +
                          test::shared_data("") + "' -o '" + robot_ + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
    // The same set without its mesh: the viewport falls back to the skeleton.
    skeleton_ = (dir_ / "robot-skeleton.pmset.sqlite").string();
    fs::copy_file(robot_, skeleton_);
    sqlite3* db = nullptr;
    ASSERT_EQ(sqlite3_open(skeleton_.c_str(), &db), SQLITE_OK);
    ASSERT_EQ(sqlite3_exec(db, "DELETE FROM mesh", nullptr, nullptr, nullptr), SQLITE_OK);
    sqlite3_close(db);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    if (robot_.empty())
      GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA
                      "/gltf/RobotExpressive.glb";
  }

  static inline fs::path dir_;
  static inline std::string robot_, skeleton_;
};

TEST_F(EditorRender, SkinnedMeshCoversMoreThanItsSkeleton) {
  const std::string mesh_png = (dir_ / "mesh.png").string();
  const std::string skeleton_png = (dir_ / "skeleton.png").string();
  ASSERT_EQ(test::editor_screenshot(robot_, mesh_png, 20), 0);
  ASSERT_EQ(test::editor_screenshot(skeleton_, skeleton_png, 20), 0);
  const test::Image mesh = test::load_png(mesh_png), skeleton = test::load_png(skeleton_png);
  ASSERT_EQ(mesh.width, 1280);
  ASSERT_EQ(skeleton.width, 1280);
  // The viewport sits between the side columns (380 px left, 320 px right).
  const int x0 = 400, x1 = 940, y0 = 80, y1 = 520;
  const int with_mesh = test::figure_pixels(mesh, x0, y0, x1, y1);
  const int bones = test::figure_pixels(skeleton, x0, y0, x1, y1);
  EXPECT_GT(bones, 300) << "the skeleton is drawn without the mesh";
  EXPECT_GT(with_mesh, 3 * bones) << "the mesh covers the figure, not only its bones";
  // The frame report names what the viewport drew: the robot's 3,237 triangles at least.
  std::ifstream out(mesh_png + ".out");
  const std::string text((std::istreambuf_iterator<char>(out)), {});
  const size_t at = text.find("\"viewport_triangles\":");
  ASSERT_NE(at, std::string::npos) << text;
  EXPECT_GE(std::stol(text.substr(at + 21)), 3237) << text;
}

// Pixels of the floor in the figure's shadow: the background (renderer.cpp's
// kBackground, 41 43 48) darkened to 70 %, within 4 levels.
int shadow_pixels(const test::Image& image, int x0, int y0, int x1, int y1) {
  const int shaded[3] = {29, 30, 34};
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* c = image.at(x, y);
      n += std::abs(c[0] - shaded[0]) <= 4 && std::abs(c[1] - shaded[1]) <= 4 &&
           std::abs(c[2] - shaded[2]) <= 4;
    }
  return n;
}

TEST_F(EditorRender, TheFigureCastsAShadowOnTheFloor) {
  for (const std::string& set : {robot_, skeleton_}) {
    const std::string png = (dir_ / (fs::path(set).stem().string() + "-shadow.png")).string();
    ASSERT_EQ(test::editor_screenshot(set, png, 20), 0);
    const test::Image image = test::load_png(png);
    ASSERT_EQ(image.width, 1280);
    // Right of the pressure bars, the viewport's middle.
    const int pixels = shadow_pixels(image, 560, 80, 940, 520);
    std::printf("%s: %d shadow pixels\n", fs::path(set).stem().c_str(), pixels);
    EXPECT_GT(pixels, 300) << set;
  }
}

}  // namespace
}  // namespace penmime
