// Absolute pen mode (issue 23 parts 1 and 2, DESIGN §7) on the studio set,
// judged on what the figure did: its pelvis's world position and its body's
// facing. A family of point targets (1-6 m in 8 directions) reached and
// faced as arrived; the drawn S-corridor of tests/traces/ followed, against
// relative mode on the same curve; hovering moving nothing; the barrel
// button and set_pen_mode switching modes.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <random>
#include <vector>

#include "penmime/character_frame.h"
#include "penmime/figure.h"
#include "penmime/motion_engine.h"
#include "penmime/package.h"
#include "penmime/pen_trace.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
constexpr double kFps = 60;
constexpr double kPi = std::numbers::pi;

const MotionSet& studio() {
  static const PackageLoadResult package = load_package_file(PENMIME_STUDIO_PACKAGE);
  EXPECT_TRUE(package) << package.error;
  return *package.set;
}

// What the figure did at one frame: its pelvis (world x, z) and the yaw its
// pelvis faces (the body, not the character frame the engine integrates).
struct Frame {
  Eigen::Vector2f pelvis;
  double facing;  // radians, DESIGN §2 yaw
  ModuleKind module;
};

Frame observe(const Figure& f) {
  const Eigen::Affine3f& pelvis = f.world_transforms()[f.motion_set().pelvis];
  const Eigen::Vector3f facing = pelvis.linear() * f.motion_set().facing_in_pelvis;
  return {{pelvis.translation().x(), pelvis.translation().z()},
          std::atan2(double(facing.x()), double(facing.z())),
          f.module()};
}

// Replays `samples` at kFps for `seconds`, recording every frame.
std::vector<Frame> replay(Figure& figure, const std::vector<PenSample>& samples, double seconds) {
  std::vector<Frame> out;
  size_t next = 0;
  for (int k = 0; k < int(seconds * kFps); ++k) {
    const double now = (k + 1) / kFps;
    const size_t first = next;
    while (next < samples.size() && samples[next].t <= now) ++next;
    figure.update(1 / kFps, std::span(samples).subspan(first, next - first));
    out.push_back(observe(figure));
  }
  return out;
}

double wrapped(double a) {
  return std::remainder(a, 2 * kPi);
}
double degrees(double a) {
  return a * 180 / kPi;
}

// A pen as a hand moves it at 200 Hz: hovering or with the tip down, with
// a tremor of a tenth of a millimetre.
struct Pen {
  std::vector<PenSample> samples;
  PenSample s{0, 0, 0, 0, 0, 0, 0, true};
  std::mt19937 rng;
  explicit Pen(Eigen::Vector2f at, unsigned seed) : rng(seed) {
    s.x = at.x();
    s.y = at.y();
  }
  void sample(bool down) {
    std::normal_distribution<float> tremor(0, 0.1f);
    PenSample out = s;
    out.x += tremor(rng);
    out.y += tremor(rng);
    out.pressure = down ? 0.4f : 0.0f;
    out.buttons = down ? 1u : 0u;
    samples.push_back(out);
    s.t += 0.005;
  }
  Pen& hold(double seconds, bool down) {
    for (int k = 0; k < int(seconds * 200); ++k) sample(down);
    return *this;
  }
  // In a straight line to `to` over `seconds`, eased in and out.
  Pen& move_to(Eigen::Vector2f to, double seconds, bool down) {
    const Eigen::Vector2f from(s.x, s.y);
    const int n = int(seconds * 200);
    for (int k = 1; k <= n; ++k) {
      const float u = float(k) / float(n), eased = u * u * (3 - 2 * u);
      s.x = from.x() + eased * (to.x() - from.x());
      s.y = from.y() + eased * (to.y() - from.y());
      sample(down);
    }
    return *this;
  }
};

// A large tablet (311 x 216 mm) at 6 cm of floor per mm: a 6 m target in
// any direction is on it.
AbsoluteModeConfig large_tablet() {
  AbsoluteModeConfig c;
  c.mode = PenMode::absolute;
  c.metres_per_mm = 0.06f;
  c.start_on_tablet = {155.5f, 108};
  return c;
}

// The tablet point over floor point `floor` (world x, z), the figure
// starting at the origin: the inverse of DESIGN §2's mapping, written here
// from the convention, not taken from the runtime.
Eigen::Vector2f tablet_over(const AbsoluteModeConfig& c, Eigen::Vector2f floor) {
  return c.start_on_tablet - floor / c.metres_per_mm;
}

