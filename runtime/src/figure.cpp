#include "penmime/figure.h"

#include <cmath>

namespace penmime {

Figure::Figure(const MotionSet& set, const FigureOptions& options)
    : set_(set),
      engine_(set, options.engine),
      pen_(options.config.value_or(set.config), options.absolute, steering_limits(set)) {}

void Figure::update(double dt, std::span<const PenSample> samples) {
  // Aligned on the first sample with a usable time: a NaN or infinite first
  // stamp would otherwise leave the clock unusable for good.
  if (!clock_offset_)
    for (const PenSample& s : samples)
      if (std::isfinite(s.t)) {
        clock_offset_ = s.t - time_;
        break;
      }
  pen_.push(samples);
  time_ += dt;
  const PenIntent& intent = pen_.update(time_ + clock_offset_.value_or(0),
                                        engine_.character_frame(), engine_.module(), exit_timing());
  // The engine starts a change at the module's next exit keyframe; a request
  // each frame keeps the latest wish queued (the current module cancels one).
  engine_.request(intent.module);
  if (intent.jump) engine_.request_jump(intent.jump_height);
  engine_.set_parameters(intent.parameters);
  engine_.advance(static_cast<float>(dt));
}

// Only the absolute mode's stops need it.
ExitTiming Figure::exit_timing() const {
  return pen_.mode() == PenMode::absolute ? engine_.exit_timing() : ExitTiming{};
}

void Figure::drive(double dt, ModuleKind module, const ParameterValues& parameters) {
  time_ += dt;
  engine_.request(module);
  engine_.set_parameters(parameters);
  engine_.advance(static_cast<float>(dt));
}

}  // namespace penmime
