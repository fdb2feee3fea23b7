#include "metrics_report.h"

#include <algorithm>
#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <functional>

namespace penmime::cli {
namespace {

constexpr double kWidth = 1000, kPanelHeight = 200, kGap = 60, kLeft = 60, kRight = 20, kTop = 50;
constexpr const char* kPalette[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                    "#8c564b", "#e377c2", "#7f7f7f", "#bcbd22", "#17becf"};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

void add(std::string& out, const char* format, ...) {
  char buffer[512];
  va_list args;
  va_start(args, format);
  std::vsnprintf(buffer, sizeof buffer, format, args);
  va_end(args);
  out += buffer;
}

std::string escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
      case '&':
        out += "&amp;";
        break;
      case '<':
        out += "&lt;";
        break;
      case '>':
        out += "&gt;";
        break;
      case '"':
        out += "&quot;";
        break;
      default:
        out += c;
    }
  }
  return out;
}

// A step of 1, 2 or 5 times a power of ten giving about `count` ticks over `span`.
double tick_step(double span, int count) {
  const double raw = span / count;
  const double power = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0})
    if (m * power >= raw) return m * power;
  return 10 * power;
}

// One panel: time across, a value up.
struct Panel {
  double top, t0, t1, v0, v1;

  double x(double t) const { return kLeft + (t - t0) / (t1 - t0) * (kWidth - kLeft - kRight); }
  double y(double v) const { return top + kPanelHeight - (v - v0) / (v1 - v0) * kPanelHeight; }

  void frame(std::string& out, const std::string& title, const std::string& unit) const {
    add(out, "<text x=\"%g\" y=\"%g\" font-size=\"14\">%s</text>\n", kLeft, top - 8,
        escaped(title).c_str());
    add(out, "<rect x=\"%g\" y=\"%g\" width=\"%g\" height=\"%g\" fill=\"none\" stroke=\"#888\"/>\n",
        kLeft, top, kWidth - kLeft - kRight, kPanelHeight);
    const double vs = tick_step(v1 - v0, 4);
    for (double v = std::ceil(v0 / vs) * vs; v <= v1 + 1e-9; v += vs)
      add(out,
          "<line x1=\"%g\" y1=\"%.1f\" x2=\"%g\" y2=\"%.1f\" stroke=\"#eee\"/>"
          "<text x=\"%g\" y=\"%.1f\" font-size=\"10\" text-anchor=\"end\">%g</text>\n",
          kLeft, y(v), kWidth - kRight, y(v), kLeft - 4, y(v) + 3, std::round(v / vs) * vs);
    add(out, "<text x=\"12\" y=\"%g\" font-size=\"10\" transform=\"rotate(-90 12 %g)\">%s</text>\n",
        top + kPanelHeight / 2, top + kPanelHeight / 2, escaped(unit).c_str());
    const double ts = tick_step(t1 - t0, 10);
    for (double t = std::ceil(t0 / ts) * ts; t <= t1 + 1e-9; t += ts)
      add(out, "<text x=\"%.1f\" y=\"%g\" font-size=\"10\" text-anchor=\"middle\">%g s</text>\n",
          x(t), top + kPanelHeight + 12, std::round(t / ts) * ts);
  }

  // A line through the frames [first, last) where `value` is defined.
  void line(std::string& out, const std::vector<TimelineFrame>& frames, size_t first, size_t last,
            const std::function<double(const TimelineFrame&)>& value, const char* colour) const {
    if (last - first < 2) return;
    out += "<polyline fill=\"none\" stroke-width=\"1.2\" stroke=\"";
    out += colour;
    out += "\" points=\"";
    for (size_t i = first; i < last; ++i)
      add(out, "%.1f,%.1f ", x(frames[i].t), y(std::clamp(value(frames[i]), v0, v1)));
    out += "\"/>\n";
  }

  void transitions(std::string& out, const std::vector<TimelineTransition>& log) const {
    for (const TimelineTransition& e : log)
      add(out,
          "<line x1=\"%.1f\" y1=\"%g\" x2=\"%.1f\" y2=\"%g\" stroke=\"#aaa\" "
          "stroke-dasharray=\"3,3\"/>\n",
          x(e.t), top, x(e.t), top + kPanelHeight);
  }
};

// A legend entry on the panel's title line; slot 0 is the rightmost.
void legend(std::string& out, const Panel& p, int slot, const char* colour, const char* label) {
  const double x = kWidth - kRight - 80 - 90.0 * slot, y = p.top - 8;
  add(out,
      "<rect x=\"%g\" y=\"%g\" width=\"10\" height=\"3\" fill=\"%s\"/>"
      "<text x=\"%g\" y=\"%g\" font-size=\"11\">%s</text>\n",
      x, y - 4, colour, x + 14, y, label);
}