struct TargetResult {
  double position_error = 0;  // m, pelvis to target, the most over its last standing loop
  double facing_error = 0;    // degrees, the body's facing against its way of arrival
  double hover_motion = 0;    // m the pelvis moved differently from a figure without a pen
  bool at_rest = false;       // standing over the last kRestLoop s
};

// The studio standing example's loop (s): at rest, its weight shift moves
// the pelvis about 6 cm to the side and back, so the error is its worst
// over a whole loop.
constexpr double kRestLoop = 3;

// The pen hovers over the figure, moves over the target (hovering), rests,
// presses there for a quarter second and lifts.
TargetResult reach_target(double distance, double bearing, unsigned seed) {
  const AbsoluteModeConfig config = large_tablet();
  const Eigen::Vector2f target(float(distance * std::sin(bearing)),
                               float(distance * std::cos(bearing)));
  Pen pen(config.start_on_tablet, seed);
  pen.hold(0.3, false).move_to(tablet_over(config, target), 0.6, false).hold(0.3, false);
  const int hover_frames = int(pen.s.t * kFps);
  pen.hold(0.25, true).hold(0.5, false);
  FigureOptions options;
  options.absolute = config;
  Figure figure(studio(), options), idle(studio(), options);
  const std::vector<Frame> frames = replay(figure, pen.samples, 16);
  const std::vector<Frame> still = replay(idle, {}, hover_frames / kFps);
  TargetResult r;
  for (int k = 0; k < hover_frames; ++k)
    r.hover_motion = std::max(r.hover_motion, double((frames[k].pelvis - still[k].pelvis).norm()));
  const int rest_from = int(frames.size() - kRestLoop * kFps);
  r.at_rest = true;
  for (int k = rest_from; k < int(frames.size()); ++k) {
    r.at_rest = r.at_rest && frames[k].module == ModuleKind::standing;
    r.position_error = std::max(r.position_error, double((frames[k].pelvis - target).norm()));
  }
  // The way it arrived: its pelvis's travel over the last half metre before
  // it came to a stand.
  int stop = int(frames.size()) - 1;
  while (stop > 0 && frames[stop - 1].module == ModuleKind::standing) --stop;
  Eigen::Vector2f from = frames.front().pelvis;
  for (int k = 0; k < stop; ++k)
    if ((frames[k].pelvis - frames[stop].pelvis).norm() >= 0.5f) from = frames[k].pelvis;
  const Eigen::Vector2f way = frames[stop].pelvis - from;
  const double arrival = std::atan2(double(way.x()), double(way.y()));
  r.facing_error = std::abs(degrees(wrapped(frames.back().facing - arrival)));
  return r;
}

class AbsoluteMode : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_PACKAGE))
      GTEST_SKIP() << "the studio package is not built: " PENMIME_STUDIO_PACKAGE;
  }
};

TEST_F(AbsoluteMode, ReachesTargetsAtOneToSixMetresInEightDirections) {
  int reached = 0, count = 0;
  double worst_position = 0, worst_facing = 0, worst_hover = 0;
  for (int d = 1; d <= 6; ++d)
    for (int k = 0; k < 8; ++k) {
      const TargetResult r = reach_target(d, k * kPi / 4, unsigned(10 * d + k));
      const bool ok = r.at_rest && r.position_error <= 0.10 && r.facing_error <= 20;
      reached += ok;
      ++count;
      worst_position = std::max(worst_position, r.position_error);
      worst_facing = std::max(worst_facing, r.facing_error);
      worst_hover = std::max(worst_hover, r.hover_motion);
      if (!ok)
        ADD_FAILURE() << d << " m at " << 45 * k << "°: " << r.position_error * 100
                      << " cm from the target, facing " << r.facing_error << "° off its arrival"
                      << (r.at_rest ? "" : ", not at rest");
    }
  std::printf("absolute targets: %d/%d reached (worst %.1f cm, %.1f°); hover moved %.1f cm\n",
              reached, count, worst_position * 100, worst_facing, worst_hover * 100);
  EXPECT_EQ(reached, count);
  EXPECT_LT(worst_hover, 0.001) << "hovering moved the figure";
}

// The S-corridor the traces draw (tests/traces/make_traces.py): its
// centreline x = A sin(2 pi z / wave), z in 0..wave, on the floor; 0.6 m wide.
constexpr double kCorridorA = 0.9, kCorridorWave = 7.0, kHalfWidth = 0.3;

std::vector<Eigen::Vector2d> corridor_centreline() {
  std::vector<Eigen::Vector2d> out;
  for (int k = 0; k <= 700; ++k) {
    const double z = kCorridorWave * k / 700;
    out.emplace_back(kCorridorA * std::sin(2 * kPi * z / kCorridorWave), z);
  }
  return out;
}

