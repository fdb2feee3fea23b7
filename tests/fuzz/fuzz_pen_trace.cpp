// Fuzz target: the pen-trace reader (`*.pen.csv`, DESIGN §2). What it accepts
// is finite, in range and in time order, and survives a write/read round trip.

#include <cmath>
#include <cstdint>
#include <string_view>

#include "fuzz_checks.h"
#include "penmime/pen_trace.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  using penmime::fuzz::check;
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  const penmime::PenTraceResult trace = penmime::parse_pen_trace(text, "fuzz.pen.csv");
  if (!trace) {
    penmime::fuzz::check_one_line(trace.error);
    check(trace.samples.empty(), "samples kept beside an error");
    return 0;
  }
  double previous = -INFINITY;
  for (const penmime::PenSample& s : trace.samples) {
    check(std::isfinite(s.t) && s.t >= previous, "sample times not finite and non-decreasing");
    check(std::isfinite(s.x) && std::isfinite(s.y), "a position that is not finite");
    check(s.pressure >= 0 && s.pressure <= 1, "pressure outside 0..1");
    check(std::abs(s.tilt_x) <= 90 && std::abs(s.tilt_y) <= 90, "tilt outside ±90 degrees");
    previous = s.t;
  }
  const penmime::PenTraceResult again =
      penmime::parse_pen_trace(penmime::format_pen_trace(trace.samples), "again.pen.csv");
  check(again && again.samples.size() == trace.samples.size(), "a written trace reads back");
  return 0;
}
