// penmime-editor's screenshot mode under Xvfb on a real set: the PNG exists,
// has the size asked for, shows the panels and, in the viewport, the ground
// grid and the figure; the figure moves between two frame counts. And the
// pen preview of the studio set driven by the pen traces of tests/traces:
// the figure stands, walks and jumps.

#include <gtest/gtest.h>
#include <sqlite3.h>
#include <sys/wait.h>

#include <algorithm>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <nlohmann/json.hpp>

#include "editor_screenshots.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

using test::bone_colour;
using test::colours;
using test::figure_pixels;
using test::Image;
using test::load_png;

// Pixels that are bone-coloured in one image and not in the other.
int figure_difference(const Image& a, const Image& b, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += bone_colour(a.at(x, y)) != bone_colour(b.at(x, y));
  return n;
}

// The highest image row with a bone-coloured pixel (the lit top of the head), -1 for none.
int highest_figure_row(const Image& image, int x0, int y0, int x1, int y1) {
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x)
      if (bone_colour(image.at(x, y))) return y;
  return -1;
}

// Pixels of the pen-tilt stick's yellow.
int tilt_stick_pixels(const Image& image, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = image.at(x, y);
      n += p[0] > 200 && p[1] > 170 && p[2] < 110;
    }
  return n;
}

// Pixels of the ground grid's grey lines (lighter than the viewport's
// background, neutral, darker than the bones).
int grid_pixels(const Image& image, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = image.at(x, y);
      if (p[0] >= 50 && p[0] <= 110 && std::abs(p[0] - p[1]) <= 6 && p[2] >= p[0] &&
          p[2] - p[0] <= 14)
        ++n;
    }
  return n;
}

struct EditorRun {
  int exit_code = -1;
  std::string output;  // stdout and stderr
};

// The editor under a private X server with `arguments`.
EditorRun run_editor(const std::string& arguments, const std::string& output_file) {
  // Mesa and X keep allocations until exit: leak checks would report the
  // driver, not penmime, in the sanitizer build.
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 '" PENMIME_ON_X_SERVER
                          "' 1400x900x24 '" PENMIME_EDITOR_BIN "' " +
                          arguments + " >'" + output_file + "' 2>&1";
  const int status = std::system(cmd.c_str());
  EditorRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream out(output_file);
  r.output.assign(std::istreambuf_iterator<char>(out), {});
  return r;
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
    const EditorRun r = run_editor("'" + set_ + "' --screenshot '" + png + "' --frames " +
                                       std::to_string(frames) + " --size 1280x720",
                                   png + ".out");
    EXPECT_EQ(r.exit_code, 0) << r.output;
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
  // The JSON line with the frame times: one per frame asked for, the first
  // and the largest after it among them.
  std::ifstream out(first + ".out");
  const std::string text((std::istreambuf_iterator<char>(out)), {});
  const std::string line = text.substr(text.rfind('{'));
  const nlohmann::json times = nlohmann::json::parse(line, nullptr, false);
  ASSERT_TRUE(times.is_object()) << text;
  EXPECT_EQ(times.value("frames", 0), 5) << line;
  const double median = times.value("frame_ms_median", -1.0),
               max = times.value("frame_ms_max", -1.0);
  EXPECT_GT(median, 0) << line;
  EXPECT_LE(median, max) << line;
  EXPECT_EQ(
      std::max(times.value("first_frame_ms", -1.0), times.value("frame_ms_max_after_first", -1.0)),
      max)
      << line;
}

// The pen preview of the studio set (generated by the build), driven headless by traces.
class PenPreviewScreenshot : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("editor-preview-" + std::to_string(::getpid()));
    fs::create_directories(dir_);
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_SET))
      GTEST_SKIP() << "the studio set is not built: " PENMIME_STUDIO_SET;
  }

  static Image preview(const std::string& trace, int frames) {
    const std::string png = (dir_ / (trace + ".png")).string();
    const EditorRun r =
        run_editor("'" PENMIME_STUDIO_SET "' --headless --pen '" PENMIME_TRACES "/" + trace +
                       ".pen.csv' --frames " + std::to_string(frames) + " --screenshot '" + png +
                       "' --size 1280x720",
                   png + ".out");
    EXPECT_EQ(r.exit_code, 0) << r.output;
    EXPECT_NE(r.output.find("{\"frames\":" + std::to_string(frames) + ","), std::string::npos)
        << r.output;
    return load_png(png);
  }

  static inline fs::path dir_;
};

