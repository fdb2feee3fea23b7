#include "history_plot.h"

#include <algorithm>
#include <array>
#include <cmath>

namespace penmime::editor {
namespace {

// How far a point may lie from the drawn line: a quarter of a pixel, which
// antialiasing does not show.
constexpr float kTolerance = 0.25f;

float distance_to_segment(ImVec2 p, ImVec2 a, ImVec2 b) {
  const float dx = b.x - a.x, dy = b.y - a.y, length2 = dx * dx + dy * dy;
  const float t =
      length2 > 0 ? std::clamp(((p.x - a.x) * dx + (p.y - a.y) * dy) / length2, 0.0f, 1.0f) : 0;
  return std::hypot(p.x - a.x - t * dx, p.y - a.y - t * dy);
}

// Ramer-Douglas-Peucker: keeps the points without which the line would move
// by more than the tolerance. A flat run or a smooth stretch becomes a few
// segments: the same picture with far fewer triangles, which a software
// rasteriser pays for one by one. Returns the number of points kept, in place.
int simplify(std::array<ImVec2, History::kLength>& points) {
  std::array<bool, History::kLength> keep{};
  keep.front() = keep.back() = true;
  std::array<std::pair<int, int>, History::kLength> stack;
  int top = 0;
  stack[top++] = {0, History::kLength - 1};
  while (top > 0) {
    const auto [first, last] = stack[--top];
    int farthest = -1;
    float worst = kTolerance;
    for (int k = first + 1; k < last; ++k) {
      const float d = distance_to_segment(points[k], points[first], points[last]);
      if (d > worst) worst = d, farthest = k;
    }
    if (farthest < 0) continue;
    keep[farthest] = true;
    stack[top++] = {first, farthest};
    stack[top++] = {farthest, last};
  }
  int n = 0;
  for (int k = 0; k < History::kLength; ++k)
    if (keep[k]) points[n++] = points[k];
  return n;
}

}  // namespace

void add_history_line(ImDrawList* draw, const History& h, ImVec2 origin, ImVec2 size, float lo,
                      float hi, ImU32 color, float thickness) {
  std::array<ImVec2, History::kLength> line;
  const float bottom = origin.y + size.y, scale = size.y / (hi - lo);
  for (int k = 0; k < History::kLength; ++k) {
    const float v = std::clamp(h.values[(h.next + k) % History::kLength], lo, hi);
    line[k] = ImVec2(origin.x + size.x * k / (History::kLength - 1), bottom - (v - lo) * scale);
  }
  draw->AddPolyline(line.data(), simplify(line), color, ImDrawFlags_None, thickness);
}

float history_value_at(const History& h, float origin_x, float width, float x) {
  const int k = std::clamp(int((x - origin_x) / width * (History::kLength - 1) + 0.5f), 0,
                           History::kLength - 1);
  return h.values[(h.next + k) % History::kLength];
}

}  // namespace penmime::editor
