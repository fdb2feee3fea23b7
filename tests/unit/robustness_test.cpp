// The runtime under hostile pen input (DESIGN §7: "NaN or absurd samples are
// dropped and counted, never propagated into the pose"): a million random
// samples with NaN, infinities, huge jumps, reversed time stamps, gaps of
// seconds and random update steps. The figure never produces a non-finite
// joint transform, never moves faster than its fastest example allows, and
// comes to rest once the input stops.

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <span>
#include <vector>

#include "penmime/figure.h"
#include "penmime/package.h"
#include "penmime/pen_interface.h"
#include "test_support.h"

namespace penmime {
namespace {

// The fastest example of the set: the largest speed parameter of any module
// that has one (the analysed mean ground speed of the example, m/s).
float fastest_example_speed(const MotionSet& set) {
  float fastest = 0;
  for (const Module& m : set.modules)
    for (size_t p = 0; p < m.parameters.size(); ++p)
      if (m.parameters[p] == Parameter::speed)
        for (const Example& e : m.examples) fastest = std::max(fastest, e.parameters[p]);
  return fastest;
}

// Samples as a broken device or a hostile caller might send them.
class HostilePen {
 public:
  explicit HostilePen(uint32_t seed) : random_(seed) {}

  PenSample next(double t) {
    PenSample s;
    s.t = t;
    // Mostly a pen wandering on the tablet, sometimes teleporting.
    x_ += normal_(random_) * 5;
    y_ += normal_(random_) * 5;
    if (chance(0.01)) x_ = uniform(-1e4, 1e4);
    if (chance(0.01)) y_ = uniform(-1e4, 1e4);
    s.x = float(x_);
    s.y = float(y_);
    s.pressure = float(uniform(0, 1));
    s.tilt_x = float(uniform(-90, 90));
    s.tilt_y = float(uniform(-90, 90));
    s.buttons = chance(0.5) ? 1 : 0;
    s.in_range = !chance(0.05);
    if (chance(0.02)) s.t -= uniform(0, 2);  // reversed time stamp
    if (chance(0.005)) s.t = chance(0.5) ? kNaN : kInf;
    if (chance(0.01)) field(s) = chance(0.3) ? kNaN : chance(0.5) ? kInf : -kInf;
    if (chance(0.005)) field(s) = float(uniform(-1, 1) * 1e30);
    if (chance(0.005)) s.pressure = float(uniform(-10, 10));
    return s;
  }

  bool chance(double p) { return std::uniform_real_distribution<double>(0, 1)(random_) < p; }
  double uniform(double a, double b) {
    return std::uniform_real_distribution<double>(a, b)(random_);
  }

 private:
  static constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  static constexpr float kInf = std::numeric_limits<float>::infinity();

  float& field(PenSample& s) {
    float* fields[] = {&s.x, &s.y, &s.pressure, &s.tilt_x, &s.tilt_y};
    return *fields[std::uniform_int_distribution<int>(0, 4)(random_)];
  }