TEST_F(PenPreviewScreenshot, TheFigureStandsWalksAndJumpsUnderThePen) {
  // Standing still; walking from 0.7 s (1.7 s in); at the top of the jump
  // that the quick press-release makes (take-off 0.93 s, top 1.18 s, `penmime run` log).
  const Image stand = preview("hover_still", 30), walk = preview("slow_stroke", 100),
              jump = preview("quick_press_release", 71);
  for (const Image* image : {&stand, &walk, &jump}) {
    ASSERT_EQ(image->width, 1280);
    ASSERT_EQ(image->height, 720);
  }
  // The viewport sits between the side columns (380 px left, 320 px right),
  // above the pen panel. The camera follows the figure, which stays in the
  // middle, clear of the overlays (pressure bars left, module text top right).
  const int x0 = 400, x1 = 940, y0 = 60, y1 = 500;
  const int fx0 = 570, fx1 = 770, fy0 = 110;
  for (const Image* image : {&stand, &walk, &jump}) {
    EXPECT_GT(figure_pixels(*image, fx0, fy0, fx1, y1), 100) << "the figure's bones are drawn";
    EXPECT_GT(tilt_stick_pixels(*image, fx0, fy0, fx1, y1), 50) << "the pen's tilt stick";
    EXPECT_GT(grid_pixels(*image, x0, y0, x1, y1), 500) << "the ground grid is drawn";
  }
  EXPECT_GT(figure_difference(stand, walk, fx0, fy0, fx1, y1), 200) << "walking changes the pose";
  EXPECT_GT(figure_difference(stand, jump, fx0, fy0, fx1, y1), 100) << "jumping changes the pose";
  // In the air the whole figure is higher (the camera follows over the ground only).
  const int standing_head = highest_figure_row(stand, fx0, fy0, fx1, y1);
  const int flying_head = highest_figure_row(jump, fx0, fy0, fx1, y1);
  ASSERT_GT(standing_head, 0);
  EXPECT_LT(flying_head, standing_head - 6) << "the jump lifts the figure";
  std::cout << "[ figure ] head row standing " << standing_head << ", in the air " << flying_head
            << "; pose difference walk " << figure_difference(stand, walk, fx0, fy0, fx1, y1)
            << " px, jump " << figure_difference(stand, jump, fx0, fy0, fx1, y1) << " px\n";
}

// The editor without an X server: what it refuses, it refuses before any
// window opens.
EditorRun run_refused(const std::string& arguments, const fs::path& dir) {
  const std::string out = (dir / "run.out").string();
  const std::string cmd =
      "cd '" + dir.string() + "' && '" PENMIME_EDITOR_BIN "' " + arguments + " >'" + out + "' 2>&1";
  const int status = std::system(cmd.c_str());
  EditorRun r;
  r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  std::ifstream in(out);
  r.output.assign(std::istreambuf_iterator<char>(in), {});
  return r;
}

