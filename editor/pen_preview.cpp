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

double TraceReplay::duration() const {
  return samples_.empty() ? 0 : samples_.back().t - samples_.front().t;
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
    restart();
    if (at) figure_->place(*at);
  } catch (const std::exception& e) {
    figure_.reset();
    set_.reset();
    error_ = e.what();
  }
  return figure_ != nullptr;
}

void PenPreview::restart() {
  if (!set_) return;
  figure_ = std::make_unique<Figure>(*set_);
  parameter_history_.assign(kParameterCount, History{});
  weight_history_.clear();
  for (const Module& m : set_->modules) weight_history_.emplace_back(m.examples.size(), History{});
  next_history_time_ = 0;
}

void PenPreview::update(double dt, std::span<const PenSample> samples) {
  if (!figure_) return;
  figure_->update(dt, samples);
  if (recording_) performance_.insert(performance_.end(), samples.begin(), samples.end());
  record_history();
}

void PenPreview::drive(double dt, ModuleKind module, const ParameterValues& parameters) {
  if (!figure_) return;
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
  performance_.clear();
  recording_ = true;
}

void PenPreview::stop_recording() {
  recording_ = false;
  // A trace starts at 0 (as `penmime tablet record` writes them).
  const double t0 = performance_.empty() ? 0 : performance_.front().t;
  for (PenSample& s : performance_) s.t -= t0;
}

Clip performance_motion(const MotionSet& set, std::span<const PenSample> samples, double fps) {
  Figure figure(set);
  const double dt = 1 / fps;
  TraceReplay replay(std::vector<PenSample>(samples.begin(), samples.end()));
  const int frames = std::max(1, int(std::ceil((replay.duration() + kSettleTime) * fps)));
  Clip motion;
  motion.name = "penmime-editor performance";
  motion.skeleton = set.skeleton;
  motion.frame_time = dt;
  motion.allocate(frames, false);
  for (int k = 0; k < frames; ++k) {
    figure.update(dt, replay.take((k + 1) * dt));
    record_frame(figure, motion, k);
  }
  return motion;
}

}  // namespace penmime::editor
