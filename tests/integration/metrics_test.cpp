// The figures `penmime metrics` reports about the default studio package
// (DESIGN §10), the ones a user relies on; that a broken input shows in them;
// and the command's JSON and exit codes.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <nlohmann/json.hpp>

#include "../unit/engine_sets.h"
#include "penmime/package.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/blend_basis_fit.h"
#include "penmime/pipeline/motion_metrics.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

const MotionSet& studio() {
  static const PackageLoadResult package = load_package_file(PENMIME_STUDIO_PACKAGE);
  EXPECT_TRUE(package) << package.error;
  return *package.set;
}

// The sweep is the longest measurement: run it once for all tests.
const RunMeasures& sweep() {
  static const RunMeasures run = measure_sweep(studio());
  return run;
}

class StudioMetrics : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_PACKAGE))
      GTEST_SKIP() << "the studio package is not built: " PENMIME_STUDIO_PACKAGE;
  }
};

TEST_F(StudioMetrics, SweepVisitsEveryModule) {
  std::vector<bool> seen(kModuleKindCount, false);
  for (const TimelineFrame& f : sweep().timeline) seen[static_cast<int>(f.module)] = true;
  for (const Module& m : studio().modules)
    EXPECT_TRUE(seen[static_cast<int>(m.kind)]) << module_name(m.kind);
  EXPECT_EQ(sweep().frames, static_cast<int>(sweep().timeline.size()));
  // Each module but standing is asked for, and each but the two jumps (which
  // hand over by themselves) is asked to stop.
  EXPECT_GE(sweep().transitions, 2 * (static_cast<int>(studio().modules.size()) - 1) - 2);
}

TEST_F(StudioMetrics, PoseStaysWhole) {
  EXPECT_EQ(sweep().nan_frames, 0);
  EXPECT_EQ(sweep().bone_length_changes, 0);
}

TEST_F(StudioMetrics, FootConstraintsKeepPlantedFeetStill) {
  const RunMeasures& r = sweep();
  EXPECT_GT(r.contacts, 20);
  // Around transitions and jumps the contact vote can outlast the blended
  // foot's ground time; a held foot the leg cannot reach is let go, not
  // dragged (it was: 1.5 cm mean, 20 cm at worst, in a running jump).
  EXPECT_LE(r.foot_slide_cm.mean, 0.5);
  EXPECT_LE(r.foot_slide_cm.max, 3.0);
  EXPECT_LT(r.foot_slide_cm.mean, 0.2 * r.foot_slide_cm_unconstrained.mean);
}

TEST_F(StudioMetrics, TransitionsStartAndShowPromptly) {
  const RunMeasures& r = sweep();
  // An exit keyframe every half cycle: a change never waits for a whole one.
  EXPECT_LT(r.latency_s.max, 1.0);
  EXPECT_GE(r.visible_latency_s.median, r.latency_s.median);
  EXPECT_LT(r.visible_latency_s.max, 1.5);
  EXPECT_GT(r.example_angular_velocity, 0);
  EXPECT_LT(r.spike_ratio, 2.0);
}

TEST_F(StudioMetrics, LocomotionReachesTheRequestedSpeed) {
  const TrackingErrors t = measure_tracking(studio());
  EXPECT_GE(t.points.size(), 8u);
  EXPECT_LE(t.speed.mean, 0.05);
  EXPECT_LE(t.turn_rate.mean, 0.05);
  std::cout << "[ metrics ] speed error mean " << t.speed.mean << " max " << t.speed.max
            << ", turn-rate error mean " << t.turn_rate.mean << " max " << t.turn_rate.max << "\n";
}

// A pelvis that sways 12 degrees either way in a cycle turns at up to 75
// deg/s within it: a cycle measured between whole frames, up to a sixtieth of
// a second off, read up to 1.5 deg/s of turning the figure never did. Across
// cycle lengths that fall between frames, the measure is the examples' own.
TEST(TrackingMetric, MeasuresWholeCyclesOfASwayingPelvis) {
  for (const float cycle : {0.93f, 1.07f, 1.21f}) {
    SCOPED_TRACE("cycle " + std::to_string(cycle) + " s");
    const MotionSet set = test::walker_set({{1.0f, -10, cycle, 12},
                                            {1.0f, 10, cycle, 12},
                                            {1.6f, -10, 0.8f * cycle, 12},
                                            {1.6f, 10, 0.8f * cycle, 12}});
    const TrackingErrors t = measure_tracking(set);
    ASSERT_GE(t.points.size(), 4u);
    for (const TrackingPoint& p : t.points)
      EXPECT_NEAR(p.achieved_turn_rate, p.turn_rate, 0.1) << "at " << p.speed << " m/s";
  }
}

