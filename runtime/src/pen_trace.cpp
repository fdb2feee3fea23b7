#include "penmime/pen_trace.h"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <limits>

#include "penmime/input_file.h"

namespace penmime {
namespace {

constexpr std::string_view kHeader = "t,x,y,pressure,tilt_x,tilt_y,buttons,in_range";
constexpr int kColumns = 8;
constexpr const char* kVersionLine = "# penmime pen trace ";  // then the format's version

std::string_view trimmed(std::string_view s) {
  while (!s.empty() && (s.back() == '\r' || s.back() == ' ' || s.back() == '\t'))
    s.remove_suffix(1);
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  return s;
}

// A field as an error line quotes it: a NUL written \x00, since the line
// travels as a C string (an exception's what()) and would end there.
std::string shown(std::string_view field) {
  std::string out;
  for (char c : field) out += c == '\0' ? std::string("\\x00") : std::string(1, c);
  return out;
}

// One sample from a data line, or the reason it is not one.
std::string parse_sample(std::string_view line, double previous_t, PenSample& out) {
  std::array<double, kColumns> v{};
  int column = 0;
  while (true) {
    const size_t comma = line.find(',');
    const std::string_view field = trimmed(line.substr(0, comma));
    if (column == kColumns) return "more than " + std::to_string(kColumns) + " columns";
    const auto [end, ec] = std::from_chars(field.data(), field.data() + field.size(), v[column]);
    static constexpr const char* kNames[] = {"t",      "x",      "y",       "pressure",
                                             "tilt_x", "tilt_y", "buttons", "in_range"};
    if (field.empty() || ec != std::errc() || end != field.data() + field.size())
      return std::string(kNames[column]) + " is not a number: '" + shown(field) + "'";
    if (!std::isfinite(v[column]))
      return std::string(kNames[column]) + " is not finite: '" + shown(field) + "'";
    // Every column but t is stored as a float, where it must stay finite.
    if (column > 0 && std::abs(v[column]) > std::numeric_limits<float>::max())
      return std::string(kNames[column]) + " is out of range: '" + shown(field) + "'";
    ++column;
    if (comma == std::string_view::npos) break;
    line.remove_prefix(comma + 1);
  }
  if (column != kColumns)
    return std::to_string(column) + " columns, expected " + std::to_string(kColumns) + " (" +
           std::string(kHeader) + ")";
  if (v[0] < previous_t)
    return "t decreases (" + std::to_string(v[0]) + " after " + std::to_string(previous_t) + ")";
  if (v[3] < 0 || v[3] > 1) return "pressure must be 0..1";
  if (std::abs(v[4]) > 90 || std::abs(v[5]) > 90) return "tilt must be within ±90 degrees";
  if (v[6] < 0 || v[6] > 0xffff || v[6] != std::floor(v[6]))
    return "buttons must be a small non-negative integer";
  if (v[7] != 0 && v[7] != 1) return "in_range must be 0 or 1";
  out = {v[0],        float(v[1]), float(v[2]),    float(v[3]),
         float(v[4]), float(v[5]), uint32_t(v[6]), v[7] == 1};
  return "";
}

}  // namespace

PenTraceResult parse_pen_trace(std::string_view text, const std::string& name) {
  text = without_bom(text);
  PenTraceResult result;
  int line_number = 0;
  bool header_seen = false;
  double previous_t = -INFINITY;
  auto fail = [&](const std::string& reason) {
    result.samples.clear();
    result.error = name + ":" + std::to_string(line_number) + ": " + reason;
    return result;
  };
  while (!text.empty()) {
    const size_t newline = text.find('\n');
    const std::string_view line = trimmed(text.substr(0, newline));
    text.remove_prefix(newline == std::string_view::npos ? text.size() : newline + 1);
    ++line_number;
    if (line.starts_with(kVersionLine) && line != std::string(kVersionLine) + "1")
      return fail("'" + std::string(line.substr(2)) + "': this penmime reads version 1 only");
    if (line.empty() || line.front() == '#') continue;
    if (!header_seen) {
      if (line != kHeader) return fail("expected the header '" + std::string(kHeader) + "'");
      header_seen = true;
      continue;
    }
    PenSample s;
    if (const std::string reason = parse_sample(line, previous_t, s); !reason.empty())
      return fail(reason);
    previous_t = s.t;
    result.samples.push_back(s);
  }
  if (!header_seen) {
    line_number = std::max(line_number, 1);
    return fail("not a pen trace: no header '" + std::string(kHeader) + "'");
  }
  return result;
}

PenTraceResult read_pen_trace(const std::string& path) {
  std::string text;
  if (const std::string reason = read_input_file(path, text); !reason.empty()) {
    PenTraceResult r;
    r.error = path + ": " + reason;
    return r;
  }
  return parse_pen_trace(text, path);
}

std::string format_pen_trace(const std::vector<PenSample>& samples) {
  std::string out = kVersionLine + std::string("1\n") + std::string(kHeader) + "\n";
  char line[160];
  for (const PenSample& s : samples) {
    std::snprintf(line, sizeof line, "%.6f,%.3f,%.3f,%.4f,%.2f,%.2f,%u,%d\n", s.t, s.x, s.y,
                  s.pressure, s.tilt_x, s.tilt_y, s.buttons, s.in_range ? 1 : 0);
    out += line;
  }
  return out;
}

}  // namespace penmime
