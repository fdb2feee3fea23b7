// The editor's input scripts (editor/input_script.h): each action becomes the
// presses, moves and releases a hand would make, frame by frame; a line the
// parser cannot take is refused with its file and line, and nothing of the
// script is kept.

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <gtest/gtest.h>

#include <string>

#include "input_script.h"

namespace penmime::editor {
namespace {

InputScript parse(const std::string& text) {
  return parse_input_script(text, "events.jsonl");
}

TEST(InputScript, AClickPressesWhereItAimsAndReleasesAFrameLater) {
  const InputScript s = parse(R"({"frame": 4, "click": "Viewport/Clips", "button": "right"})");
  ASSERT_TRUE(s) << s.error;
  ASSERT_EQ(s.events.size(), 3u);
  EXPECT_EQ(s.events[0].kind, InputKind::move);
  EXPECT_EQ(s.events[0].at.widget.value_or(""), "Viewport/Clips");
  EXPECT_FLOAT_EQ(s.events[0].at.x, 0.5f);  // the widget's centre
  EXPECT_EQ(s.events[1].kind, InputKind::button_down);
  EXPECT_EQ(s.events[1].button, 1);
  EXPECT_EQ(s.events[1].frame, 4);
  EXPECT_EQ(s.events[2].kind, InputKind::button_up);
  EXPECT_EQ(s.events[2].frame, 5);
  EXPECT_EQ(s.last_frame(), 5);
}

TEST(InputScript, ADragMovesAlongItsLineOverItsFrames) {
  const InputScript s = parse(
      R"({"frame": 10, "drag": [[100, 200], {"widget": "Timeline/canvas", "at": [0.25, 0.5]}],)"
      R"( "frames": 4, "button": "middle"})");
  ASSERT_TRUE(s) << s.error;
  // Press and the first move at 10, moves at 11..14, release at 15.
  std::vector<float> along;
  for (const InputEvent& e : s.events) {
    if (e.kind == InputKind::drag) along.push_back(e.along);
    if (e.kind == InputKind::button_down) EXPECT_EQ(e.frame, 10);
    if (e.kind == InputKind::button_up) EXPECT_EQ(e.frame, 15);
    EXPECT_EQ(e.button, 2);
  }
  EXPECT_EQ(along, (std::vector<float>{0, 0.25f, 0.5f, 0.75f, 1}));
  EXPECT_FLOAT_EQ(s.events.front().at.x, 100);
  EXPECT_FLOAT_EQ(s.events.front().to.x, 0.25f);
  EXPECT_EQ(s.events.front().to.widget.value_or(""), "Timeline/canvas");
}

TEST(InputScript, KeysAreHeldTogetherAndEventsComeInFrameOrder) {
  const InputScript s = parse(
      "{\"frame\": 9, \"text\": \"walk\"}\n"
      "\n"
      "{\"frame\": 3, \"key\": \"ctrl+shift+z\"}\n"
      "{\"frame\": 5, \"key_down\": \"kp_7\"}\n"
      "{\"frame\": 6, \"wheel\": -2.5}\n"
      "{\"frame\": 7, \"state\": \"out.json\"}\n");
  ASSERT_TRUE(s) << s.error;
  std::vector<int> frames;
  for (const InputEvent& e : s.events) frames.push_back(e.frame);
  EXPECT_TRUE(std::is_sorted(frames.begin(), frames.end()));
  ASSERT_GE(s.events.size(), 6u);
  EXPECT_EQ(s.events[0].kind, InputKind::key_down);
  EXPECT_EQ(s.events[0].key, GLFW_KEY_LEFT_CONTROL);
  EXPECT_EQ(s.events[1].key, GLFW_KEY_LEFT_SHIFT);
  EXPECT_EQ(s.events[2].key, GLFW_KEY_Z);
  EXPECT_EQ(s.events[3].kind, InputKind::key_up);
  EXPECT_EQ(s.events[3].frame, 4);
  const InputEvent& keypad = s.events[6];
  EXPECT_EQ(keypad.kind, InputKind::key_down);
  EXPECT_EQ(keypad.key, GLFW_KEY_KP_7);
  EXPECT_FLOAT_EQ(s.events[7].wheel, -2.5f);
  EXPECT_EQ(s.events[8].kind, InputKind::state);
  EXPECT_EQ(s.events[8].text, "out.json");
  EXPECT_EQ(s.events[9].kind, InputKind::text);
  EXPECT_EQ(s.events[9].line, 1);
}

// A wait holds the script at its frame until a file exists: a test changes
// the set from outside at a known moment, and lets the editor go on.
TEST(InputScript, AWaitNamesAFileInTheScriptsFolder) {
  const InputScript s = parse(R"({"frame": 7, "wait": "edited"})");
  ASSERT_TRUE(s) << s.error;
  ASSERT_EQ(s.events.size(), 1u);
  EXPECT_EQ(s.events[0].kind, InputKind::wait);
  EXPECT_EQ(s.events[0].frame, 7);
  EXPECT_EQ(s.events[0].text, "edited");
}

TEST(InputScript, ABadLineIsRefusedWithItsFileAndLine) {
  const std::pair<std::string, std::string> cases[] = {
      {"not json", "not a JSON object"},
      {"[1, 2]", "expected a JSON object"},
      {R"({"click": [1, 2]})", "no \"frame\""},
      {R"({"frame": -1, "click": [1, 2]})", "frame"},
      {R"({"frame": 1.5, "click": [1, 2]})", "whole number"},
      {R"({"frame": 1e300, "click": [1, 2]})", "out of range"},
      {R"({"frame": 1})", "no action"},
      {R"({"frame": 1, "click": [1, 2], "move": [3, 4]})", "one action a line"},
      {R"({"frame": 1, "tap": [1, 2]})", "unknown field 'tap'"},
      {R"({"frame": 1, "click": [1]})", "expected [x, y]"},
      {R"({"frame": 1, "click": [1, "a"]})", "expected a number"},
      {R"({"frame": 1, "click": ""})", "a widget needs a name"},
      {R"({"frame": 1, "click": {"at": [0, 0]}})", "\"widget\""},
      {R"({"frame": 1, "click": [1, 2], "button": "fourth"})", "'fourth'"},
      {R"({"frame": 1, "drag": [[1, 2]]})", "[FROM, TO]"},
      {R"({"frame": 1, "drag": [[1, 2], [3, 4]], "frames": 0})", "at least 1"},
      {R"({"frame": 1, "key": "ctrl+hyper"})", "'hyper' is no key name"},
      {R"({"frame": 1, "key": "+"})", "empty key name"},
      {R"({"frame": 1, "key": ""})", "no key named"},
      {R"({"frame": 1, "screenshot": ""})", "expected a file name"},
      {R"({"frame": 1, "screenshot": "/tmp/a.png"})", "is absolute"},
      {R"({"frame": 1, "state": "../a.json"})", "leaves the script's folder"},
      {R"({"frame": 1, "screenshot": "b/../../a.png"})", "leaves the script's folder"},
      {R"({"frame": 1, "wait": "/tmp/go"})", "is absolute"},
      {R"({"frame": 1, "wait": 3})", "expected a file name"},
      {R"({"frame": 1000000, "click": [1, 2]})", "past frame"},
  };
  for (const auto& [line, reason] : cases) {
    // The bad line is the third: the ones before it are fine and not kept.
    const InputScript s =
        parse("{\"frame\": 1, \"move\": [5, 5]}\n\n" + line + "\n{\"frame\": 2, \"up\": \"left\"}");
    EXPECT_FALSE(s) << line;
    EXPECT_TRUE(s.events.empty()) << line;
    EXPECT_EQ(s.error.rfind("events.jsonl:3: ", 0), 0u) << line << " -> " << s.error;
    EXPECT_NE(s.error.find(reason), std::string::npos) << line << " -> " << s.error;
  }
}

TEST(InputScript, EveryCutOfAScriptParsesOrIsRefusedWithALine) {
  const std::string script =
      "{\"frame\": 2, \"drag\": [\"Viewport/view\", {\"widget\": \"Viewport/view\", \"at\": [0.7, "
      "0.4]}], \"frames\": 30, \"button\": \"left\"}\n"
      "{\"frame\": 40, \"key\": \"ctrl+s\"}\n{\"frame\": 41, \"screenshot\": \"a.png\"}\n";
  int refused = 0;
  for (size_t cut = 0; cut <= script.size(); ++cut) {
    const InputScript s = parse(script.substr(0, cut));
    if (!s) {
      ++refused;
      EXPECT_EQ(s.error.rfind("events.jsonl:", 0), 0u) << s.error;
    }
  }
  EXPECT_GT(refused, int(script.size()) / 2);
}

TEST(InputScript, AMissingFileIsRefused) {
  const InputScript s = read_input_script("/nonexistent/events.jsonl");
  EXPECT_FALSE(s);
  EXPECT_EQ(s.error, "/nonexistent/events.jsonl: cannot read the file");
}

}  // namespace
}  // namespace penmime::editor
