// The pen interface module (DESIGN §7): Eq. 1 as the paper writes it, the two
// pressure filters, the pen-to-figure mapping of §2, the transition rules and
// what it does with bad input; and the pen trace reader.

#include <gtest/gtest.h>

#include <cmath>
#include <functional>

#include "penmime/pen_interface.h"
#include "penmime/pen_trace.h"

namespace penmime {
namespace {

constexpr double kDt = 1.0 / kPenTickRate;

TEST(PenFilter, StepResponseIsOneMinusPointNineToTheN) {
  // x jumps from 0 to 1: steps d_n = 0.9 d_{n-1} + 0.1 (x_n - x_{n-1}) give y_n = 1 - 0.9^n.
  PenFilter f;
  f.reset(0);
  for (int n = 1; n <= 40; ++n) EXPECT_NEAR(f.step(1), 1 - std::pow(0.9, n), 1e-5) << n;
}

TEST(PenFilter, RampResponseLagsNineSteps) {
  // x_n = v n: d_n = v (1 - 0.9^n), so y_n = v (n - 9 (1 - 0.9^n)); the velocity reaches v.
  PenFilter f;
  f.reset(0);
  const float v = 2.5f;
  for (int n = 1; n <= 60; ++n) {
    const float y = f.step(v * n);
    EXPECT_NEAR(y, v * (n - 9 * (1 - std::pow(0.9, n))), 1e-3) << n;
  }
  EXPECT_NEAR(f.last_step(), v, 0.01);
}

// A pen stroke sampled at 200 Hz.
struct Stroke {
  std::vector<PenSample> samples;
  double t = 0;
  PenSample pen{0, 100, 100, 0, 0, 0, 0, true};

