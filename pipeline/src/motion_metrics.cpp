#include "penmime/pipeline/motion_metrics.h"

#include <cmath>

#include "motion_metrics_parts.h"
#include "penmime/figure.h"
#include "penmime/pipeline/leave_one_out.h"

namespace penmime {
namespace {

using metrics::RunRecorder;
using metrics::ShownFrame;

constexpr double kStageTimeout = 10;  // s: a stage whose module never comes ends anyway
constexpr double kSettleTime = 1.0;   // s after a trace's last sample, as `penmime run`

ShownFrame shown_frame(const MotionEngine& e) {
  return {e.time(),
          e.world_transforms(),
          &e.local_pose(),
          e.character_frame(),
          e.module(),
          e.weights(),
          e.contacts(),
          e.events(),
          e.parameters()[static_cast<int>(Parameter::speed)]};
}

ShownFrame shown_frame(const Figure& f) {
  return {f.time(),
          f.world_transforms(),
          &f.pose(),
          f.character_frame(),
          f.module(),
          f.weights(),
          f.contacts(),
          f.events(),
          f.parameters()[static_cast<int>(Parameter::speed)]};
}

// The shadows of the shown figure (motion_metrics_parts.h: RunRecorder).
struct Shadows {
  MotionEngine loose, unfaded;

  static EngineOptions loose_options() {
    EngineOptions o;
    o.foot_constraints = false;
    return o;
  }
  static EngineOptions unfaded_options() {
    EngineOptions o = loose_options();
    o.transition_time = 0;
    return o;
  }
  explicit Shadows(const MotionSet& set)
      : loose(set, loose_options()), unfaded(set, unfaded_options()) {}

  void advance(ModuleKind wanted, const ParameterValues& parameters, float dt,
               const PenIntent* pen = nullptr) {
    for (MotionEngine* e : {&loose, &unfaded}) {
      e->request(wanted);
      if (pen && pen->jump) e->request_jump(pen->jump_height);
      e->set_parameters(parameters);
      e->advance(dt);
    }
  }
};

}  // namespace

RunMeasures measure_sweep(const MotionSet& set) {
  const EngineOptions options;
  MotionEngine shown(set, options);
  Shadows shadows(set);
  RunRecorder recorder(set, options.transition_time);
  const float dt = static_cast<float>(1 / kMetricsFps);
  for (const metrics::SweepStage& stage : metrics::sweep_stages(set)) {
    int cycles = 0;
    bool entered = false;
    for (double elapsed = 0; elapsed < kStageTimeout; elapsed += dt) {
      if (elapsed >= stage.seconds && cycles >= stage.cycles) break;
      const ModuleKind before = shown.module();
      const double request_time = shown.time();
      const float phase = shown.phase();
      shown.request(stage.module);
      shown.set_parameters(stage.parameters);
      shown.advance(dt);
      shadows.advance(stage.module, stage.parameters, dt);
      recorder.frame(stage.module, before, request_time, shown_frame(shown), shadows.loose,
                     shadows.unfaded);
      if (shown.module() == stage.module) {
        if (entered && shown.phase() < phase - 0.5f) ++cycles;
        entered = true;
      } else if (entered && is_jump(stage.module)) {
        cycles = stage.cycles;  // the jump has handed over: its one cycle is done
      }
    }
  }
  return recorder.finish();
}

RunMeasures measure_pen_trace(const MotionSet& set, std::span<const PenSample> trace) {
  Figure figure(set);
  Shadows shadows(set);
  RunRecorder recorder(set, EngineOptions{}.transition_time);
  const double dt = 1 / kMetricsFps;
  const double start = trace.empty() ? 0 : trace.front().t;
  const double end = trace.empty() ? 0 : trace.back().t - start;
  const int frames = static_cast<int>(std::ceil((end + kSettleTime) * kMetricsFps));
  size_t next = 0;
  for (int k = 0; k < frames; ++k) {
    const double now = start + (k + 1) * dt;
    const size_t first = next;
    while (next < trace.size() && trace[next].t <= now) ++next;
    const ModuleKind before = figure.module();
    const double request_time = figure.time();
    figure.update(dt, trace.subspan(first, next - first));
    // The shadows take what the figure's pen interface asked of its engine.
    const PenIntent& intent = figure.pen();
    shadows.advance(intent.module, intent.parameters, static_cast<float>(dt), &intent);
    recorder.frame(intent.module, before, request_time, shown_frame(figure), shadows.loose,
                   shadows.unfaded);
  }
  return recorder.finish();
}

std::vector<ModuleBlendError> leave_one_out_by_module(const MotionSet& set) {
  std::vector<ModuleBlendError> out;
  for (const Module& m : set.modules) {
    const std::vector<double> errors =
        leave_one_out_errors(m, set.skeleton, set.pelvis, set.facing_in_pelvis);
    double sum = 0;
    int n = 0;
    for (double e : errors)
      if (std::isfinite(e)) {
        sum += e;
        ++n;
      }
    out.push_back({m.kind, n ? sum / n : NAN});
  }
  return out;
}

MotionMetrics measure_motion(const MotionSet& set, std::span<const PenSample> trace) {
  MotionMetrics m;
  m.run = trace.empty() ? measure_sweep(set) : measure_pen_trace(set, trace);
  m.tracking = measure_tracking(set, TrackingPosture::examples);
  m.tracking_zero_posture = measure_tracking(set, TrackingPosture::zero);
  m.leave_one_out = leave_one_out_by_module(set);
  return m;
}

}  // namespace penmime
