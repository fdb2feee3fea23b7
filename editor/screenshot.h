#pragma once
// Reads the window's framebuffer back into a PNG (the headless test mode).

#include <string>

namespace penmime::editor {

// Writes the current back buffer (`width` x `height` pixels) to `path`; false when writing fails.
bool write_screenshot(const std::string& path, int width, int height);

}  // namespace penmime::editor
