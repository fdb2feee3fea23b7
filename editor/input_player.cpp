#include "input_player.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>
#include <backends/imgui_impl_glfw.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <thread>

namespace penmime::editor {
namespace {

// UTF-8 to code points; a malformed byte stands for itself.
std::vector<unsigned> code_points(const std::string& text) {
  std::vector<unsigned> out;
  for (size_t i = 0; i < text.size();) {
    const unsigned char c = text[i];
    const int extra = c >= 0xF0 ? 3 : c >= 0xE0 ? 2 : c >= 0xC0 ? 1 : 0;
    unsigned point = extra ? c & (0x3F >> extra) : c;
    size_t k = 1;
    for (; k <= size_t(extra) && i + k < text.size() && (text[i + k] & 0xC0) == 0x80; ++k)
      point = point << 6 | (text[i + k] & 0x3F);
    out.push_back(k == size_t(extra) + 1 ? point : c);
    i += k == size_t(extra) + 1 ? k : 1;
  }
  return out;
}

constexpr int kWaitSeconds = 60;

// Whether the file at `path` came to exist within kWaitSeconds.
bool wait_for(const std::string& path) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(kWaitSeconds);
  while (!std::filesystem::exists(path)) {
    if (std::chrono::steady_clock::now() > until) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return true;
}

}  // namespace

bool InputPlayer::locate(const InputTarget& target, const WidgetMap& widgets, ImVec2& out) const {
  if (!target.widget) {
    out = ImVec2(target.x, target.y);
    return true;
  }
  const auto found = widgets.previous.find(*target.widget);
  if (found == widgets.previous.end()) return false;
  const ImVec4& r = found->second;
  out = ImVec2(r.x + (r.z - r.x) * target.x, r.y + (r.w - r.y) * target.y);
  return true;
}

std::string InputPlayer::play(int frame, GLFWwindow* window, const WidgetMap& widgets) {
  for (; next_ < script_.events.size() && script_.events[next_].frame <= frame; ++next_) {
    const InputEvent& e = script_.events[next_];
    const auto missing = [&](const InputTarget& t) {
      return script_.name + ":" + std::to_string(e.line) + ": no widget '" + *t.widget +
             "' on screen at frame " + std::to_string(frame);
    };
    switch (e.kind) {
      case InputKind::move:
        if (!locate(e.at, widgets, pointer_)) return missing(e.at);
        break;
      case InputKind::drag: {
        auto drag = std::find_if(drags_.begin(), drags_.end(),
                                 [&](const Drag& d) { return d.line == e.line; });
        if (drag == drags_.end()) {
          Drag d{e.line, {}, {}};
          if (!locate(e.at, widgets, d.from)) return missing(e.at);
          if (!locate(e.to, widgets, d.to)) return missing(e.to);
          drag = drags_.insert(drags_.end(), d);
        }
        pointer_ = ImVec2(drag->from.x + (drag->to.x - drag->from.x) * e.along,
                          drag->from.y + (drag->to.y - drag->from.y) * e.along);
        break;
      }
      case InputKind::button_down:
      case InputKind::button_up:
        held_[e.button] = e.kind == InputKind::button_down;
        break;
      case InputKind::wheel:
        ImGui_ImplGlfw_ScrollCallback(window, 0, e.wheel);
        break;
      case InputKind::key_down:
      case InputKind::key_up:
        ImGui_ImplGlfw_KeyCallback(window, e.key, 0,
                                   e.kind == InputKind::key_down ? GLFW_PRESS : GLFW_RELEASE, 0);
        break;
      case InputKind::text:
        for (unsigned c : code_points(e.text)) ImGui_ImplGlfw_CharCallback(window, c);
        break;
      case InputKind::screenshot:
      case InputKind::state:
        break;  // taken once the frame is drawn
      case InputKind::wait:
        if (!wait_for(e.text))
          return script_.name + ":" + std::to_string(e.line) + ": waited " +
                 std::to_string(kWaitSeconds) + " s for " + e.text + " at frame " +
                 std::to_string(frame);
        break;
    }
  }
  // What the backend polled from the window, replaced by the script's pointer.
  ImGuiIO& io = ImGui::GetIO();
  io.MousePos = pointer_.x < 0 ? ImVec2(-FLT_MAX, -FLT_MAX) : pointer_;
  for (int b = 0; b < 3; ++b) io.MouseDown[b] = held_[b];
  return "";
}

std::vector<const InputEvent*> InputPlayer::captures(int frame) const {
  std::vector<const InputEvent*> out;
  auto e = std::lower_bound(script_.events.begin(), script_.events.end(), frame,
                            [](const InputEvent& a, int f) { return a.frame < f; });
  for (; e != script_.events.end() && e->frame == frame; ++e)
    if (e->kind == InputKind::screenshot || e->kind == InputKind::state) out.push_back(&*e);
  return out;
}

}  // namespace penmime::editor