// Distance from p to the centreline polyline, and the arc length of its
// nearest point.
std::pair<double, double> from_centreline(const std::vector<Eigen::Vector2d>& line,
                                          const Eigen::Vector2d& p) {
  double best = INFINITY, at = 0, s = 0;
  for (size_t k = 0; k + 1 < line.size(); ++k) {
    const Eigen::Vector2d ab = line[k + 1] - line[k];
    const double u = std::clamp((p - line[k]).dot(ab) / ab.squaredNorm(), 0.0, 1.0);
    const double d = (line[k] + u * ab - p).norm();
    if (d < best) {
      best = d;
      at = s + u * ab.norm();
    }
    s += ab.norm();
  }
  return {best, at};
}

struct CorridorResult {
  double inside = 0;   // share of the frames the figure moved in with its pelvis inside
  double widest = 0;   // m: the pelvis's largest distance from the centreline
  double reached = 0;  // m along the centreline of its last position
  double seconds = 0;  // from passing 1 m along the centreline to passing 7 m
  int frames = 0;      // frames it moved in
};

// Seconds between the first of `positions` (timed) past arc length 1 m and
// the first past 7 m.
double one_to_seven(const std::vector<std::pair<double, Eigen::Vector2d>>& positions) {
  const std::vector<Eigen::Vector2d> line = corridor_centreline();
  double at_one = NAN;
  for (const auto& [t, p] : positions) {
    const double s = from_centreline(line, p).second;
    if (std::isnan(at_one) && s >= 1) at_one = t;
    if (s >= 7) return t - at_one;
  }
  return NAN;
}

// The frames from the first in which the pelvis moved to the last, each
// inside when the pelvis is within the half width of the centreline.
CorridorResult corridor_run(const std::vector<PenSample>& samples, const FigureOptions& options) {
  Figure figure(studio(), options);
  const std::vector<Frame> frames = replay(figure, samples, samples.back().t + 8);
  const std::vector<Eigen::Vector2d> line = corridor_centreline();
  int first = -1, last = -1;
  for (int k = 1; k < int(frames.size()); ++k)
    if ((frames[k].pelvis - frames[k - 1].pelvis).norm() > 0.001f) {
      if (first < 0) first = k;
      last = k;
    }
  CorridorResult r;
  int inside = 0;
  std::vector<std::pair<double, Eigen::Vector2d>> path;
  for (int k = first; k >= 0 && k <= last; ++k) {
    const auto [d, s] = from_centreline(line, frames[k].pelvis.cast<double>());
    inside += d <= kHalfWidth;
    r.widest = std::max(r.widest, d);
    ++r.frames;
    r.reached = s;
    path.emplace_back(k / kFps, frames[k].pelvis.cast<double>());
  }
  r.inside = r.frames ? double(inside) / r.frames : 0;
  r.seconds = one_to_seven(path);
  return r;
}

TEST_F(AbsoluteMode, FollowsTheDrawnSCorridorWhereRelativeModeStrays) {
  double length = 0;
  const std::vector<Eigen::Vector2d> line = corridor_centreline();
  for (size_t k = 0; k + 1 < line.size(); ++k) length += (line[k + 1] - line[k]).norm();
  EXPECT_NEAR(length, 8.0, 0.05) << "the corridor is 8 m long";
  FigureOptions absolute, relative;
  absolute.absolute.mode = PenMode::absolute;
  absolute.absolute.metres_per_mm = 0.04f;  // the traces' tablet (make_traces.py)
  absolute.absolute.start_on_tablet = {155.5f, 195};
  for (const char* name :
       {"corridor_slow", "corridor_natural", "corridor_brisk", "corridor_shaky"}) {
    const PenTraceResult trace =
        read_pen_trace(std::string(PENMIME_TRACES) + "/" + name + ".pen.csv");
    ASSERT_TRUE(trace) << trace.error;
    const CorridorResult a = corridor_run(trace.samples, absolute);
    const CorridorResult r = corridor_run(trace.samples, relative);
    // The pen's floor point while the tip is down, from DESIGN §2's mapping.
    std::vector<std::pair<double, Eigen::Vector2d>> pen;
    for (const PenSample& p : trace.samples)
      if (p.buttons & 1u)
        pen.emplace_back(p.t, 0.04 * (Eigen::Vector2d(155.5, 195) - Eigen::Vector2d(p.x, p.y)));
    const double drawn = one_to_seven(pen);
    std::printf(
        "%s: pelvis inside the corridor %.1f %% of %d frames in absolute mode "
        "(at most %.0f cm off the centreline, to %.2f m of %.2f, 1-7 m in %.2f s, the pen "
        "%.2f s); %.1f %% of %d in relative mode\n",
        name, 100 * a.inside, a.frames, 100 * a.widest, a.reached, length, a.seconds, drawn,
        100 * r.inside, r.frames);
    EXPECT_GE(a.inside, 0.98) << name;
    EXPECT_GE(a.reached, length - 0.3) << name << ": the figure did not follow the path to its end";
    EXPECT_NEAR(a.seconds / drawn, 1, 0.15) << name << ": not at the speed the pen drew";
  }
}

