#pragma once
// Plays an input script (input_script.h) into the window, frame by frame,
// through the platform backend's own callbacks for keys, characters and the
// wheel, and into ImGui's mouse state where the backend would put what it
// polls from the window (a hidden window has no pointer of its own).

#include <string>
#include <vector>

#include "input_script.h"
#include "widget_map.h"

struct GLFWwindow;

namespace penmime::editor {

class InputPlayer {
 public:
  explicit InputPlayer(InputScript script) : script_(std::move(script)) {}
  // Feeds the input events of `frame`; call after the backend's NewFrame and
  // before ImGui::NewFrame. Returns "file:line: reason" when an event aims at
  // a widget that was not drawn in the frame before, else "".
  std::string play(int frame, GLFWwindow* window, const WidgetMap& widgets);
  // The screenshots and state reports asked for at `frame`, to take once it is drawn.
  std::vector<const InputEvent*> captures(int frame) const;
  int last_frame() const { return script_.last_frame(); }
  const InputScript& script() const { return script_; }

 private:
  struct Drag {
    int line;
    ImVec2 from, to;
  };
  bool locate(const InputTarget& target, const WidgetMap& widgets, ImVec2& out) const;

  InputScript script_;
  size_t next_ = 0;
  ImVec2 pointer_{-1, -1};
  bool held_[3] = {false, false, false};
  std::vector<Drag> drags_;  // the ends of each drag, found at its first move
};

}  // namespace penmime::editor
