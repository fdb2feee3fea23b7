#pragma once
// One pen sample as tablets report it and pen traces store it (DESIGN §2).

#include <cstdint>

namespace penmime {

struct PenSample {
  double t = 0;          // seconds
  float x = 0, y = 0;    // tablet mm: x to the right, y toward the user
  float pressure = 0;    // 0..1
  float tilt_x = 0;      // degrees, pen top leaning to the right (+x)
  float tilt_y = 0;      // degrees, pen top leaning toward the user (+y)
  uint32_t buttons = 0;  // bit 0 tip switch, bit 1 barrel 1, bit 2 barrel 2, bit 3 eraser
  bool in_range = false;
};

}  // namespace penmime
