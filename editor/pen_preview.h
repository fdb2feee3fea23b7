#pragma once
// The pen preview (DESIGN §9): the open set assembled into a runtime
// MotionSet, a Figure driven by pen samples over it, the recent history of
// its parameters and blend weights for the plots, and the recording of a
// performance. No window or widget code: tests run it without a display.

#include <memory>
#include <span>
#include <string>
#include <vector>

#include "document.h"
#include "penmime/figure.h"

namespace penmime::editor {

// The last few seconds of a value, sampled at a fixed rate of figure time.
struct History {
  static constexpr double kRate = 30;  // samples per second
  static constexpr int kLength = 150;  // 5 s
  std::vector<float> values = std::vector<float>(kLength, 0.0f);
  int next = 0;  // ring position of the oldest sample (ImGui's values_offset)

  void push(float value) {
    values[next] = value;
    next = (next + 1) % kLength;
  }
};

// Samples of a trace handed over as the clock passes them.
class TraceReplay {
 public:
  TraceReplay() = default;
  explicit TraceReplay(std::vector<PenSample> samples) : samples_(std::move(samples)) {}
  // The samples at or before `elapsed` seconds since the replay started.
  std::span<const PenSample> take(double elapsed);
  bool finished() const { return next_ == samples_.size(); }
  double duration() const;

 private:
  std::vector<PenSample> samples_;
  size_t next_ = 0;
};

class PenPreview {
 public:
  // Assembles the runtime set from `document` when its revision changed since
  // the last call; returns whether a figure is ready. A set that cannot be
  // assembled leaves no figure and says why in error().
  bool sync(Document& document);
  // A new figure at the origin, standing (the histories start again).
  void restart();
  // Advances the figure by `dt` with the samples that arrived meanwhile; while
  // recording, they are kept.
  void update(double dt, std::span<const PenSample> samples);
  // Advances the figure by `dt` in `module` at `parameters` (the parameter-space
  // plot drives it), the pen left out.
  void drive(double dt, ModuleKind module, const ParameterValues& parameters);

  const Figure* figure() const { return figure_.get(); }
  const MotionSet* motion_set() const { return set_.get(); }
  const std::string& error() const { return error_; }

  // Per parameter (Parameter order).
  const std::vector<History>& parameter_history() const { return parameter_history_; }
  // Per example of module `kind` (0 while another module played); empty without it.
  std::span<const History> weight_history(ModuleKind kind) const;

  void start_recording();
  void stop_recording();
  bool recording() const { return recording_; }
  // The last recording, times from 0 at its first sample.
  const std::vector<PenSample>& performance() const { return performance_; }
  void set_performance(std::vector<PenSample> samples) { performance_ = std::move(samples); }

 private:
  void sample_history();
  void record_history();  // the samples due up to the figure's time

  int revision_ = -1;
  std::unique_ptr<MotionSet> set_;
  std::unique_ptr<Figure> figure_;
  std::string error_;
  std::vector<History> parameter_history_;
  std::vector<std::vector<History>> weight_history_;  // by module, as in set_->modules
  double next_history_time_ = 0;
  bool recording_ = false;
  std::vector<PenSample> performance_;
};

// The motion a figure makes under `samples` replayed at `fps` from the
// origin, and one more second to come to rest: what `penmime run -o` writes
// for the same trace. Local transforms come from the figure's world ones, so
// the clip is exactly what the figure showed.
Clip performance_motion(const MotionSet& set, std::span<const PenSample> samples, double fps);

}  // namespace penmime::editor