TEST(PenTargetSteering, TheFloorPointFollowsTheTabletToWorldMapping) {
  // Tablet +x is world -X, tablet +y (toward the user) world -Z, about the
  // figure's start (DESIGN §2), at metres_per_mm.
  const AbsoluteModeConfig c;  // 0.02 m/mm, start under (108, 67.5) mm
  const Eigen::Vector2f start(1, 2);
  EXPECT_TRUE(floor_point(c, start, {108, 67.5f}).isApprox(start));
  EXPECT_TRUE(floor_point(c, start, {118, 67.5f}).isApprox(Eigen::Vector2f(0.8f, 2)));
  EXPECT_TRUE(floor_point(c, start, {108, 57.5f}).isApprox(Eigen::Vector2f(1, 2.2f)));
  // tablet_point undoes it, anywhere on the floor.
  for (const Eigen::Vector2f floor : {Eigen::Vector2f(-3, 4), Eigen::Vector2f(0.5f, -1.25f)})
    EXPECT_TRUE(floor_point(c, start, tablet_point(c, start, floor)).isApprox(floor, 1e-5f));
}

TEST(PenTargetSteering, PursuitTurnsOnTheArcThroughTheAim) {
  // Curvature 2 sin(error) / distance: 30° off at 1 m is 1 /m, at 1 m/s 1 rad/s.
  EXPECT_NEAR(pursuit_turn_rate(float(kPi / 6), 1, 1, 180), 180 / kPi, 1e-3);
  EXPECT_NEAR(pursuit_turn_rate(-float(kPi / 6), 2, 1, 180), -90 / kPi, 1e-3);
  EXPECT_EQ(pursuit_turn_rate(float(kPi / 2), 0.5f, 3, 180), 180);  // limited
  EXPECT_EQ(pursuit_turn_rate(1, 0.1f, 1, 180), 0);                 // at the aim: the heading held
}

TEST(PenTargetSteering, AStopIsTimedToTheExitThatLandsOnTheGoal) {
  const SteeringLimits limits{0.6f, 4.5f, 180};
  const ExitTiming exits{0.5f, 0.6f};
  // 0.3 m at 0.6 m/s is the next exit's, 0.5 s away: stop there.
  StopPlan p = plan_stop(0.3f, 0.6f, exits, limits);
  EXPECT_TRUE(p.stop_now);
  EXPECT_NEAR(p.speed, 0.6f, 1e-4);
  // 0.5 m with the next exit 0.2 s away: too far for it at 0.6 m/s, and
  // the one after (0.8 s) 2 cm short; the third (1.4 s) at 0.357 m/s is exact.
  p = plan_stop(0.5f, 0.6f, {0.2f, 0.6f}, limits);
  EXPECT_FALSE(p.stop_now);
  EXPECT_NEAR(p.speed, 0.5f / 1.4f, 1e-4);
  // Far beyond the exits ahead: on at the cap.
  p = plan_stop(5, 1.5f, exits, limits);
  EXPECT_FALSE(p.stop_now);
  EXPECT_EQ(p.speed, 1.5f);
}

TEST(PenPath, KeepsPointsASpacingApartAndMeasuresTheDrawnSpeed) {
  PenPath path;
  // A straight stroke along +x at 1.2 m/s, sampled at 200 Hz: 6 mm a sample.
  for (int k = 0; k <= 200; ++k) path.extend({0.006f * k, 0}, 0.005 * k);
  EXPECT_NEAR(path.length(), 1.2f, PenPath::kSpacing);
  EXPECT_NEAR(path.drawn_speed(0.6f), 1.2f, 0.05f);
  EXPECT_TRUE(path.at(0.5f).isApprox(Eigen::Vector2f(0.5f, 0), 1e-4f));
  // The nearest point to one beside the stroke, within the window asked.
  EXPECT_NEAR(path.nearest({0.7f, 0.3f}, 0, 1), 0.7f, 1e-3f);
  EXPECT_NEAR(path.nearest({0.7f, 0.3f}, 0, 0.4f), 0.4f, 1e-3f);
  // A pen held still adds nothing.
  path.extend(path.end_point() + Eigen::Vector2f(0.01f, 0), 2);
  EXPECT_NEAR(path.end_time(), 1.0, 1e-9);
}

