#pragma once
// The paper's pen filter (Oshita 2004, Eq. 1; DESIGN §7), one step per tick
// of the animation clock:
//
//   y_i = y_{i-1} + (1 - α)(y_{i-1} - y_{i-2}) + α(x_i - x_{i-1})
//
// The output's step y_i - y_{i-1} is a low-pass of the input's step: the
// filtered pen keeps moving smoothly, and a held input is reached in the end
// (the steps sum to the input's). A small α responds slowly, a large one fast.

namespace penmime {

struct PenFilter {
  float alpha = 0.1f;
  float y1 = 0, y2 = 0, x1 = 0;  // y_{i-1}, y_{i-2}, x_{i-1}
  bool started = false;

  // Starts at rest at `x`: no motion carried over (a new stroke, a gap).
  void reset(float x) {
    y1 = y2 = x1 = x;
    started = true;
  }
  float step(float x) {
    if (!started) reset(x);
    const float y = y1 + (1 - alpha) * (y1 - y2) + alpha * (x - x1);
    y2 = y1;
    y1 = y;
    x1 = x;
    return y;
  }
  float value() const { return y1; }
  // The last step y_i - y_{i-1}: divided by the tick, the filtered velocity.
  float last_step() const { return y1 - y2; }
};

}  // namespace penmime