  std::mt19937 random_;
  std::normal_distribution<double> normal_;
  double x_ = 150, y_ = 100;
};

bool all_finite(const Figure& figure) {
  for (const Eigen::Affine3f& m : figure.world_transforms())
    if (!m.matrix().allFinite()) return false;
  return true;
}

class Robustness : public ::testing::Test {
 protected:
  void SetUp() override {
    loaded_ = load_package_file(PENMIME_STUDIO_PACKAGE);
    ASSERT_TRUE(loaded_) << loaded_.error;
  }
  PackageLoadResult loaded_;
};

TEST_F(Robustness, AMillionHostileSamplesNeverBreakTheFigure) {
  const MotionSet& set = *loaded_.set;
  const float fastest = fastest_example_speed(set);
  ASSERT_GT(fastest, 0.5f);
  // 10% over the fastest example's mean speed: the ground speed within a
  // running cycle swings around its mean, and a blend at the edge of the
  // examples' hull may overshoot it a little.
  constexpr float kMargin = 1.1f;
  // Speed over windows of this length, so that the swing within one step and
  // the noise of tiny update steps do not count as speed.
  constexpr double kSpeedWindow = 0.25;

  Figure figure(set);
  HostilePen pen(20261215);
  constexpr int kSamples = 1'000'000, kPerUpdate = 10;
  std::vector<PenSample> batch(kPerUpdate);
  double device_time = 0;
  double window_time = 0;
  Eigen::Vector2f window_start = figure.character_frame().ground_position;
  float fastest_seen = 0;
  int non_finite_frames = 0, locomotion_frames = 0;
  for (int sent = 0; sent < kSamples; sent += kPerUpdate) {
    if (pen.chance(0.001)) {  // a gap of seconds: the figure goes on without samples
      const double gap = pen.uniform(1, 5);
      for (double waited = 0; waited < gap;) {
        const double step = pen.uniform(0, 0.1);
        figure.update(step);
        if (!all_finite(figure)) ++non_finite_frames;
        waited += step;
        window_time += step;
        device_time += step;
      }
    }
    const double dt = pen.uniform(0, 0.1);
    for (int k = 0; k < kPerUpdate; ++k)
      batch[k] = pen.next(device_time + dt * (k + 1) / kPerUpdate);
    device_time += dt;
    figure.update(dt, batch);
    if (!all_finite(figure)) ++non_finite_frames;
    if (figure.module() == ModuleKind::locomotion) ++locomotion_frames;
    window_time += dt;
    if (window_time >= kSpeedWindow) {
      const Eigen::Vector2f at = figure.character_frame().ground_position;
      fastest_seen = std::max(fastest_seen, float((at - window_start).norm() / window_time));
      window_start = at;
      window_time = 0;
    }
  }
  EXPECT_EQ(non_finite_frames, 0);
  EXPECT_GT(locomotion_frames, 0) << "the pen never moved the figure";
  RecordProperty("fastest_example_speed", std::to_string(fastest));
  RecordProperty("fastest_speed_seen", std::to_string(fastest_seen));
  EXPECT_LE(fastest_seen, fastest * kMargin) << "fastest example " << fastest << " m/s";
  const PenInputCounts& counts = figure.input_counts();
  EXPECT_GT(counts.non_finite, 0u);
  EXPECT_GT(counts.out_of_order, 0u);
  EXPECT_GT(counts.out_of_bounds, 0u);
  EXPECT_GT(counts.accepted, uint64_t(kSamples / 2));

  // The input stops: within a few seconds the figure stands still.
  constexpr double kFrame = 1 / 60.0;
  for (int frame = 0; frame < 4 * 60; ++frame) figure.update(kFrame);
  // At rest: it stays put for 6 s more. Not "no motion at all": a standing
  // example's idle sway moves the character frame a few centimetres and back.
  const Eigen::Vector2f rest = figure.character_frame().ground_position;
  float farthest = 0;
  for (int frame = 0; frame < 6 * 60; ++frame) {
    figure.update(kFrame);
    ASSERT_TRUE(all_finite(figure));
    farthest = std::max(farthest, (figure.character_frame().ground_position - rest).norm());
  }
  EXPECT_LT(farthest, 0.1f) << "still going 4 s after the input stopped, in "
                            << module_name(figure.module());
  EXPECT_EQ(figure.module(), ModuleKind::standing);
}

// A device whose very first time stamp is broken must not stop the figure's
// clock for good: it aligns on the first usable stamp instead.
TEST_F(Robustness, ABrokenFirstTimeStampDoesNotStopTheFigure) {
  Figure figure(*loaded_.set);
  constexpr double kFrame = 1.0 / 60;
  PenSample first;
  first.t = std::numeric_limits<double>::quiet_NaN();
  figure.update(kFrame, std::span(&first, 1));
  // Then a steady stroke, 60 mm/s, from a device clock at 1000 s.
  for (int frame = 1; frame < 4 * 60; ++frame) {
    PenSample s;
    s.t = 1000 + frame * kFrame;
    s.x = 150;
    s.y = float(200 - 60 * frame * kFrame);  // away from the user: walk forward
    s.pressure = 0.4f;
    s.buttons = 1;
    s.in_range = true;
    figure.update(kFrame, std::span(&s, 1));
  }
  EXPECT_EQ(figure.module(), ModuleKind::locomotion);
  EXPECT_GT(figure.character_frame().ground_position.norm(), 1.0f);
}

// A stroke of `seconds` at 60 mm/s away from the user, from device time `t0`.
void stroke(Figure& figure, double t0, double seconds) {
  constexpr double kFrame = 1.0 / 60;
  for (int frame = 0; frame < int(seconds * 60); ++frame) {
    PenSample s;
    s.t = t0 + frame * kFrame;
    s.x = 150;
    s.y = float(200 - 60 * frame * kFrame);
    s.pressure = 0.4f;
    s.in_range = true;
    figure.update(kFrame, std::span(&s, 1));
  }
}

// Issue 21 item 4: time stamps far apart, or so large that a tick no longer
// changes them (at 3e14 s, 1/60 s is below the double's resolution), cost at
// most a second of ticks per update: the call returns, the pen counts as gone
// across the gap and the figure rests. A stroke on a device clock that
// large still leaves a finite figure; up to 1e9 s it walks as at 0.
TEST_F(Robustness, GapsAndHugeTimeStampsCostBoundedWorkAndRest) {
  for (const double t : {1e5, 1e9, 3e14, 1e15}) {
    SCOPED_TRACE(t);
    PenInterface pen(loaded_.set->config);
    PenSample early;
    early.t = 0;
    early.pressure = 0.4f;
    early.in_range = true;
    pen.push(std::span(&early, 1));
    pen.update(t, CharacterFrame{}, ModuleKind::locomotion);
    EXPECT_FALSE(pen.intent().in_range);
    EXPECT_EQ(pen.intent().module, ModuleKind::standing);

    Figure figure(*loaded_.set);
    stroke(figure, t, 4);
    EXPECT_TRUE(all_finite(figure));
    if (t <= 1e9) EXPECT_EQ(figure.module(), ModuleKind::locomotion);
  }
}

}  // namespace
}  // namespace penmime