TEST_F(AbsoluteMode, ExitTimingSaysWhenARequestedStopStarts) {
  MotionEngine engine(studio());
  ParameterValues p{};
  p[int(Parameter::speed)] = 1.3f;
  engine.set_parameters(p);
  engine.request(ModuleKind::locomotion);
  for (int k = 0; k < 150; ++k) engine.advance(float(1 / kFps));
  ASSERT_EQ(engine.module(), ModuleKind::locomotion);
  const ExitTiming exits = engine.exit_timing();
  ASSERT_TRUE(std::isfinite(exits.next) && std::isfinite(exits.interval));
  EXPECT_GT(exits.interval, 0.2f);  // a step, not two keyframes at one instant
  const float asked = engine.time();
  engine.request(ModuleKind::standing);
  float started = NAN;
  for (int k = 0; k < 120 && std::isnan(started); ++k) {
    engine.advance(float(1 / kFps));
    for (const MotionEvent& e : engine.events())
      if (e.kind == MotionEvent::Kind::transition && e.to == ModuleKind::standing) started = e.time;
  }
  EXPECT_NEAR(started - asked, exits.next, 0.5 / kFps);
}

TEST_F(AbsoluteMode, TheBarrelButtonAndSetPenModeSwitchModes) {
  Figure figure(studio());  // relative by default
  EXPECT_EQ(figure.pen().mode, PenMode::relative);
  Pen pen(AbsoluteModeConfig{}.start_on_tablet, 1);
  pen.hold(0.2, false);
  const size_t press = pen.samples.size();
  pen.hold(0.1, false);
  for (size_t k = press; k < pen.samples.size(); ++k) pen.samples[k].buttons |= 2u;
  pen.hold(0.3, false);
  replay(figure, pen.samples, 0.55);
  EXPECT_EQ(figure.pen().mode, PenMode::absolute) << "one press toggles";
  EXPECT_TRUE(figure.pen().shows_target);
  figure.set_pen_mode(PenMode::relative);
  EXPECT_EQ(figure.pen().mode, PenMode::relative);
}

// The last frame line of a `penmime run --log` file.
nlohmann::json last_frame(const fs::path& log) {
  std::ifstream in(log);
  std::string line, last;
  while (std::getline(in, line))
    if (line.find("\"module\"") != std::string::npos) last = line;
  return nlohmann::json::parse(last);
}

TEST_F(AbsoluteMode, PenmimeRunTakesTheModeAndTheFloorMapping) {
  const fs::path dir = test::fresh_test_dir("absolute");
  const std::string trace =
      test::in_quotes(std::string(PENMIME_TRACES) + "/corridor_natural.pen.csv");
  const std::string common = test::in_quotes(PENMIME_STUDIO_PACKAGE) + " --pen " + trace +
                             " --metres-per-mm 0.04 --start-on-tablet 155.5,195 --log ";
  for (const char* mode : {"absolute", "relative"}) {
    const fs::path log = dir / (std::string(mode) + ".jsonl");
    const test::CommandResult r =
        test::run_penmime("run " + common + test::in_quotes(log) + " --mode " + mode);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    const nlohmann::json end = last_frame(log);
    // The corridor ends at (0, 7) m on the floor (make_traces.py).
    const double off = std::hypot(end["root"][0].get<double>(), end["root"][2].get<double>() - 7);
    if (std::string(mode) == "absolute") {
      EXPECT_LT(off, 0.3) << "absolute mode ends where the stroke did";
      // The goal reached, the pen out of range after the trace: no target shown.
      ASSERT_TRUE(end.contains("absolute")) << end.dump();
      EXPECT_TRUE(end["absolute"]["target"].is_null()) << end.dump();
    } else {
      EXPECT_GT(off, 0.3) << "relative mode has its own way";
      EXPECT_FALSE(end.contains("absolute")) << "relative lines are as before";
    }
  }
  test::expect_refused(test::run_penmime("run " + common + "x.jsonl --mode sideways"), "--mode");
  test::expect_refused(test::run_penmime("run " + common + "x.jsonl --intent-filter maybe"),
                       "--intent-filter");
}

}  // namespace
}  // namespace penmime
