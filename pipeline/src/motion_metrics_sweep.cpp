// The stages of the built-in sweep (motion_metrics.h: measure_sweep), chosen
// from the set's own examples so that every request lies inside what they cover.

#include <algorithm>
#include <cmath>

#include "motion_metrics_parts.h"

namespace penmime::metrics {
namespace {

constexpr float kRest = 1.0f;  // s standing between moves

ParameterValues values(std::initializer_list<std::pair<Parameter, float>> list) {
  ParameterValues v{};
  for (const auto& [p, x] : list) v[static_cast<int>(p)] = x;
  return v;
}

float median_of(const Module* m, Parameter p, float otherwise) {
  const auto r = m ? parameter_range(*m, p) : std::nullopt;
  return r ? r->median : otherwise;
}

}  // namespace

std::optional<ParameterRange> parameter_range(const Module& module, Parameter p) {
  const auto it = std::find(module.parameters.begin(), module.parameters.end(), p);
  if (it == module.parameters.end() || module.examples.empty()) return std::nullopt;
  const size_t k = static_cast<size_t>(it - module.parameters.begin());
  std::vector<float> v;
  for (const Example& e : module.examples)
    if (k < e.parameters.size()) v.push_back(e.parameters[k]);
  if (v.empty()) return std::nullopt;
  std::sort(v.begin(), v.end());
  ParameterRange r;
  r.min = v.front();
  r.max = v.back();
  r.median = v[v.size() / 2];
  r.largest_magnitude = std::abs(r.min) > std::abs(r.max) ? r.min : r.max;
  return r;
}

std::vector<SweepStage> sweep_stages(const MotionSet& set) {
  using M = ModuleKind;
  using P = Parameter;
  std::vector<SweepStage> stages;
  const Module* standing = set.find(M::standing);
  const auto rest = [&] {
    if (standing) stages.push_back({M::standing, {}, kRest, 0});
  };

  rest();
  if (standing) {
    // Half of each posture dimension's furthest example, one at a time.
    for (P p : {P::tilt, P::bend_stretch, P::duck})
      if (const auto r = parameter_range(*standing, p); r && r->largest_magnitude != 0)
        stages.push_back({M::standing, values({{p, 0.5f * r->largest_magnitude}}), kRest, 0});
    rest();
  }

  if (const Module* loco = set.find(M::locomotion)) {
    const auto speed = parameter_range(*loco, P::speed);
    const auto turn = parameter_range(*loco, P::angle);
    const float slow = speed ? speed->median : 1.0f;
    const float fast = speed ? 0.5f * (speed->median + speed->max) : 1.0f;
    const float curve = turn ? 0.6f * std::max(std::abs(turn->min), std::abs(turn->max)) : 0.0f;
    stages.push_back({M::locomotion, values({{P::speed, slow}}), 0, 2});
    stages.push_back({M::locomotion, values({{P::speed, slow}, {P::angle, curve}}), 0, 2});
    stages.push_back({M::locomotion, values({{P::speed, slow}, {P::angle, -curve}}), 0, 2});
    stages.push_back({M::locomotion, values({{P::speed, fast}}), 0, 2});
    if (const Module* jump = set.find(M::jump)) {
      stages.push_back({M::jump,
                        values({{P::speed, median_of(jump, P::speed, slow)},
                                {P::height, median_of(jump, P::height, 0.2f)}}),
                        0, 1});
      stages.push_back({M::locomotion, values({{P::speed, slow}}), 0, 1});
    }
    rest();
  }

  for (M kind : {M::step_left, M::step_right, M::step_back, M::turn_left, M::turn_right})
    if (const Module* m = set.find(kind)) {
      stages.push_back({kind, values({{P::angle, median_of(m, P::angle, 0)}}), 0, 1});
      rest();
    }

  if (const Module* jump = set.find(M::standing_jump)) {
    stages.push_back(
        {M::standing_jump, values({{P::height, median_of(jump, P::height, 0.2f)}}), 0, 1});
    rest();
  }
  return stages;
}

}  // namespace penmime::metrics
