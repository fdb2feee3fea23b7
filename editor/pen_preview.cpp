#include "pen_preview.h"

#include <algorithm>
#include <cmath>
#include <optional>

#include "penmime/pipeline/figure_recording.h"
#include "penmime/pipeline/set_assembly.h"

namespace penmime::editor {
namespace {

constexpr double kSettleTime = 1.0;  // s replayed after the last sample: the figure comes to rest

}  // namespace

std::span<const PenSample> TraceReplay::take(double elapsed) {
  if (samples_.empty()) return {};
  const size_t first = next_;
  const double until = samples_.front().t + elapsed;
  while (next_ < samples_.size() && samples_[next_].t <= until) ++next_;
  return std::span(samples_).subspan(first, next_ - first);
}

int performance_frames(std::span<const PenSample> samples) {
  const double duration = samples.empty() ? 0 : samples.back().t - samples.front().t;
  return std::max(1, int(std::ceil((duration + kSettleTime) * kPerformanceFps)));
}

void PerformanceStepper::step(Figure& figure) {
  ++frame_;
  figure.update(1 / kPerformanceFps, replay_.take(frame_ / kPerformanceFps));
}

bool PenPreview::sync(Document& document) {
  if (document.revision() == revision_) return figure_ != nullptr;
  revision_ = document.revision();
  // An edit rebuilds the set and the figure; the new one carries on where the old one stood.
  std::optional<CharacterFrame> at;
  if (figure_) at = figure_->character_frame();
  figure_.reset();
  set_.reset();
  error_.clear();
  try {
    set_ = std::make_unique<MotionSet>(assemble_motion_set(document.set(), 0));
    set_intent_filter_ = set_->config.intent_filter;
    if (beginner_) set_->config.intent_filter = 1;
    restart();
    if (at) figure_->place(*at);
  } catch (const std::exception& e) {
    figure_.reset();
    set_.reset();
    error_ = e.what();
  }
  return figure_ != nullptr;
}

void PenPreview::set_beginner(bool on) {
  beginner_ = on;
  if (!set_) return;
  set_->config.intent_filter = on ? 1 : set_intent_filter_;
  figure_->set_intent_filter(set_->config.intent_filter != 0);
  stepper_.reset();  // a scrub re-simulates with it
}

void PenPreview::set_pen_mode(PenMode mode) {
  mode_ = mode;
  if (figure_) figure_->set_pen_mode(mode);
}

void PenPreview::restart() {
  if (!set_) return;
  mode_ = pen_mode();
  figure_ = std::make_unique<Figure>(*set_);
  figure_->set_pen_mode(mode_);
  parameter_history_.assign(kParameterCount, History{});
  weight_history_.clear();
  for (const Module& m : set_->modules) weight_history_.emplace_back(m.examples.size(), History{});
  next_history_time_ = 0;
  stepper_.reset();
}

void PenPreview::update(double dt, std::span<const PenSample> samples) {
  if (!figure_) return;
  stepper_.reset();
  figure_->update(dt, samples);
  if (recording_) performance_.insert(performance_.end(), samples.begin(), samples.end());
  record_history();
}

void PenPreview::drive(double dt, ModuleKind module, const ParameterValues& parameters) {
  if (!figure_) return;
  stepper_.reset();
  figure_->drive(dt, module, parameters);
  record_history();
}

void PenPreview::record_history() {
  while (next_history_time_ <= figure_->time()) {
    sample_history();
    next_history_time_ += 1 / History::kRate;
  }
}

void PenPreview::sample_history() {
  const ParameterValues& p = figure_->parameters();
  for (int k = 0; k < kParameterCount; ++k) parameter_history_[k].push(p[k]);
  const std::span<const float> w = figure_->weights();
  for (size_t m = 0; m < set_->modules.size(); ++m) {
    const bool current = set_->modules[m].kind == figure_->module();
    for (size_t e = 0; e < weight_history_[m].size(); ++e)
      weight_history_[m][e].push(current && e < w.size() ? w[e] : 0.0f);
  }
}

std::span<const History> PenPreview::weight_history(ModuleKind kind) const {
  if (!set_) return {};
  for (size_t m = 0; m < set_->modules.size(); ++m)
    if (set_->modules[m].kind == kind) return weight_history_[m];
  return {};
}

void PenPreview::start_recording() {
  set_performance({});
  recording_ = true;
}

void PenPreview::stop_recording() {
  recording_ = false;
  // A trace starts at 0 (as `penmime tablet record` writes them).
  std::vector<PenSample> samples = std::move(performance_);
  const double t0 = samples.empty() ? 0 : samples.front().t;
  for (PenSample& s : samples) s.t -= t0;
  const PenMode mode = performance_mode_;  // the mode it began in
  set_performance(std::move(samples));
  performance_mode_ = mode;
}

void PenPreview::set_performance(std::vector<PenSample> samples) {
  performance_ = std::move(samples);
  performance_mode_ = pen_mode();
  trim_ = {0, performance_frames()};
  stepper_.reset();
}

void PenPreview::set_trim(FrameRange range) {
  const int end = performance_frames();
  trim_.first = std::clamp(range.first, 0, end - 1);
  trim_.last = std::clamp(range.last, trim_.first + 1, end);
}

std::span<const PenSample> PenPreview::seek(int frame) {
  if (!figure_) return {};
  frame = std::clamp(frame, 0, performance_frames());
  if (!stepper_ || stepper_->frame() > frame) {
    restart();
    figure_->set_pen_mode(performance_mode_);
    stepper_.emplace(performance_);
  }
  const size_t from = stepper_->samples_taken();
  while (stepper_->frame() < frame) {
    stepper_->step(*figure_);
    record_history();
  }
  return std::span(performance_).subspan(from, stepper_->samples_taken() - from);
}

Clip performance_motion(const MotionSet& set, std::span<const PenSample> samples, FrameRange range,
                        PenMode mode) {
  Figure figure(set);
  figure.set_pen_mode(mode);
  PerformanceStepper stepper(samples);
  while (stepper.frame() < range.first) stepper.step(figure);
  Clip motion;
  motion.name = "penmime-editor performance";
  motion.skeleton = set.skeleton;
  motion.frame_time = 1 / kPerformanceFps;
  motion.allocate(std::max(1, range.last - range.first + 1), false);
  for (int k = 0; k < motion.frame_count; ++k) {
    if (k > 0) stepper.step(figure);
    record_frame(figure, motion, k);
  }
  return motion;
}

std::vector<PenSample> trim_trace(std::span<const PenSample> samples, FrameRange range) {
  std::vector<PenSample> out;
  if (samples.empty()) return out;
  // A sample stamped on the first or last frame is in, however its time rounded.
  constexpr double kSlack = 1e-9;
  const double t0 = samples.front().t, first = range.first / kPerformanceFps - kSlack,
               last = range.last / kPerformanceFps + kSlack;
  for (const PenSample& s : samples)
    if (s.t - t0 >= first && s.t - t0 <= last) out.push_back(s);
  const double shift = out.empty() ? 0 : out.front().t;
  for (PenSample& s : out) s.t -= shift;
  return out;
}

}  // namespace penmime::editor
