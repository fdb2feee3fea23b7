#pragma once
// The click-through tests' fixture: a copy of the studio set, a script of
// input events (--input) written frame by frame, and penmime-editor run on
// it under Xvfb; the state reports the script asks for are read back.

#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <array>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace penmime {

struct EditorRun {
  int exit_code = -1;
  std::string output;                        // stdout and stderr
  std::map<std::string, nlohmann::json> at;  // state reports by the name the script gave them
};

class EditorClicks : public ::testing::Test {
 protected:
  using json = nlohmann::json;

  void SetUp() override {
    namespace fs = std::filesystem;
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
    if (!HasFailure()) std::filesystem::remove_all(dir_);
  }

  // Events of the script; `state` events name a report, read back into EditorRun::at.
  void at(int frame, json event) {
    event["frame"] = frame;
    if (event.contains("state")) {
      const std::string name = event["state"];
      event["state"] = name + ".json";  // beside the script
    }
    script_ += event.dump() + "\n";
  }
  void click(int frame, const json& target, const char* button = "left") {
    at(frame, {{"click", target}, {"button", button}});
  }
  void state(int frame, const std::string& name) { at(frame, {{"state", name}}); }
  // A drag inside one widget, between fractions of its rectangle.
  void drag(int frame, const std::string& widget, std::array<double, 2> from,
            std::array<double, 2> to, int frames, const char* button = "left") {
    at(frame, {{"drag",
                {{{"widget", widget}, {"at", {from[0], from[1]}}},
                 {{"widget", widget}, {"at", {to[0], to[1]}}}}},
               {"frames", frames},
               {"button", button}});
  }
  // Click a text field, select all it holds, type `text` and press Enter.
  void type_into(int frame, const std::string& widget, const std::string& text) {
    click(frame, widget);
    at(frame + 2, {{"key", "ctrl+a"}});
    at(frame + 4, {{"text", text}});
    at(frame + 5, {{"key", "enter"}});
  }

  // Runs the editor on the set (none when `set` is empty) in the test's
  // folder, the working directory its file browsers start in.
  EditorRun play(const std::string& size = "1280x720") { return play_on(set_, size); }
  EditorRun play_on(const std::string& set, const std::string& size = "1280x720") {
    const std::string script = (dir_ / "events.jsonl").string(), out = script + ".out";
    std::ofstream(script) << script_;
    // Mesa and X keep allocations until exit: leak checks would report the
    // driver, not penmime, in the sanitizer build.
    const std::string cmd = "cd '" + dir_.string() +
                            "' && ASAN_OPTIONS=detect_leaks=0 '" PENMIME_ON_X_SERVER
                            "' 2600x1500x24 '" PENMIME_EDITOR_BIN "' " +
                            (set.empty() ? "" : "'" + set + "'") + " --headless --size " + size +
                            " --input '" + script + "' >'" + out + "' 2>&1";
    const int status = std::system(cmd.c_str());
    EditorRun r;
    r.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    std::ifstream in(out);
    r.output.assign(std::istreambuf_iterator<char>(in), {});
    for (const std::filesystem::directory_entry& f : std::filesystem::directory_iterator(dir_))
      if (f.path().extension() == ".json") {
        std::ifstream report(f.path());
        r.at[f.path().stem().string()] = json::parse(report, nullptr, false);
        std::filesystem::remove(f.path());  // a later run's reports are its own
      }
    return r;
  }

  std::filesystem::path dir_;
  std::string set_, script_;
};

// The rectangle of a named widget in a report: x0, y0, x1, y1.
inline std::array<float, 4> widget(const nlohmann::json& report, const std::string& name) {
  const nlohmann::json& r = report.at("widgets").at(name);
  return {r[0].get<float>(), r[1].get<float>(), r[2].get<float>(), r[3].get<float>()};
}

// A table row, aimed left of the column borders (the row's centre may be one,
// which a press would drag).
inline nlohmann::json row(const std::string& name) {
  return {{"widget", name}, {"at", {0.15, 0.5}}};
}

// The example `name` in a report's document, or null.
inline nlohmann::json example_in(const nlohmann::json& report, const std::string& name) {
  for (const nlohmann::json& e : report.at("document").at("examples"))
    if (e["name"] == name) return e;
  return nullptr;
}

// The keyframes of the selected example in a report, as frames.
inline std::vector<double> keyframe_frames(const nlohmann::json& report) {
  std::vector<double> out;
  for (const nlohmann::json& k : report.at("document").at("keyframes")) out.push_back(k["frame"]);
  return out;
}

// A point of the timeline's canvas at `frame` of a clip of `frames` frames.
inline nlohmann::json timeline_at(double frame, int frames, double y = 0.4) {
  return {{"widget", "Timeline/canvas"}, {"at", {frame / (frames - 1), y}}};
}

}  // namespace penmime