// Walks whose pelvis sways 12 degrees and whose second foot comes down at 40
// or at 60 % of the cycle: a blend of them plays each half at the examples'
// mean pace, so each example's half that turns one way counts longer than
// its half that turns back. The correction that took the examples' means
// over their whole cycles left the blend turning up to 1 deg/s off.
TEST(TrackingMetric, TheRootCorrectionFollowsASwayingBlendPacedUnevenly) {
  MotionSet set = test::walker_set(
      {{1.0f, -10, 1.1f, 12}, {1.0f, 10, 1.1f, 12}, {1.6f, -10, 0.9f, 12}, {1.6f, 10, 0.9f, 12}});
  Module& loco = set.modules.front();
  for (size_t i = 0; i < loco.examples.size(); ++i) {
    Example& e = loco.examples[i];
    e.keyframes[1].time = static_cast<float>((i % 2 ? 0.4 : 0.6) * e.motion.duration());
  }
  prepare_blending(set);
  const TrackingErrors t = measure_tracking(set);
  ASSERT_GE(t.points.size(), 4u);
  for (const TrackingPoint& p : t.points)
    EXPECT_NEAR(p.achieved_turn_rate, p.turn_rate, 0.1) << "at " << p.speed << " m/s";
}

// Examples labelled 1.5 times faster than they move: the grid asks for the
// labels; the blend alone moves at the real speeds, and the metric must say
// so. The root correction takes the figure to the labels (within the
// fastest example's speed), so the error shrinks with it on.
TEST_F(StudioMetrics, MislabelledSpeedsShowAsSpeedError) {
  MotionSet broken = studio();
  Module* loco = nullptr;
  for (Module& m : broken.modules)
    if (m.kind == ModuleKind::locomotion) loco = &m;
  ASSERT_NE(loco, nullptr);
  std::vector<std::vector<float>> points;
  for (Example& e : loco->examples) {
    e.parameters[0] *= 1.5f;  // speed is locomotion's first parameter (DESIGN §4)
    points.push_back(e.parameters);
  }
  ASSERT_EQ(loco->parameters[0], Parameter::speed);
  loco->basis = fit_blend_basis(points);
  EngineOptions raw;
  raw.root_correction = false;
  const TrackingErrors t = measure_tracking(broken, TrackingPosture::examples, raw);
  EXPECT_GT(t.speed.mean, 0.25);
  EXPECT_LT(measure_tracking(broken).speed.mean, t.speed.mean);
}

TEST_F(StudioMetrics, LeaveOneOutErrorPerModule) {
  const std::vector<ModuleBlendError> loo = leave_one_out_by_module(studio());
  ASSERT_EQ(loo.size(), studio().modules.size());
  for (size_t k = 0; k < loo.size(); ++k) {
    EXPECT_EQ(loo[k].module, studio().modules[k].kind);
    if (studio().modules[k].examples.size() < 3) {
      EXPECT_TRUE(std::isnan(loo[k].error_m));
    } else {
      EXPECT_GT(loo[k].error_m, 0) << module_name(loo[k].module);
      EXPECT_LT(loo[k].error_m, 0.2) << module_name(loo[k].module);
    }
  }
}

TEST_F(StudioMetrics, PenTraceReplaysLikePenmimeRun) {
  const PenTraceResult trace = read_pen_trace(PENMIME_TRACES "/slow_stroke.pen.csv");
  ASSERT_TRUE(trace) << trace.error;
  const RunMeasures r = measure_pen_trace(studio(), trace.samples);
  EXPECT_EQ(r.frames, static_cast<int>(std::ceil(
                          (trace.samples.back().t - trace.samples.front().t + 1.0) * kMetricsFps)));
  EXPECT_GE(r.transitions, 2);  // standing -> locomotion -> standing
  EXPECT_EQ(r.nan_frames, 0);
  EXPECT_EQ(r.bone_length_changes, 0);
  EXPECT_LE(r.foot_slide_cm.mean, 0.5);
  EXPECT_LT(r.foot_slide_cm.mean, r.foot_slide_cm_unconstrained.mean);
}

