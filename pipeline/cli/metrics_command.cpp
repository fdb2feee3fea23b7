// `penmime metrics PKG [--pen TRACE] [--json] [--report OUT.svg|OUT.html]`:
// the DESIGN §10 figures of a package's motion, as a table or JSON, and
// optionally their plots.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "command.h"
#include "metrics_report.h"
#include "penmime/input_limits.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/gesture_checks.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/motion_metrics.h"
#include "runtime_inputs.h"

namespace penmime::cli {
namespace {

constexpr const char* kDefinitions =
    R"(What is measured (on the pen trace, or without --pen on a built-in sweep
that drives the engine through every module the package has):
  foot slide       per contact (a foot's uninterrupted time on the ground), the
                   horizontal path of its toe (or ankle), cm; with the foot
                   constraints on and off
  speed error,     locomotion held at each point of a 5x5 grid over the
  turn-rate error  examples' (speed, turning rate) box that lies inside their
                   convex hull: 2 cycles to settle, then the pelvis's chord per
                   cycle over its duration and its facing's turn over 2 cycles
                   (measured on the pose the figure produced; examples that
                   do not move, under 0.2 m/s, are asked for 0.5-1.5 m/s);
                   |achieved - requested| / max(|requested|, 10% of the
                   examples' largest value); tilt, bend_stretch and duck at
                   the least-squares plane of the examples' values over
                   (speed, turning rate), and again upright (all 0)
  leave-one-out    per module, mean joint position error (m) of each example
                   predicted by blending the others at its parameters
  latency          from the request (the wanted module differs from the
                   current one) to the transition's start, and to the new
                   motion visibly under way: the first frame whose pose is
                   closer to the new motion alone (the same run without the
                   transition's fade) than to the posture the figure left
                   (with a linear fade: the new motion's weight >= 0.5)
  spike ratio      largest joint angular velocity in the transitions' fade
                   windows / largest inside the examples (a joint turning more
                   than 90 deg between two example frames is a flip of the
                   data: counted, left out)
  pen latency      from the pen event to the visible reaction, over generated
                   gestures (penmime gestures, seed 1, 10 instances each):
                   start (pelvis 5 cm on), stop (at rest), turn-around (facing
                   within 15 deg of the new way), jump (pelvis 3 cm up), step
                   (pelvis 5 cm on)
  nan frames, bone length changes   frames with a non-finite transform, or a
                   bone below the pelvis outside its examples' lengths +- 1 mm
Animation at 60 fps.)";

constexpr int kLatencyInstances = 10;  // per gesture family

// Latency from the pen event to the visible reaction, per reaction (seconds).
struct PenLatency {
  const char* reaction;
  MedianMax seconds;
};

std::vector<PenLatency> pen_latencies(const MotionSet& set) {
  using gestures::Family;
  const std::pair<const char*, std::vector<Family>> reactions[] = {
      {"start", {Family::start_walk}},
      {"stop", {Family::stop}},
      {"turn_around", {Family::turn_around}},
      {"jump", {Family::standing_jump}},
      {"step", {Family::step_left, Family::step_right, Family::step_back}}};
  std::vector<PenLatency> out;
  for (const auto& [reaction, families] : reactions) {
    std::vector<double> all;
    for (const gestures::FamilyReport& r :
         gestures::run_families(set, families, 1, kLatencyInstances))
      all.insert(all.end(), r.latencies.begin(), r.latencies.end());
    const gestures::LatencySummary l = gestures::summarise_latencies(std::move(all));
    out.push_back({reaction, {l.median, l.max}});
  }
  return out;
}

struct MetricsArgs {
  std::string package, pen, report;
  bool json = false;
};

nlohmann::ordered_json two_fields(double a, double b, const char* na, const char* nb) {
  return {{na, a}, {nb, b}};
}
nlohmann::ordered_json as_json(const MeanMax& m) {
  return two_fields(m.mean, m.max, "mean", "max");
}
nlohmann::ordered_json as_json(const MedianMax& m) {
  return two_fields(m.median, m.max, "median", "max");
}

nlohmann::ordered_json metrics_json(const MotionMetrics& m, const std::vector<PenLatency>& pen,
                                    const MetricsArgs& a) {
  nlohmann::ordered_json pen_latency = nlohmann::ordered_json::object();
  for (const PenLatency& l : pen) pen_latency[l.reaction] = as_json(l.seconds);
  nlohmann::ordered_json loo = nlohmann::ordered_json::object();
  for (const ModuleBlendError& e : m.leave_one_out)
    loo[std::string(module_name(e.module))] = e.error_m;
  nlohmann::ordered_json grid = nlohmann::ordered_json::array();
  for (const TrackingPoint& p : m.tracking.points)
    grid.push_back({{"speed", p.speed},
                    {"turn_rate", p.turn_rate},
                    {"achieved_speed", p.achieved_speed},
                    {"achieved_turn_rate", p.achieved_turn_rate}});
  const RunMeasures& r = m.run;
  return {{"package", a.package},
          {"run", a.pen.empty() ? "sweep" : a.pen},
          {"frames", r.frames},
          {"contacts", r.contacts},
          {"foot_slide_cm", as_json(r.foot_slide_cm)},
          {"foot_slide_cm_unconstrained", as_json(r.foot_slide_cm_unconstrained)},
          {"speed_error", as_json(m.tracking.speed)},
          {"turn_rate_error", as_json(m.tracking.turn_rate)},
          {"speed_grid", grid},
          {"loo_error", loo},
          {"transitions", r.transitions},
          {"transition_latency_s", as_json(r.latency_s)},
          {"transition_visible_latency_s", as_json(r.visible_latency_s)},
          {"pen_latency_s", pen_latency},
          {"transition_spike_ratio", r.spike_ratio},
          {"transition_angular_velocity", r.transition_angular_velocity},
          {"example_angular_velocity", r.example_angular_velocity},
          {"example_rotation_flips", r.example_flips},
          {"speed_error_zero_posture", as_json(m.tracking_zero_posture.speed)},
          {"turn_rate_error_zero_posture", as_json(m.tracking_zero_posture.turn_rate)},
          {"nan_frames", r.nan_frames},
          {"bone_length_changes", r.bone_length_changes}};
}

void row(const char* name, double a, double b, const char* unit, double scale = 1) {
  std::printf("  %-42s %9.3f %9.3f  %s\n", name, a * scale, b * scale, unit);
}

void print_table(const MotionMetrics& m, const std::vector<PenLatency>& pen, const MetricsArgs& a) {
  const RunMeasures& r = m.run;
  std::printf("%s on %s: %d frames, %d contacts, %d requested transitions\n", a.package.c_str(),
              a.pen.empty() ? "the built-in sweep" : a.pen.c_str(), r.frames, r.contacts,
              r.transitions);
  std::printf("  %-42s %9s %9s\n", "", "mean", "max");
  row("foot slide in contact, constraints on", r.foot_slide_cm.mean, r.foot_slide_cm.max, "cm");
  row("foot slide in contact, constraints off", r.foot_slide_cm_unconstrained.mean,
      r.foot_slide_cm_unconstrained.max, "cm");
  const std::string grid =
      "speed error (" + std::to_string(m.tracking.points.size()) + " grid points)";
  row(grid.c_str(), m.tracking.speed.mean, m.tracking.speed.max, "%", 100);
  row("turning-rate error", m.tracking.turn_rate.mean, m.tracking.turn_rate.max, "%", 100);
  row("speed error, upright (pen without tilt)", m.tracking_zero_posture.speed.mean,
      m.tracking_zero_posture.speed.max, "%", 100);
  row("turning-rate error, upright", m.tracking_zero_posture.turn_rate.mean,
      m.tracking_zero_posture.turn_rate.max, "%", 100);
  std::printf("  %-42s %9s %9s\n", "", "median", "max");
  row("latency: request -> transition start", r.latency_s.median, r.latency_s.max, "s");
  row("latency: request -> new motion visible", r.visible_latency_s.median, r.visible_latency_s.max,
      "s");
  for (const PenLatency& l : pen) {
    const std::string name = std::string("latency: pen -> ") + l.reaction + " visible";
    row(name.c_str(), l.seconds.median, l.seconds.max, "s");
  }
  std::printf("  %-42s %9.3f  (%.2f rad/s in transitions, %.2f in the examples)\n",
              "transition spike ratio", r.spike_ratio, r.transition_angular_velocity,
              r.example_angular_velocity);
  if (r.example_flips)
    std::printf("  %-42s %9d  (left out of the examples' largest)\n",
                "example joint flips > 90 deg in one frame", r.example_flips);
  std::printf("  %-42s %9d\n", "frames with NaN", r.nan_frames);
  std::printf("  %-42s %9d\n", "frames with changed bone lengths", r.bone_length_changes);
  std::printf("  leave-one-out blend error (mean joint position error):\n");
  for (const ModuleBlendError& e : m.leave_one_out)
    if (std::isnan(e.error_m))
      std::printf("    %-40s %9s\n", std::string(module_name(e.module)).c_str(),
                  "n/a (fewer than 3 examples)");
    else
      std::printf("    %-40s %9.4f  m\n", std::string(module_name(e.module)).c_str(), e.error_m);
}

int run(const MetricsArgs& a) {
  const std::string ext = std::filesystem::path(a.report).extension().string();
  if (!a.report.empty() && ext != ".svg" && ext != ".html")
    throw UsageError("--report: expected a .svg or .html file, got '" + a.report + "'");
  if (!a.report.empty()) check_output_path(a.report, {a.package, a.pen});
  const MotionSet set = load_package_input(a.package);
  const std::vector<PenSample> samples =
      a.pen.empty() ? std::vector<PenSample>() : read_pen_input(a.pen, kMaxRunSeconds);
  MotionMetrics m;
  std::vector<PenLatency> pen;
  try {
    m = measure_motion(set, samples);
    pen = pen_latencies(set);
  } catch (const std::invalid_argument& e) {
    throw ImportError(a.package + ": " + e.what());  // a set the engine or the fit refuses
  }
  if (!a.report.empty()) {
    const std::string title = "penmime metrics: " + a.package + " (" +
                              (a.pen.empty() ? std::string("built-in sweep") : a.pen) + ")";
    write_file_atomically(a.report, ext == ".svg" ? metrics_report_svg(m.run, title)
                                                  : metrics_report_html(m.run, title));
  }
  if (a.json)
    std::cout << json_text(metrics_json(m, pen, a), 2) << "\n";
  else
    print_table(m, pen, a);
  return 0;
}

}  // namespace

void add_metrics_command(CLI::App& app, CommandBody& body) {
  auto a = std::make_shared<MetricsArgs>();
  CLI::App* cmd = app.add_subcommand(
      "metrics", "measure a package's motion: foot slide, speed, blend error, transitions");
  cmd->add_option("PKG", a->package, "a .pmpkg runtime package")->required();
  cmd->add_option("--pen", a->pen, "replay this .pen.csv trace instead of the built-in sweep");
  cmd->add_flag("--json", a->json, "print JSON instead of a table");
  cmd->add_option("--report", a->report, "write plots of the run as .svg or .html")
      ->check(kOutputPath);
  cmd->footer(kDefinitions);
  cmd->callback([a, &body] { body = [a] { return run(*a); }; });
}

}  // namespace penmime::cli
