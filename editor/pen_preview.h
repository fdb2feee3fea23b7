#pragma once
// The pen preview (DESIGN §9): the open set assembled into a runtime
// MotionSet, a Figure driven by pen samples over it, the recent history of
// its parameters and blend weights for the plots, and the recording of a
// performance. No window or widget code: tests run it without a display.

#include <memory>
#include <optional>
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
  size_t taken() const { return next_; }  // how many samples were handed over

 private:
  std::vector<PenSample> samples_;
  size_t next_ = 0;
};

// Performance time counts frames of kPerformanceFps: the exported motion, the
// scrubbed preview and the trim markers step the figure alike, so the pose at
// a frame is the same in all three.
inline constexpr double kPerformanceFps = 60;

// Frames of a performance, first and last included; frame k is the figure
// after k steps from a fresh one.
struct FrameRange {
  int first = 0, last = 0;
};

// The frames of the motion `samples` make: theirs and the second after them
// in which the figure comes to rest.
int performance_frames(std::span<const PenSample> samples);

// A figure replaying a performance at fixed steps of 1 / kPerformanceFps.
class PerformanceStepper {
 public:
  explicit PerformanceStepper(std::span<const PenSample> samples)
      : replay_(std::vector<PenSample>(samples.begin(), samples.end())) {}
  // Advances `figure` by one frame with the samples due in it.
  void step(Figure& figure);
  int frame() const { return frame_; }
  size_t samples_taken() const { return replay_.taken(); }

 private:
  TraceReplay replay_;
  int frame_ = 0;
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
  // The "Beginner" preset: the intent filter on (intent_filter.h) over the
  // set's own config, for this figure, its scrubbing and its exports.
  void set_beginner(bool on);
  bool beginner() const { return beginner_; }
  // Relative or absolute pen mode (the viewport's M key; a tablet's barrel
  // button toggles it too). A new figure keeps the mode; a performance
  // replays in the mode its recording began in.
  void set_pen_mode(PenMode mode);
  PenMode pen_mode() const { return figure_ ? figure_->pen().mode : mode_; }
  PenMode performance_mode() const { return performance_mode_; }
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
  // A new performance, untrimmed.
  void set_performance(std::vector<PenSample> samples);
  int performance_frames() const { return penmime::editor::performance_frames(performance_); }
  // The part of the performance exported and looped.
  const FrameRange& trim() const { return trim_; }
  // Clamped into the performance, at least one frame long.
  void set_trim(FrameRange range);
  // Shows the figure at `frame` of the performance: stepped on from the last
  // seek when that is earlier, re-simulated from the start otherwise (the
  // runtime is deterministic). Returns the samples it fed the figure.
  std::span<const PenSample> seek(int frame);

 private:
  void sample_history();
  void record_history();  // the samples due up to the figure's time

  int revision_ = -1;
  std::unique_ptr<MotionSet> set_;
  bool beginner_ = false;
  PenMode mode_ = PenMode::relative, performance_mode_ = PenMode::relative;
  float set_intent_filter_ = 0;  // the set's own config intent_filter
  std::unique_ptr<Figure> figure_;
  std::string error_;
  std::vector<History> parameter_history_;
  std::vector<std::vector<History>> weight_history_;  // by module, as in set_->modules
  double next_history_time_ = 0;
  bool recording_ = false;
  std::vector<PenSample> performance_;
  FrameRange trim_;
  std::optional<PerformanceStepper> stepper_;  // of the last seek, while the figure is its own
};

// The motion a figure makes under `samples` replayed from the origin, as
// frames `range` of it at kPerformanceFps. The figure runs from the
// performance's start, so the first frame is the pose the performance had at
// range.first; frames 1 to performance_frames are what `penmime run -o`
// writes for the same trace (frame 0 is the figure before the first step).
// Local transforms come from the figure's world ones, so the clip is exactly
// what the figure showed.
Clip performance_motion(const MotionSet& set, std::span<const PenSample> samples, FrameRange range,
                        PenMode mode = PenMode::relative);

// The samples of `samples` within frames `range`, times from 0 at the first
// of them: the trimmed performance as a trace.
std::vector<PenSample> trim_trace(std::span<const PenSample> samples, FrameRange range);

}  // namespace penmime::editor
