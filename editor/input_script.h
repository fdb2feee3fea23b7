#pragma once
// A script of what a person does with the mouse and the keyboard, frame by
// frame (`penmime-editor --headless --input EVENTS.jsonl`), so that tests can
// click every control. One JSON object a line, each at a `frame`:
//   {"frame": 5, "move": [x, y]}            pointer to a window pixel
//   {"frame": 5, "move": "Viewport/Clips"}  pointer to a named widget's centre
//   {"frame": 5, "move": {"widget": "Timeline/canvas", "at": [0.25, 0.5]}}
//                                           ... or to a point inside it (fractions)
//   {"frame": 5, "down": "left"}, {"frame": 9, "up": "left"}   (left, right, middle)
//   {"frame": 5, "click": TARGET, "button": "right"}  move and press; released a frame later
//   {"frame": 5, "drag": [FROM, TO], "frames": 20, "button": "middle"}
//                                           press at FROM, move over `frames` frames, release
//   {"frame": 5, "wheel": 2}                notches, positive away from the user
//   {"frame": 5, "key": "ctrl+shift+z"}     pressed together, released a frame later
//   {"frame": 5, "key_down": "shift"}, {"frame": 9, "key_up": "shift"}
//   {"frame": 5, "text": "walk_new"}        typed characters
//   {"frame": 5, "screenshot": "out.png"}, {"frame": 5, "state": "out.json"}
//   {"frame": 5, "wait": "go"}              no further frame until the file `go` exists
//                                           (a test's change from outside comes in between)
// A widget is found where it was drawn in the frame before; the first frames
// lay the windows out, so a script's first click comes at frame 3 or later. No window or
// widget code here: the parser is tested without a display.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace penmime::editor {

// A pixel of the window, or a point of a named widget (fractions of its rectangle).
struct InputTarget {
  std::optional<std::string> widget;
  float x = 0, y = 0;  // pixels, or fractions inside the widget
};

// A drag is a press, then `drag` moves along one line, then a release: the
// line's ends are found once, at its first move, as a hand would aim.
enum class InputKind {
  move,
  drag,
  button_down,
  button_up,
  wheel,
  key_down,
  key_up,
  text,
  screenshot,
  state,
  wait
};

struct InputEvent {
  int frame = 0;
  int line = 0;  // in the script, for messages
  InputKind kind = InputKind::move;
  InputTarget at, to;  // move, drag (from `at` to `to`)
  float along = 0;     // drag: this move's point between `at` (0) and `to` (1)
  int button = 0;      // ImGuiMouseButton: 0 left, 1 right, 2 middle
  float wheel = 0;     // notches
  int key = 0;         // GLFW key code
  std::string text;    // typed text, or the file of a screenshot, state or wait
};

struct InputScript {
  std::string name;                // the file, for messages
  std::vector<InputEvent> events;  // by frame, in the order of the script within a frame
  std::string error;               // "file:line: reason" when the script is refused
  explicit operator bool() const { return error.empty(); }
  int last_frame() const { return events.empty() ? -1 : events.back().frame; }
};

// Parses a script; `name` is the file name for messages.
InputScript parse_input_script(std::string_view text, const std::string& name);
// Reads and parses the file at `path` (at most 16 MiB).
InputScript read_input_script(const std::string& path);

// The GLFW key code of a key name ("a", "f", "enter", "kp_1", "home", "shift"), or -1.
int key_code(std::string_view name);

}  // namespace penmime::editor