  // Moves with velocity (vx, vy) mm/s and pressure for `seconds`.
  Stroke& move(float vx, float vy, double seconds, float pressure = 0) {
    for (double end = t + seconds; t < end; t += 0.005) {
      pen.t = t;
      pen.x += vx * 0.005f;
      pen.y += vy * 0.005f;
      pen.pressure = pressure;
      pen.buttons = pressure > 0;
      samples.push_back(pen);
    }
    return *this;
  }
  Stroke& hold(double seconds, float pressure = 0) { return move(0, 0, seconds, pressure); }
};

// Feeds a stroke to an interface tick by tick, with the figure at the
// origin facing +Z doing `current_at(now)`; returns the intents after each frame.
std::vector<PenIntent> replay_doing(const Stroke& s,
                                    const std::function<ModuleKind(double)>& current_at,
                                    const InterfaceConfig& config = {}) {
  PenInterface pen(config);
  std::vector<PenIntent> out;
  size_t next = 0;
  for (double now = 0; now <= s.t + 0.5; now += kDt) {
    const size_t first = next;
    while (next < s.samples.size() && s.samples[next].t <= now) ++next;
    pen.push(std::span(s.samples).subspan(first, next - first));
    out.push_back(pen.update(now, CharacterFrame{}, current_at(now)));
  }
  return out;
}

std::vector<PenIntent> replay(const Stroke& s, const InterfaceConfig& config = {},
                              ModuleKind current = ModuleKind::standing) {
  return replay_doing(
      s, [current](double) { return current; }, config);
}

// The figure walking until `walks_until`, standing after.
std::vector<PenIntent> replay_walking_until(const Stroke& s, double walks_until) {
  return replay_doing(s, [walks_until](double now) {
    return now < walks_until ? ModuleKind::locomotion : ModuleKind::standing;
  });
}

TEST(PenInterface, StrokeAwayFromTheUserWalksForwardAtTheGain) {
  Stroke s;
  s.hold(0.2).move(0, -65, 2.0);  // 65 mm/s away from the user
  const std::vector<PenIntent> r = replay(s);
  const PenIntent& mid = r[int(1.8 / kDt)];
  EXPECT_EQ(mid.module, ModuleKind::locomotion);
  EXPECT_NEAR(mid.parameters[int(Parameter::speed)], 1.3f, 0.02f);  // 0.02 m/s per mm/s
  EXPECT_NEAR(mid.pen_direction_world.y(), 1.0f, 1e-3f);            // world +Z
  EXPECT_NEAR(mid.parameters[int(Parameter::angle)], 0.0f, 0.5f);
  EXPECT_EQ(r.back().module, ModuleKind::standing);  // the stroke ended: stand
}

TEST(PenInterface, SidewaysAndBackwardStrokesFromStandingStep) {
  struct Case {
    float vx, vy;
    ModuleKind expected;
    float angle;
  };
  // Pen right (+x) is world -X: the figure's right (it faces +Z, its left is +X).
  for (const Case& c :
       {Case{60, 0, ModuleKind::step_right, -90}, Case{-60, 0, ModuleKind::step_left, 90},
        Case{0, 60, ModuleKind::step_back, 180}}) {
    Stroke s;
    s.hold(0.2).move(c.vx, c.vy, 1.0);
    const PenIntent mid = replay(s)[int(1.0 / kDt)];
    EXPECT_EQ(mid.module, c.expected) << c.vx << "," << c.vy;
    EXPECT_NEAR(std::abs(mid.parameters[int(Parameter::angle)]), std::abs(c.angle), 1.0f);
  }
}

TEST(PenInterface, SlightForwardThenSidewaysTurns) {
  Stroke s;
  s.hold(0.2).move(0, -5, 0.4).move(-60, 0, 0.6);  // a slight push away, then to the left
  const std::vector<PenIntent> r = replay(s);
  EXPECT_EQ(r[int(0.9 / kDt)].module, ModuleKind::turn_left);
}

TEST(PenInterface, StrokeAgainstTheFacingWhileWalkingTurnsAround) {
  Stroke s;
  s.hold(0.2).move(0, 65, 1.0);  // toward the user: opposite to the facing
  EXPECT_EQ(replay(s, {}, ModuleKind::locomotion)[int(1.0 / kDt)].module, ModuleKind::turn_left);
}

TEST(PenInterface, ThePenComingToRestStopsTheWalkWithinATenthOfASecond) {
  Stroke s;
  s.hold(0.2).move(0, -65, 1.0).hold(1.0);  // the pen stops at 1.2 s
  const std::vector<PenIntent> r = replay(s, {}, ModuleKind::locomotion);
  int k = int(1.2 / kDt);
  while (k < int(r.size()) && r[k].module == ModuleKind::locomotion) ++k;
  ASSERT_LT(k, int(r.size()));
  EXPECT_LE(k * kDt - 1.2, 0.12);
  // The filtered speed alone would still be walking: it falls 0.9 a tick.
  EXPECT_GT(r[k].pen_speed, InterfaceConfig{}.move_threshold);
}

TEST(PenInterface, ReversalTheFigureStoppedInTurnsAroundInsteadOfSteppingBack) {
  Stroke s;
  s.hold(0.2).move(0, -65, 1.0).move(0, 65, 1.0);  // away, then straight back
  // The figure stopped as the pen reversed; moments later the pen goes back.
  const std::vector<PenIntent> r = replay_walking_until(s, 1.2);
  for (double t : {1.4, 1.6}) {
    const ModuleKind m = r[int(t / kDt)].module;
    EXPECT_TRUE(m == ModuleKind::turn_left || m == ModuleKind::turn_right) << t << ": " << int(m);
  }
  // Long after walking, the same stroke backward steps back.
  EXPECT_EQ(replay_walking_until(s, 0.5)[int(1.6 / kDt)].module, ModuleKind::step_back);
}

TEST(PenInterface, ATurnAroundAimsWhereThePenGoesWhenTheTurnStarts) {
  Stroke s;
  s.hold(0.2).move(0, -65, 1.0).move(0, 65, 1.0);
  // The figure goes on walking (the turn never starts): the target the turn
  // would start with swings round with the filtered direction to the pen's way.
  const std::vector<PenIntent> r = replay(s, {}, ModuleKind::locomotion);
  const PenIntent& later = r[int(2.0 / kDt)];
  ASSERT_TRUE(later.module == ModuleKind::turn_left || later.module == ModuleKind::turn_right);
  EXPECT_NEAR(std::abs(later.parameters[int(Parameter::angle)]), 180.0f, 3.0f);
}

TEST(PenInterface, SlowPressDucksWithoutJumpingQuickPressReleaseJumps) {
  InterfaceConfig config;
  Stroke slow;
  slow.hold(0.2);
  for (int k = 1; k <= 100; ++k) slow.hold(0.01, 0.8f * k / 100);  // 1 s press
  slow.hold(1.0, 0.8f);
  for (int k = 99; k >= 0; --k) slow.hold(0.01, 0.8f * k / 100);  // 1 s release
  const std::vector<PenIntent> a = replay(slow, config);
  EXPECT_NEAR(a[int(2.1 / kDt)].parameters[int(Parameter::duck)], config.duck_gain * 0.8f, 0.02f);
  for (const PenIntent& i : a) EXPECT_FALSE(i.jump);

  Stroke quick;
  quick.hold(0.2).hold(0.12, 0.8f).hold(0.5);
  const std::vector<PenIntent> b = replay(quick, config);
  int jumps = 0;
  float duck = 0, height = 0;
  for (const PenIntent& i : b) {
    jumps += i.jump;
    if (i.jump) height = i.jump_height;
    duck = std::max(duck, i.parameters[int(Parameter::duck)]);
  }
  // One request, at the release (issue 18: the engine alone queues it), its
  // height from the peak pressure.
  EXPECT_EQ(jumps, 1);
  EXPECT_NEAR(height, config.jump_gain * 0.8f, 1e-4f);
  // Little duck: a 0.12 s press takes the non-responsive filter (alpha 0.1 per
  // 1/60 s tick) to 1 - 0.9^7 = 52% of the pressure, against 100% when held.
  EXPECT_NEAR(duck, config.duck_gain * 0.8f * (1 - std::pow(0.9f, 7)), 0.01f);
}

TEST(PenInterface, PenTiltLeansTheFigure) {
  Stroke s;
  s.pen.tilt_x = 20;   // top leaning right
  s.pen.tilt_y = -30;  // top leaning away from the user: forward
  s.hold(0.5);
  const PenIntent i = replay(s)[int(0.4 / kDt)];
  EXPECT_NEAR(i.parameters[int(Parameter::tilt)], 20, 1e-3);          // > 0: to the figure's right
  EXPECT_NEAR(i.parameters[int(Parameter::bend_stretch)], 30, 1e-3);  // > 0: bends forward
}

TEST(PenInterface, BadSamplesAreCountedAndNeverReachTheParameters) {
  PenInterface pen({});
  const float nan = std::nanf("");
  const std::vector<PenSample> samples = {
      {0.00, 100, 100, 0, 0, 0, 0, true},  {0.01, 101, 100, 0, 0, 0, 0, true},
      {0.01, 150, 100, 0, 0, 0, 0, true},  // duplicate time
      {0.005, 90, 100, 0, 0, 0, 0, true},  // out of order
      {0.02, nan, 100, 0, 0, 0, 0, true},  {0.03, 102, INFINITY, 0, 0, 0, 0, true},
      {0.04, 1e9f, 100, 0, 0, 0, 0, true}, {0.05, 103, 100, 7, 0, 0, 0, true},
      {0.06, 104, 100, 0, 0, 0, 0, true}};
  pen.push(samples);
  for (double now = 0; now < 1; now += kDt) {
    const PenIntent& i = pen.update(now, CharacterFrame{}, ModuleKind::standing);
    for (float p : i.parameters) ASSERT_TRUE(std::isfinite(p));
    ASSERT_TRUE(std::isfinite(i.pen_speed));
  }
  const PenInputCounts& c = pen.counts();
  EXPECT_EQ(c.accepted, 3u);
  EXPECT_EQ(c.duplicate, 1u);
  EXPECT_EQ(c.out_of_order, 1u);
  EXPECT_EQ(c.non_finite, 2u);
  EXPECT_EQ(c.out_of_bounds, 2u);
  EXPECT_EQ(pen.intent().module, ModuleKind::standing);
}

TEST(PenInterface, PenLeavingRangeStops) {
  Stroke s;
  s.hold(0.2).move(0, -65, 1.0);
  s.pen.in_range = false;
  s.move(0, -65, 1.0);
  const std::vector<PenIntent> r = replay(s);
  EXPECT_EQ(r[int(1.0 / kDt)].module, ModuleKind::locomotion);
  EXPECT_EQ(r[int(1.6 / kDt)].module, ModuleKind::standing);
  EXPECT_EQ(r[int(1.6 / kDt)].parameters[int(Parameter::speed)], 0);
}

TEST(PenTrace, ReadsWhatItWrites) {
  const std::vector<PenSample> samples = {{0, 112, 74, 0, 0, 0, 0, true},
                                          {0.005, 112.5f, 73, 0.25f, 10, -5, 1, true}};
  const PenTraceResult r = parse_pen_trace(format_pen_trace(samples), "x.pen.csv");
  ASSERT_TRUE(r) << r.error;
  ASSERT_EQ(r.samples.size(), 2u);
  EXPECT_FLOAT_EQ(r.samples[1].x, 112.5f);
  EXPECT_FLOAT_EQ(r.samples[1].pressure, 0.25f);
  EXPECT_EQ(r.samples[1].buttons, 1u);
  EXPECT_TRUE(r.samples[1].in_range);
}

TEST(PenTrace, MalformedLinesNameFileAndLine) {
  const std::string head = "# penmime pen trace 1\nt,x,y,pressure,tilt_x,tilt_y,buttons,in_range\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"",
       "x.pen.csv:1: not a pen trace: no header 't,x,y,pressure,tilt_x,tilt_y,buttons,in_range'"},
      {"t,x,y\n",
       "x.pen.csv:1: expected the header 't,x,y,pressure,tilt_x,tilt_y,buttons,in_range'"},
      {head + "0,1,2,0,0,0,0\n",
       "x.pen.csv:3: 7 columns, expected 8 (t,x,y,pressure,tilt_x,tilt_y,buttons,in_range)"},
      {head + "0,1,2,0,0,0,0,1,9\n", "x.pen.csv:3: more than 8 columns"},
      {head + "0,one,2,0,0,0,0,1\n", "x.pen.csv:3: x is not a number: 'one'"},
      {head + "0,nan,2,0,0,0,0,1\n", "x.pen.csv:3: x is not finite: 'nan'"},
      // A NUL is shown, not where the line ends (adversarial pass 6).
      {head + std::string("0,1,1,0,0\0"
                          "0,0,0,1\n",
                          18),
       "x.pen.csv:3: tilt_x is not a number: '0\\x000'"},
      // Found by fuzz_pen_trace: finite as a double, infinite as the float it is stored in.
      {head + "0,1e39,2,0,0,0,0,1\n", "x.pen.csv:3: x is out of range: '1e39'"},
      {head + "0,1,2,1.5,0,0,0,1\n", "x.pen.csv:3: pressure must be 0..1"},
      {head + "0,1,2,0,95,0,0,1\n", "x.pen.csv:3: tilt must be within ±90 degrees"},
      {head + "0,1,2,0,0,0,0,2\n", "x.pen.csv:3: in_range must be 0 or 1"},
      {head + "1,1,2,0,0,0,0,1\n0.5,1,2,0,0,0,0,1\n",
       "x.pen.csv:4: t decreases (0.500000 after 1.000000)"},
  };
  for (const auto& [text, error] : cases) {
    const PenTraceResult r = parse_pen_trace(text, "x.pen.csv");
    EXPECT_FALSE(r);
    EXPECT_EQ(r.error, error);
    EXPECT_TRUE(r.samples.empty());
  }
}

}  // namespace
}  // namespace penmime
