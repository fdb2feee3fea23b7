#pragma once
// Pen traces (`*.pen.csv`, DESIGN §2): recorded pen samples, one CSV line each.
//
//   # penmime pen trace 1
//   t,x,y,pressure,tilt_x,tilt_y,buttons,in_range
//   0.000,112.0,74.0,0.000,0.0,0.0,0,1

#include <string>
#include <string_view>
#include <vector>

#include "penmime/pen_sample.h"

namespace penmime {

struct PenTraceResult {
  std::vector<PenSample> samples;
  std::string error;  // "file:line: reason", empty on success
  explicit operator bool() const { return error.empty(); }
};

// Parses trace text; `name` is used in error lines. Refuses anything that is
// not a well-formed sample: wrong column count, non-numbers, NaN or infinite
// values, pressure outside 0..1, |tilt| > 90°, decreasing t, flags not 0/1.
PenTraceResult parse_pen_trace(std::string_view text, const std::string& name);
PenTraceResult read_pen_trace(const std::string& path);

// The text of a trace, in the format parse_pen_trace reads.
std::string format_pen_trace(const std::vector<PenSample>& samples);

}  // namespace penmime
