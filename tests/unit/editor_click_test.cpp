// penmime-editor operated as a person would: input scripts (--input) click,
// drag, scroll and type into the real window under Xvfb, and the state
// reports they ask for say what each control did to the view and the set;
// the saved set and the exported package are read back from disk.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>

#include "penmime/package.h"
#include "penmime/pipeline/motion_set_db.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct EditorRun {
  int exit_code = -1;
  std::string output;              // stdout and stderr
  std::map<std::string, json> at;  // state reports by the name the script gave them
};

class EditorClicks : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_SET))
      GTEST_SKIP() << "the studio set is not built: " PENMIME_STUDIO_SET;
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("editor-clicks-" + std::to_string(::getpid()) + "-" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
    set_ = (dir_ / "studio.pmset.sqlite").string();
    fs::copy_file(PENMIME_STUDIO_SET, set_);
  }
  void TearDown() override {
    if (!HasFailure()) fs::remove_all(dir_);
  }

  // Events of the script; `state` events name a report, read back into EditorRun::at.
  void at(int frame, json event) {
    event["frame"] = frame;
    if (event.contains("state")) {
      const std::string name = event["state"];
      event["state"] = (dir_ / (name + ".json")).string();
    }
    script_ += event.dump() + "\n";
  }
  void click(int frame, const json& target, const char* button = "left") {
    at(frame, {{"click", target}, {"button", button}});
  }
  void state(int frame, const std::string& name) { at(frame, {{"state", name}}); }
  // Click a text field, select all it holds, type `text` and press Enter.
  void type_into(int frame, const std::string& widget, const std::string& text) {
    click(frame, widget);
    at(frame + 2, {{"key", "ctrl+a"}});
    at(frame + 4, {{"text", text}});
    at(frame + 5, {{"key", "enter"}});
  }

  EditorRun play(const std::string& size = "1280x720") {
    const std::string script = (dir_ / "events.jsonl").string(), out = script + ".out";
    std::ofstream(script) << script_;
    // Mesa and X keep allocations until exit: leak checks would report the
    // driver, not penmime, in the sanitizer build.
    const std::string cmd =
        "ASAN_OPTIONS=detect_leaks=0 xvfb-run -a -s '-screen 0 2600x1500x24' '" PENMIME_EDITOR_BIN
        "' '" +
        set_ + "' --headless --size " + size + " --input '" + script + "' >'" + out + "' 2>&1";
    const int status = std::system(cmd.c_str());
    EditorRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(out);
    r.output.assign(std::istreambuf_iterator<char>(in), {});
    for (const fs::directory_entry& f : fs::directory_iterator(dir_))
      if (f.path().extension() == ".json") {
        std::ifstream report(f.path());
        r.at[f.path().stem().string()] = json::parse(report, nullptr, false);
      }
    return r;
  }

  fs::path dir_;
  std::string set_, script_;
};

// The rectangle of a named widget in a report: x0, y0, x1, y1.
std::array<float, 4> widget(const json& report, const std::string& name) {
  const json& r = report.at("widgets").at(name);
  return {r[0].get<float>(), r[1].get<float>(), r[2].get<float>(), r[3].get<float>()};
}

TEST_F(EditorClicks, TheViewportToolbarSwitchesModeSourceAndFollow) {
  state(3, "start");
  click(5, "Viewport/Clips");
  state(8, "clips");
  click(10, "Viewport/Pen preview");
  state(13, "pen");
  click(15, "Viewport/source");
  click(20, "Viewport/source/Gamepad");
  state(24, "gamepad");
  click(26, "Viewport/source");
  click(30, "Viewport/source/Mouse");
  click(34, "Viewport/follow");
  state(37, "unfollowed");
  const EditorRun r = play();
  ASSERT_EQ(r.exit_code, 0) << r.output;
  ASSERT_EQ(r.at.size(), 5u) << r.output;
  EXPECT_EQ(r.at.at("start")["mode"], "pen preview");
  EXPECT_TRUE(r.at.at("start")["follow"].get<bool>());
  EXPECT_EQ(r.at.at("clips")["mode"], "clips") << "the Clips radio button takes the click";
  EXPECT_EQ(r.at.at("pen")["mode"], "pen preview");
  EXPECT_EQ(r.at.at("gamepad")["pen_source"], "gamepad") << "the pen-source combo";
  EXPECT_EQ(r.at.at("unfollowed")["pen_source"], "mouse");
  EXPECT_FALSE(r.at.at("unfollowed")["follow"].get<bool>()) << "the follow checkbox";
}

}  // namespace
}  // namespace penmime