std::string contents(const fs::path& file) {
  std::ifstream in(file, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

// A folder of its own holding a copy of the studio set, removed at the end.
struct RefusalFolder {
  RefusalFolder() {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir = fs::temp_directory_path() /
          ("editor-refusal-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir);
    fs::create_directories(dir);
    set = dir / "s.pmset.sqlite";
    fs::copy_file(PENMIME_STUDIO_SET, set);
  }
  ~RefusalFolder() { fs::remove_all(dir); }
  fs::path dir, set;
};

TEST(EditorOutputs, NeverReplaceAnInput) {
  if (!fs::exists(PENMIME_STUDIO_SET)) GTEST_SKIP() << "the studio set is not built";
  RefusalFolder f;
  const std::string set = "'" + f.set.string() + "'", original = contents(f.set);
  const fs::path script = f.dir / "events.jsonl";
  const auto refused = [&](const std::string& arguments, const std::string& why) {
    const EditorRun r = run_refused(arguments, f.dir);
    EXPECT_EQ(r.exit_code, 2) << arguments << "\n" << r.output;
    EXPECT_NE(r.output.find(why), std::string::npos) << arguments << "\n" << r.output;
    EXPECT_EQ(std::count(r.output.begin(), r.output.end(), '\n'), 1) << r.output;
    EXPECT_EQ(contents(f.set), original) << arguments;
    EXPECT_FALSE(fs::exists(f.set.string() + "-wal")) << arguments;
  };
  refused(set + " --frames 2 --screenshot " + set, "also an input");
  refused(set + " --frames 2 --screenshot '" + f.set.string() + "-wal'", "-wal file of the input");
  std::ofstream(script) << R"({"frame": 1, "screenshot": "s.pmset.sqlite"})"
                        << "\n";
  refused(set + " --headless --input '" + script.string() + "'", "is also an input");
  refused(set + " --headless --input events.jsonl --screenshot events.jsonl", "also an input");
  // A script writes only inside its own folder.
  for (const char* name : {"/tmp/editor-refusal-evil.png", "../evil.png", "a/../../evil.png"}) {
    std::ofstream(script) << R"({"frame": 1, "screenshot": ")" << name << "\"}\n";
    refused(set + " --headless --input '" + script.string() + "'", "events.jsonl:1: screenshot:");
  }
  EXPECT_FALSE(fs::exists("/tmp/editor-refusal-evil.png"));
  EXPECT_FALSE(fs::exists(f.dir.parent_path() / "evil.png"));
}

TEST(EditorRefusals, ADamagedSetExitsTwoNamingTheUsersFile) {
  if (!fs::exists(PENMIME_STUDIO_SET)) GTEST_SKIP() << "the studio set is not built";
  RefusalFolder f;
  sqlite3* db = nullptr;
  ASSERT_EQ(sqlite3_open(f.set.c_str(), &db), SQLITE_OK);
  ASSERT_EQ(sqlite3_exec(db, "CREATE VIEW t AS SELECT 1", nullptr, nullptr, nullptr), SQLITE_OK);
  sqlite3_close(db);
  // Refused before a window opens: run without a display.
  const EditorRun r = run_refused("'" + f.set.string() + "' --headless --frames 3", f.dir);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("penmime-editor: " + f.set.string() + ": the set is damaged: "),
            std::string::npos)
      << r.output;
  EXPECT_EQ(r.output.find("/penmime-editor-"), std::string::npos) << "the working copy named";
}

TEST(EditorRefusals, ErrorLinesEscapeControlCharacters) {
  if (!fs::exists(PENMIME_STUDIO_SET)) GTEST_SKIP() << "the studio set is not built";
  RefusalFolder f;
  const fs::path script = f.dir / "events.jsonl";
  std::ofstream(script) << R"({"frame": 3, "click": "Nope/\u001b[31m"})"
                        << "\n";
  const EditorRun r =
      run_editor("'" + f.set.string() + "' --headless --input '" + script.string() + "'",
                 (f.dir / "run.out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("'Nope/\\x1b[31m'"), std::string::npos) << r.output;
  EXPECT_EQ(r.output.find('\x1b'), std::string::npos) << "a raw ESC";
}

TEST(EditorRefusals, AWindowTooLargeIsRefusedInOneLine) {
  if (!fs::exists(PENMIME_STUDIO_SET)) GTEST_SKIP() << "the studio set is not built";
  RefusalFolder f;
  for (const char* size : {"100000x100000", "16385x720", "1280x16385", "63x720"}) {
    const EditorRun r = run_refused(
        "'" + f.set.string() + "' --headless --frames 1 --size " + std::string(size), f.dir);
    EXPECT_EQ(r.exit_code, 2) << size << "\n" << r.output;
    EXPECT_EQ(r.output, "penmime-editor: --size " + std::string(size) +
                            ": expected WIDTHxHEIGHT, from 64x64 to 16384x16384\n");
  }
}

TEST(PenPreviewInput, ABadTraceIsRefusedWithItsLine) {
  const fs::path trace =
      fs::temp_directory_path() / ("bad-" + std::to_string(::getpid()) + ".pen.csv");
  std::ofstream(trace) << "# penmime pen trace 1\nt,x,y,pressure,tilt_x,tilt_y,buttons,in_range\n"
                          "0.000,10,10,0,0,0,0,1\n0.005,10,10,1.5,0,0,0,1\n";
  const std::string out = trace.string() + ".out";
  // Refused before any window opens: no X server needed.
  const std::string cmd = "'" PENMIME_EDITOR_BIN "' '" PENMIME_STUDIO_SET "' --headless --pen '" +
                          trace.string() + "' --frames 5 >'" + out + "' 2>&1";
  const int status = std::system(cmd.c_str());
  std::ifstream in(out);
  const std::string text((std::istreambuf_iterator<char>(in)), {});
  EXPECT_TRUE(WIFEXITED(status) && WEXITSTATUS(status) == 2) << text;
  EXPECT_NE(text.find(trace.string() + ":4:"), std::string::npos) << text;
  fs::remove(trace);
  fs::remove(out);
}

}  // namespace
}  // namespace penmime
