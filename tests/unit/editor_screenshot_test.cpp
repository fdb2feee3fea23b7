// penmime-editor's screenshot mode under Xvfb on a real set: the PNG exists,
// has the size asked for, shows the panels and, in the viewport, the ground
// grid and the figure; the figure moves between two frame counts.

#include <gtest/gtest.h>
#include <stb/stb_image.h>
#include <sys/wait.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <set>

#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[(size_t(y) * width + x) * 3]; }
};

Image load_png(const std::string& path) {
  Image image;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &image.width, &image.height, &channels, 3);
  if (!data) return image;
  image.rgb.assign(data, data + size_t(image.width) * image.height * 3);
  stbi_image_free(data);
  return image;
}

// Distinct colours in a rectangle (a flat image has one).
size_t colours(const Image& image, int x0, int y0, int x1, int y1) {
  std::set<uint32_t> seen;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = image.at(x, y);
      seen.insert(p[0] << 16 | p[1] << 8 | p[2]);
    }
  return seen.size();
}

// Pixels of the bone colour (light, warm grey) in the viewport: the figure.
int figure_pixels(const Image& image, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = image.at(x, y);
      if (p[0] > 120 && p[0] >= p[2] && p[0] - p[2] < 60 && p[1] > 100) ++n;
    }
  return n;
}

class EditorScreenshot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    if (test::shared_data("mocap/bandai-1").empty()) return;
    dir_ = fs::temp_directory_path() / ("editor-screenshot-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    set_ = (dir_ / "bandai.pmset.sqlite").string();
    const test::CommandResult r =
        test::run_penmime("build '" PENMIME_RECIPES "/bandai_feminine.json' --data '" +
                          test::shared_data("mocap") + "' -o '" + set_ + "'");
    ASSERT_EQ(r.exit_code, 0) << r.err;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    if (set_.empty()) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA;
  }

  // Runs the editor under a private X server; returns the PNG path.
  static std::string screenshot(int frames, const std::string& name) {
    const std::string png = (dir_ / name).string();
    // Mesa and X keep allocations until exit: leak checks would report the
    // driver, not penmime, in the sanitizer build.
    const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 xvfb-run -a -s '-screen 0 1400x900x24' '" PENMIME_EDITOR_BIN "' '" +
                            set_ + "' --screenshot '" + png + "' --frames " +
                            std::to_string(frames) + " --size 1280x720 >'" + png + ".out' 2>&1";
    const int status = std::system(cmd.c_str());
    EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 0) << cmd;
    return png;
  }

  static inline fs::path dir_;
  static inline std::string set_;
};

TEST_F(EditorScreenshot, ShowsPanelsGridAndAMovingFigure) {
  const std::string first = screenshot(5, "first.png");
  const std::string later = screenshot(40, "later.png");
  ASSERT_TRUE(fs::exists(first));
  const Image a = load_png(first), b = load_png(later);
  ASSERT_EQ(a.width, 1280);
  ASSERT_EQ(a.height, 720);
  ASSERT_EQ(b.width, 1280);
  EXPECT_GT(colours(a, 0, 0, a.width, a.height), 50u) << "not a flat image";
  // The viewport sits between the side columns (380 px left, 320 px right).
  const int x0 = 400, x1 = 940, y0 = 60, y1 = 500;
  EXPECT_GT(colours(a, x0, y0, x1, y1), 10u) << "the viewport shows the grid and the figure";
  EXPECT_GT(figure_pixels(a, x0, y0, x1, y1), 300) << "the figure's bones are drawn";
  EXPECT_NE(a.rgb, b.rgb) << "the figure moves while the example plays";
  // The JSON line with the frame times.
  std::ifstream out(first + ".out");
  const std::string text((std::istreambuf_iterator<char>(out)), {});
  EXPECT_NE(text.find("\"frame_ms_median\""), std::string::npos) << text;
}

}  // namespace
}  // namespace penmime
