#pragma once
// The application: window, OpenGL context, ImGui, the main loop, menus and
// shortcuts, the default panel layout, and the screenshot mode.

#include <optional>
#include <string>

namespace penmime::editor {

struct AppOptions {
  std::optional<std::string> set_path;
  std::optional<std::string> screenshot;  // render `frames` frames, write this PNG, quit
  // Pen trace that drives the preview figure, one 1/60 s step of trace time a frame.
  std::optional<std::string> pen;
  // Input events played frame by frame (input_script.h); the run lasts past the last one.
  std::optional<std::string> input;
  bool headless = false;  // no visible window, no vsync, default layout, quit after `frames`
  int frames = 60;
  int width = 1280, height = 720;
};

// Returns the process exit code.
int run_editor(const AppOptions& options);

}  // namespace penmime::editor
