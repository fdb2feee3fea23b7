#include "input_script.h"

#define GLFW_INCLUDE_NONE
#include <GLFW/glfw3.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <sstream>
#include <stdexcept>

namespace penmime::editor {
namespace {

using nlohmann::json;

constexpr int kMaxFrame = 1'000'000;             // 4.6 hours at 60 fps
constexpr size_t kMaxEvents = 1'000'000;         // after clicks and drags are spread out
constexpr std::streamsize kMaxBytes = 16 << 20;  // a script is typed or generated, not recorded
constexpr float kMaxCoordinate = 100'000;        // pixels

// A refusal of one line, turned into "file:line: reason" by the parser.
struct LineError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

float finite_number(const json& v, const char* what, float limit) {
  if (!v.is_number()) throw LineError(std::string(what) + ": expected a number");
  const double d = v.get<double>();
  if (!std::isfinite(d) || std::abs(d) > limit)
    throw LineError(std::string(what) + ": out of range");
  return float(d);
}

std::pair<float, float> number_pair(const json& v, const char* what, float limit) {
  if (!v.is_array() || v.size() != 2) throw LineError(std::string(what) + ": expected [x, y]");
  return {finite_number(v[0], what, limit), finite_number(v[1], what, limit)};
}

InputTarget target(const json& v) {
  InputTarget t;
  if (v.is_string()) {
    t.widget = v.get<std::string>();
    t.x = t.y = 0.5f;
  } else if (v.is_object()) {
    if (!v.contains("widget") || !v["widget"].is_string())
      throw LineError("a target object needs \"widget\": NAME");
    t.widget = v["widget"].get<std::string>();
    std::tie(t.x, t.y) = v.contains("at") ? number_pair(v["at"], "at", 100) : std::pair{0.5f, 0.5f};
  } else {
    std::tie(t.x, t.y) = number_pair(v, "position", kMaxCoordinate);
  }
  if (t.widget && t.widget->empty()) throw LineError("a widget needs a name");
  return t;
}

int button(const json& v) {
  if (!v.is_string()) throw LineError("button: expected \"left\", \"right\" or \"middle\"");
  const std::string name = v.get<std::string>();
  if (name == "left") return 0;
  if (name == "right") return 1;
  if (name == "middle") return 2;
  throw LineError("button: '" + name + "' is not left, right or middle");
}

int frame_count(const json& v, const char* what) {
  const float f = finite_number(v, what, kMaxFrame);
  if (f < 0 || f != std::floor(f)) throw LineError(std::string(what) + ": expected a whole number");
  return int(f);
}

// "ctrl+shift+z" as GLFW key codes, modifiers first as typed.
std::vector<int> keys(const json& v) {
  if (!v.is_string()) throw LineError("key: expected a key name such as \"ctrl+z\"");
  std::vector<int> out;
  std::stringstream names(v.get<std::string>());
  for (std::string name; std::getline(names, name, '+');) {
    if (name.empty()) throw LineError("key: '" + v.get<std::string>() + "' has an empty key name");
    const int code = key_code(name);
    if (code < 0) throw LineError("key: '" + name + "' is no key name");
    out.push_back(code);
  }
  if (out.empty()) throw LineError("key: no key named");
  return out;
}

// The one action of a line besides its frame.
std::string action_of(const json& line) {
  static constexpr const char* kActions[] = {"move",       "down",  "up",       "click",  "drag",
                                             "wheel",      "key",   "key_down", "key_up", "text",
                                             "screenshot", "state", "wait"};
  std::string found;
  for (const auto& [key, value] : line.items()) {
    if (key == "frame" || key == "button" || key == "frames") continue;
    if (std::find(std::begin(kActions), std::end(kActions), key) == std::end(kActions))
      throw LineError("unknown field '" + key + "'");
    if (!found.empty())
      throw LineError("one action a line: both '" + found + "' and '" + key + "'");
    found = key;
  }
  if (found.empty()) throw LineError("no action (move, down, up, click, drag, wheel, key, ...)");
  return found;
}

// A script writes only inside its own folder: a name is relative to it and
// does not climb out of it.
std::string file_name(const json& v, const char* what) {
  if (!v.is_string() || v.get<std::string>().empty())
    throw LineError(std::string(what) + ": expected a file name");
  const std::filesystem::path name(v.get<std::string>());
  if (name.is_absolute())
    throw LineError(std::string(what) + ": '" + name.string() +
                    "' is absolute; name a file relative to the script's folder");
  for (const std::filesystem::path& part : name)
    if (part == "..")
      throw LineError(std::string(what) + ": '" + name.string() +
                      "' leaves the script's folder; name a file inside it");
  return name.string();
}

// The events of one line, spread over the frames they take.
void add_line(const json& line, int number, std::vector<InputEvent>& out) {
  if (!line.is_object()) throw LineError("expected a JSON object");
  if (!line.contains("frame")) throw LineError("no \"frame\"");
  const int frame = frame_count(line["frame"], "frame");
  const std::string action = action_of(line);
  const json& value = line[action];
  const int pressed = line.contains("button") ? button(line["button"]) : 0;
  auto add = [&](int at, InputKind kind) -> InputEvent& {
    if (at > kMaxFrame) throw LineError("past frame " + std::to_string(kMaxFrame));
    InputEvent e;
    e.frame = at, e.line = number, e.kind = kind, e.button = pressed;
    return out.emplace_back(std::move(e));
  };
  if (action == "move") {
    add(frame, InputKind::move).at = target(value);
  } else if (action == "down" || action == "up") {
    add(frame, action == "down" ? InputKind::button_down : InputKind::button_up).button =
        button(value);
  } else if (action == "click") {
    add(frame, InputKind::move).at = target(value);
    add(frame, InputKind::button_down);
    add(frame + 1, InputKind::button_up);
  } else if (action == "drag") {
    if (!value.is_array() || value.size() != 2) throw LineError("drag: expected [FROM, TO]");
    const InputTarget from = target(value[0]), to = target(value[1]);
    const int frames = line.contains("frames") ? frame_count(line["frames"], "frames") : 10;
    if (frames < 1) throw LineError("frames: at least 1");
    for (int k = 0; k <= frames; ++k) {
      InputEvent& e = add(frame + k, InputKind::drag);
      e.at = from, e.to = to, e.along = float(k) / float(frames);
      if (k == 0) add(frame, InputKind::button_down);
    }
    add(frame + frames + 1, InputKind::button_up);
  } else if (action == "wheel") {
    add(frame, InputKind::wheel).wheel = finite_number(value, "wheel", 1000);
  } else if (action == "key" || action == "key_down" || action == "key_up") {
    for (int code : keys(value)) {
      if (action != "key_up") add(frame, InputKind::key_down).key = code;
      if (action != "key_down") add(frame + (action == "key"), InputKind::key_up).key = code;
    }
  } else if (action == "text") {
    if (!value.is_string()) throw LineError("text: expected a string");
    add(frame, InputKind::text).text = value.get<std::string>();
  } else if (action == "wait") {
    add(frame, InputKind::wait).text = file_name(value, "wait");
  } else {
    add(frame, action == "screenshot" ? InputKind::screenshot : InputKind::state).text =
        file_name(value, action.c_str());
  }
}

}  // namespace

InputScript parse_input_script(std::string_view text, const std::string& name) {
  InputScript script;
  script.name = name;
  int number = 0;
  size_t start = 0;
  try {
    while (start < text.size()) {
      const size_t end = std::min(text.find('\n', start), text.size());
      const std::string_view line = text.substr(start, end - start);
      start = end + 1;
      ++number;
      if (line.find_first_not_of(" \t\r") == std::string_view::npos) continue;
      const json parsed = json::parse(line, nullptr, false);
      if (parsed.is_discarded()) throw LineError("not a JSON object");
      add_line(parsed, number, script.events);
      if (script.events.size() > kMaxEvents)
        throw LineError("more than " + std::to_string(kMaxEvents) + " events");
    }
  } catch (const LineError& e) {
    script.events.clear();
    script.error = name + ":" + std::to_string(number) + ": " + e.what();
    return script;
  }
  std::stable_sort(script.events.begin(), script.events.end(),
                   [](const InputEvent& a, const InputEvent& b) { return a.frame < b.frame; });
  return script;
}

InputScript read_input_script(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  InputScript refused;
  if (!in) {
    refused.error = path + ": cannot read the file";
    return refused;
  }
  std::string text(size_t(kMaxBytes) + 1, '\0');
  in.read(text.data(), kMaxBytes + 1);
  text.resize(size_t(in.gcount()));
  if (in.gcount() > kMaxBytes) {
    refused.error = path + ": larger than 16 MiB";
    return refused;
  }
  InputScript script = parse_input_script(text, path);
  const std::filesystem::path folder = std::filesystem::path(path).parent_path();
  for (InputEvent& e : script.events)
    if (e.kind == InputKind::screenshot || e.kind == InputKind::state || e.kind == InputKind::wait)
      e.text = (folder / e.text).string();
  return script;
}

int key_code(std::string_view name) {
  if (name.size() == 1 && name[0] >= 'a' && name[0] <= 'z') return GLFW_KEY_A + (name[0] - 'a');
  if (name.size() == 1 && name[0] >= '0' && name[0] <= '9') return GLFW_KEY_0 + (name[0] - '0');
  if (name.size() == 4 && name.starts_with("kp_") && name[3] >= '0' && name[3] <= '9')
    return GLFW_KEY_KP_0 + (name[3] - '0');
  static constexpr std::pair<std::string_view, int> kNamed[] = {
      {"ctrl", GLFW_KEY_LEFT_CONTROL},
      {"shift", GLFW_KEY_LEFT_SHIFT},
      {"alt", GLFW_KEY_LEFT_ALT},
      {"enter", GLFW_KEY_ENTER},
      {"escape", GLFW_KEY_ESCAPE},
      {"tab", GLFW_KEY_TAB},
      {"backspace", GLFW_KEY_BACKSPACE},
      {"delete", GLFW_KEY_DELETE},
      {"space", GLFW_KEY_SPACE},
      {"home", GLFW_KEY_HOME},
      {"end", GLFW_KEY_END},
      {"left", GLFW_KEY_LEFT},
      {"right", GLFW_KEY_RIGHT},
      {"up", GLFW_KEY_UP},
      {"down", GLFW_KEY_DOWN},
      {"page_up", GLFW_KEY_PAGE_UP},
      {"page_down", GLFW_KEY_PAGE_DOWN},
  };
  for (const auto& [key, code] : kNamed)
    if (key == name) return code;
  return -1;
}

}  // namespace penmime::editor