void speed_panel(std::string& out, const RunMeasures& run, const Panel& base) {
  double most = 0.5;
  for (const TimelineFrame& f : run.timeline)
    most = std::max({most, double(f.requested_speed), double(f.achieved_speed)});
  Panel p = base;
  p.v0 = 0;
  p.v1 = 1.1 * most;
  p.frame(out, "speed: requested and achieved (character frame)", "m/s");
  p.transitions(out, run.transition_log);
  const size_t n = run.timeline.size();
  p.line(
      out, run.timeline, 0, n, [](const TimelineFrame& f) { return f.requested_speed; },
      kPalette[0]);
  p.line(
      out, run.timeline, 0, n, [](const TimelineFrame& f) { return f.achieved_speed; },
      kPalette[1]);
  legend(out, p, 1, kPalette[0], "requested");
  legend(out, p, 0, kPalette[1], "achieved");
}

// One line per example of the current module, broken where the module changes.
void weights_panel(std::string& out, const RunMeasures& run, const Panel& base) {
  double low = 0, high = 1;
  for (const TimelineFrame& f : run.timeline)
    for (float w : f.weights) {
      low = std::min(low, double(w));
      high = std::max(high, double(w));
    }
  Panel p = base;
  p.v0 = low;
  p.v1 = high;
  p.frame(out, "blend weights of the current module's examples (one line each)", "weight");
  p.transitions(out, run.transition_log);
  const std::vector<TimelineFrame>& frames = run.timeline;
  for (size_t first = 0; first < frames.size();) {
    size_t last = first;
    while (last < frames.size() && frames[last].module == frames[first].module) ++last;
    add(out, "<text x=\"%.1f\" y=\"%g\" font-size=\"10\" fill=\"#555\">%s</text>\n",
        p.x(frames[first].t) + 2, p.top + 11,
        std::string(module_name(frames[first].module)).c_str());
    for (size_t e = 0; e < frames[first].weights.size(); ++e)
      p.line(
          out, frames, first, last,
          [e](const TimelineFrame& f) { return e < f.weights.size() ? f.weights[e] : 0.0; },
          kPalette[e % kPaletteSize]);
    first = last;
  }
}

void feet_panel(std::string& out, const RunMeasures& run, const Panel& base) {
  double high = 0.1;
  for (const TimelineFrame& f : run.timeline)
    high = std::max({high, double(f.foot_height[0]), double(f.foot_height[1])});
  Panel p = base;
  p.v1 = 1.1 * high;
  p.v0 = -0.25 * p.v1;  // room for the contact bars under the ground line
  p.frame(out, "foot contact point heights, contact bars below (left, right)", "m");
  p.transitions(out, run.transition_log);
  const char* colour[2] = {kPalette[2], kPalette[4]};
  const size_t n = run.timeline.size();
  for (int foot = 0; foot < 2; ++foot) {
    p.line(
        out, run.timeline, 0, n, [foot](const TimelineFrame& f) { return f.foot_height[foot]; },
        colour[foot]);
    const double bar_top = p.y(-0.08 * p.v1 - foot * 0.09 * p.v1), bar = 0.07 * p.v1;
    for (size_t i = 0; i < n;) {
      if (!run.timeline[i].contact[foot]) {
        ++i;
        continue;
      }
      size_t end = i;
      while (end < n && run.timeline[end].contact[foot]) ++end;
      const double x0 = p.x(run.timeline[i].t), x1 = p.x(run.timeline[end - 1].t);
      add(out, "<rect x=\"%.1f\" y=\"%.1f\" width=\"%.1f\" height=\"%.1f\" fill=\"%s\"/>\n", x0,
          bar_top, std::max(x1 - x0, 0.5), p.y(0) - p.y(bar), colour[foot]);
      i = end;
    }
  }
  legend(out, p, 1, colour[0], "left");
  legend(out, p, 0, colour[1], "right");
}

}  // namespace

std::string metrics_report_svg(const RunMeasures& run, const std::string& title) {
  const double height = kTop + 3 * (kPanelHeight + kGap);
  std::string out;
  add(out,
      "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"%g\" height=\"%g\" viewBox=\"0 0 %g "
      "%g\" font-family=\"sans-serif\">\n<rect width=\"100%%\" height=\"100%%\" fill=\"white\"/>\n",
      kWidth, height, kWidth, height);
  // The title holds paths of any length: appended, not formatted into the fixed buffer.
  out += "<text x=\"60\" y=\"24\" font-size=\"16\">" + escaped(title) + "</text>\n";
  const double t0 = run.timeline.empty() ? 0 : run.timeline.front().t;
  const double t1 = run.timeline.empty() ? 1 : std::max(run.timeline.back().t, float(t0) + 1e-3f);
  for (int k = 0; k < 3; ++k) {
    const Panel panel{kTop + k * (kPanelHeight + kGap) + 20, t0, t1, 0, 1};
    if (k == 0) speed_panel(out, run, panel);
    if (k == 1) weights_panel(out, run, panel);
    if (k == 2) feet_panel(out, run, panel);
  }
  out += "</svg>\n";
  return out;
}

std::string metrics_report_html(const RunMeasures& run, const std::string& title) {
  return "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>" + escaped(title) +
         "</title></head>\n<body>\n" + metrics_report_svg(run, title) + "</body></html>\n";
}

}  // namespace penmime::cli
