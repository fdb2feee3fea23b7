#pragma once
// Helpers of the tests that run penmime-editor's screenshot mode under Xvfb
// and look at the PNG it writes.

#include <string>
#include <vector>

namespace penmime::test {

struct Image {
  int width = 0, height = 0;
  std::vector<unsigned char> rgb;
  const unsigned char* at(int x, int y) const { return &rgb[(size_t(y) * width + x) * 3]; }
};

// The PNG as RGB, or an empty image when it cannot be read.
Image load_png(const std::string& path);
// Distinct colours in a rectangle (a flat image has one).
size_t colours(const Image& image, int x0, int y0, int x1, int y1);
// The bone colour: light, warm grey (the mesh's lit side has it too).
bool bone_colour(const unsigned char* rgb);
// Pixels of the bone colour in a rectangle: the figure.
int figure_pixels(const Image& image, int x0, int y0, int x1, int y1);

// Runs penmime-editor on `set` under a private X server, 1280x720, rendering
// `frames` frames into `png`; its output goes to `png`.out. Returns the exit
// status of the shell command (0 when the editor succeeded).
int editor_screenshot(const std::string& set, const std::string& png, int frames);

}  // namespace penmime::test
