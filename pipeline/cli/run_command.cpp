// `penmime run PKG --pen TRACE.pen.csv [--mode relative|absolute] [--fps 60]
// [--log LOG.jsonl] [-o OUT.bvh|OUT.glb]`: replays a pen trace through a
// figure (DESIGN §8), logs every frame and writes the generated motion.

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "command.h"
#include "penmime/figure.h"
#include "penmime/input_limits.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/figure_recording.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/gltf_writer.h"
#include "penmime/pipeline/import_error.h"
#include "runtime_inputs.h"

namespace penmime::cli {
namespace {

constexpr double kSettleTime = 1.0;  // s replayed after the last sample: the figure comes to rest

double rounded(double v, double scale = 1e4) {
  return std::round(v * scale) / scale;
}

// Absolute mode's floor points (world x, z): under the pen while it is in
// range, and the goal the figure is on its way to; null when there is none.
nlohmann::ordered_json absolute_fields(const PenIntent& pen) {
  const auto point = [](bool shown, const Eigen::Vector2f& p) {
    return shown ? nlohmann::ordered_json{rounded(p.x()), rounded(p.y())}
                 : nlohmann::ordered_json(nullptr);
  };
  return {{"target", point(pen.shows_target, pen.target)}, {"goal", point(pen.steering, pen.goal)}};
}

nlohmann::ordered_json frame_line(const Figure& f) {
  using nlohmann::ordered_json;
  const Eigen::Vector3f root = f.root_position();
  const ParameterValues& p = f.parameters();
  ordered_json params = ordered_json::object();
  for (int k = 0; k < kParameterCount; ++k)
    params[std::string(parameter_name(Parameter(k)))] = rounded(p[k]);
  const auto contacts = f.contacts();
  ordered_json line = {{"t", rounded(f.time(), 1e6)},
                       {"module", module_name(f.module())},
                       {"phase", rounded(f.phase())},
                       {"root", {rounded(root.x()), rounded(root.y()), rounded(root.z())}},
                       {"yaw", rounded(f.character_frame().yaw * 180.0 / M_PI, 1e3)},
                       {"params", params},
                       {"contacts", {{"left", contacts[0]}, {"right", contacts[1]}}}};
  if (f.pen().mode == PenMode::absolute) line["absolute"] = absolute_fields(f.pen());
  return line;
}

nlohmann::ordered_json event_line(const MotionEvent& e) {
  nlohmann::ordered_json j{{"t", rounded(e.time, 1e6)}};
  switch (e.kind) {
    case MotionEvent::Kind::transition:
      j["event"] = "transition";
      j["from"] = module_name(e.from);
      j["to"] = module_name(e.to);
      break;
    case MotionEvent::Kind::takeoff:
      j["event"] = "jump";
      j["height"] = rounded(e.height);
      break;
    case MotionEvent::Kind::landing:
      j["event"] = "landing";
      break;
  }
  return j;
}

// A replay is a clip: its frames (duration x fps) stay within a clip's
// limit, which bounds the time a few samples can cost (10^7 frames take about
// 15 s; --max-duration 1e6 at 1000 fps would be 10^9). What is kept for -o
// and --log grows with frames x joints, which the clips' pose limit bounds.
void check_replay_size(double frames, int joints, bool kept) {
  const std::string fix = "; lower --fps or shorten the trace";
  if (frames > kMaxFrames)
    throw UsageError("the replay would be " + std::to_string(int64_t(frames)) +
                     " frames (duration x fps), more than the limit of 10^7 frames" + fix);
  if (kept && frames * joints > kMaxClipSamples)
    throw UsageError("the replay would keep " + std::to_string(int64_t(frames)) + " frames of " +
                     std::to_string(joints) + " joints, more than the limit of 5e7 poses" + fix);
}

struct RunArgs {
  std::string package, pen, log, output;
  std::string mode = "relative";
  AbsoluteModeConfig absolute;  // the floor's mapping in absolute mode
  std::vector<float> start_on_tablet;
  std::string intent_filter;  // "on" or "off" overrides the package's config
  double fps = 60;
  double max_duration = kMaxRunSeconds;
};

int run(const RunArgs& a) {
  const std::string ext = std::filesystem::path(a.output).extension().string();
  if (!a.output.empty() && ext != ".bvh" && ext != ".glb")
    throw UsageError("-o: expected a .bvh or .glb file, got '" + a.output + "'");
  if (same_file(a.log, a.output))
    throw UsageError("--log and -o name the same file '" + a.log + "'");
  if (!a.log.empty()) check_output_path(a.log, {a.package, a.pen});
  if (!a.output.empty()) check_output_path(a.output, {a.package, a.pen});
  const std::vector<PenSample> samples = read_pen_input(a.pen, a.max_duration);
  const MotionSet set = load_package_input(a.package);

  FigureOptions options;
  options.absolute = a.absolute;
  options.absolute.mode = a.mode == "absolute" ? PenMode::absolute : PenMode::relative;
  if (a.start_on_tablet.size() == 2)
    options.absolute.start_on_tablet = {a.start_on_tablet[0], a.start_on_tablet[1]};
  if (!a.intent_filter.empty()) {
    options.config = set.config;
    options.config->intent_filter = a.intent_filter == "on" ? 1 : 0;
  }
  Figure figure(set, options);
  const double dt = 1.0 / a.fps;
  const double start = samples.empty() ? 0 : samples.front().t;
  const double end = samples.empty() ? 0 : samples.back().t - start;
  const double frame_count = std::ceil((end + kSettleTime) * a.fps);
  check_replay_size(frame_count, set.skeleton.joint_count(), !a.output.empty() || !a.log.empty());
  const int frames = int(frame_count);
  Clip motion;
  motion.name = "penmime run";
  motion.skeleton = set.skeleton;
  motion.frame_time = dt;
  if (!a.output.empty()) motion.allocate(frames, false);
  std::string log;
  size_t next = 0;
  for (int k = 0; k < frames; ++k) {
    const double now = start + (k + 1) * dt;
    const size_t first = next;
    while (next < samples.size() && samples[next].t <= now) ++next;
    figure.update(dt, std::span(samples).subspan(first, next - first));
    if (!a.log.empty()) {
      for (const MotionEvent& e : figure.events()) log += json_text(event_line(e)) + "\n";
      log += json_text(frame_line(figure)) + "\n";
    }
    if (!a.output.empty()) record_frame(figure, motion, k);
  }
  if (!a.log.empty()) write_file_atomically(a.log, log);
  if (ext == ".bvh") write_bvh(motion, a.output);
  if (ext == ".glb") write_glb(motion, a.output);
  const PenInputCounts& c = figure.input_counts();
  std::printf("replayed %zu samples over %d frames at %g fps", samples.size(), frames, a.fps);
  const uint64_t dropped = c.out_of_order + c.duplicate + c.non_finite + c.out_of_bounds;
  if (dropped) std::printf(" (%llu samples dropped)", static_cast<unsigned long long>(dropped));
  std::printf("\n");
  return 0;
}

}  // namespace

void add_run_command(CLI::App& app, CommandBody& body) {
  auto a = std::make_shared<RunArgs>();
  CLI::App* cmd = app.add_subcommand("run", "replay a pen trace through a figure");
  cmd->add_option("PKG", a->package, "a .pmpkg runtime package")->required();
  cmd->add_option("--pen", a->pen, "the .pen.csv trace")->required();
  cmd->add_option("--mode", a->mode,
                  "pen mode: relative (the pen's motion moves the figure, the default) or "
                  "absolute (the figure goes to the floor point under the pen's tip, along "
                  "the trail it draws); the barrel button toggles it")
      ->check(CLI::IsMember({"relative", "absolute"}));
  cmd->add_option("--metres-per-mm", a->absolute.metres_per_mm,
                  "absolute mode: floor metres per tablet mm (default 0.02)")
      ->check(finite_range(0.001, 1));
  cmd->add_option("--start-on-tablet", a->start_on_tablet,
                  "absolute mode: the tablet point X,Y (mm) over the figure's start "
                  "(default 108,67.5, the centre of a 216 x 135 mm tablet)")
      ->delimiter(',')
      ->expected(2)
      ->check(finite_range(-10000, 10000));
  cmd->add_option("--intent-filter", a->intent_filter,
                  "on: ignore the small tilt and light pressure new users make unawares; "
                  "off: as the paper (default: the package's config intent_filter)")
      ->check(CLI::IsMember({"on", "off"}));
  cmd->add_option("--fps", a->fps, "animation frames per second")->check(finite_range(1, 1000));
  cmd->add_option("--max-duration", a->max_duration,
                  "refuse a trace longer than this, in seconds (default 3600)")
      ->check(finite_range(0, 1e6));
  cmd->add_option("--log", a->log, "write one JSON line per frame (DESIGN §8)")->check(kOutputPath);
  cmd->add_option("-o,--output", a->output, "write the motion as .bvh or .glb")->check(kOutputPath);
  cmd->callback([a, &body] { body = [a] { return run(*a); }; });
}

}  // namespace penmime::cli
