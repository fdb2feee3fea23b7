#include "editor_screenshots.h"

#include <stb/stb_image.h>
#include <sys/wait.h>

#include <cstdlib>
#include <set>

namespace penmime::test {

Image load_png(const std::string& path) {
  Image image;
  int channels = 0;
  unsigned char* data = stbi_load(path.c_str(), &image.width, &image.height, &channels, 3);
  if (!data) return image;
  image.rgb.assign(data, data + size_t(image.width) * image.height * 3);
  stbi_image_free(data);
  return image;
}

size_t colours(const Image& image, int x0, int y0, int x1, int y1) {
  std::set<uint32_t> seen;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) {
      const unsigned char* p = image.at(x, y);
      seen.insert(p[0] << 16 | p[1] << 8 | p[2]);
    }
  return seen.size();
}

bool bone_colour(const unsigned char* p) {
  return p[0] > 120 && p[0] >= p[2] && p[0] - p[2] < 60 && p[1] > 100;
}

int figure_pixels(const Image& image, int x0, int y0, int x1, int y1) {
  int n = 0;
  for (int y = y0; y < y1; ++y)
    for (int x = x0; x < x1; ++x) n += bone_colour(image.at(x, y));
  return n;
}

int editor_screenshot(const std::string& set, const std::string& png, int frames) {
  // Mesa and X keep allocations until exit: leak checks would report the
  // driver, not penmime, in the sanitizer build.
  const std::string cmd = "ASAN_OPTIONS=detect_leaks=0 '" PENMIME_ON_X_SERVER
                          "' 1400x900x24 '" PENMIME_EDITOR_BIN "' '" +
                          set + "' --screenshot '" + png + "' --frames " + std::to_string(frames) +
                          " --size 1280x720 >'" + png + ".out' 2>&1";
  const int status = std::system(cmd.c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

}  // namespace penmime::test