TEST_F(StudioMetrics, CommandPrintsTheJsonKeysAndWritesTheReport) {
  const fs::path report = fs::temp_directory_path() / "penmime-metrics-test.svg";
  const auto r = test::run_penmime("metrics '" PENMIME_STUDIO_PACKAGE "' --pen '" PENMIME_TRACES
                                   "/sideways_left.pen.csv' --json --report '" +
                                   report.string() + "'");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const nlohmann::json j = nlohmann::json::parse(r.out);
  for (const char* key :
       {"foot_slide_cm", "foot_slide_cm_unconstrained", "speed_error", "turn_rate_error"}) {
    ASSERT_TRUE(j.contains(key)) << key;
    EXPECT_TRUE(j[key].contains("mean") && j[key].contains("max")) << key;
  }
  ASSERT_TRUE(j.contains("transition_latency_s"));
  EXPECT_TRUE(j["transition_latency_s"].contains("median"));
  EXPECT_TRUE(j["transition_latency_s"].contains("max"));
  // From the pen event to the visible reaction, over generated gestures (issue 18).
  for (const char* reaction : {"start", "stop", "turn_around", "jump", "step"})
    EXPECT_GT(j["pen_latency_s"][reaction]["median"].get<double>(), 0) << reaction;
  EXPECT_LE(j["pen_latency_s"]["jump"]["max"].get<double>(), 0.4);
  for (const char* key : {"transition_spike_ratio", "nan_frames", "bone_length_changes"})
    EXPECT_TRUE(j.contains(key)) << key;
  ASSERT_TRUE(j.contains("loo_error"));
  EXPECT_TRUE(j["loo_error"].contains("locomotion"));
  EXPECT_EQ(j["nan_frames"], 0);
  std::ifstream in(report);
  const std::string svg((std::istreambuf_iterator<char>(in)), {});
  EXPECT_EQ(svg.rfind("<svg", 0), 0u);
  EXPECT_NE(svg.find("</svg>"), std::string::npos);
  EXPECT_NE(svg.find("<polyline"), std::string::npos);
  fs::remove(report);
}

TEST_F(StudioMetrics, BadPackageOrTraceExitsTwoWithOneLine) {
  const fs::path dir = fs::temp_directory_path() / "penmime-metrics-bad";
  fs::create_directories(dir);
  std::ifstream in(PENMIME_STUDIO_PACKAGE, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), {});
  bytes[bytes.size() / 2] ^= 0x5a;  // one flipped byte: the checksum no longer matches
  std::ofstream(dir / "corrupt.pmpkg", std::ios::binary) << bytes;
  std::ofstream(dir / "bad.pen.csv") << "# penmime pen trace 1\nt,x,y,pressure,tilt_x,tilt_y,"
                                        "buttons,in_range\n0.0,1,2,nan,0,0,0,1\n";
  const fs::path report = dir / "report.svg";
  for (const std::string& args : std::vector<std::string>{
           "metrics '" + (dir / "corrupt.pmpkg").string() + "' --report '" + report.string() + "'",
           "metrics /no/such.pmpkg",
           "metrics '" PENMIME_STUDIO_PACKAGE "' --pen '" + (dir / "bad.pen.csv").string() + "'",
           "metrics '" PENMIME_STUDIO_PACKAGE "' --report out.png"}) {
    SCOPED_TRACE(args);
    const auto r = test::run_penmime(args);
    EXPECT_EQ(r.exit_code, 2);
    EXPECT_TRUE(r.out.empty());
    ASSERT_FALSE(r.err.empty());
    EXPECT_EQ(r.err.find('\n'), r.err.size() - 1) << "not one line: " << r.err;
  }
  EXPECT_FALSE(fs::exists(report));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace penmime
