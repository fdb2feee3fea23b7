#pragma once
// Frame <-> screen x over a canvas: the clip timeline's and the performance
// track's, so that both scrub alike.

#include <algorithm>

namespace penmime::editor {

struct FrameAxis {
  float x0, width;
  int frame_count;
  float x(double frame) const { return x0 + float(frame / std::max(frame_count - 1, 1)) * width; }
  double frame(float screen_x) const {
    return std::clamp(double(screen_x - x0) / width * (frame_count - 1), 0.0,
                      double(frame_count - 1));
  }
};

}  // namespace penmime::editor
