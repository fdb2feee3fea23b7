// Pen gestures that work every time (issue 18): every generated family on the
// studio package, judged on what the figure did; the latencies from the pen
// event to the visible reaction; and that the generator is deterministic.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <map>

#include "penmime/package.h"
#include "penmime/pipeline/gesture_checks.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using gestures::Family;

constexpr int kCount = 100;    // instances per family: 98 % allows two failures
constexpr uint64_t kSeed = 2;  // not `penmime gestures`' default: other hands than the CLI's

const MotionSet& studio() {
  static const PackageLoadResult package = load_package_file(PENMIME_STUDIO_PACKAGE);
  EXPECT_TRUE(package) << package.error;
  return *package.set;
}

// Each family is run once per test process, when a test first asks for it.
const gestures::FamilyReport& report(Family f) {
  static std::map<Family, gestures::FamilyReport> done;
  if (!done.count(f)) {
    const Family one[] = {f};
    done[f] = gestures::run_families(studio(), one, kSeed, kCount).front();
  }
  return done[f];
}

double max_of(const std::vector<double>& v) {
  return v.empty() ? NAN : *std::max_element(v.begin(), v.end());
}
double median_of(std::vector<double> v) {
  if (v.empty()) return NAN;
  std::sort(v.begin(), v.end());
  return v[v.size() / 2];
}

class Gestures : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_PACKAGE))
      GTEST_SKIP() << "the studio package is not built: " PENMIME_STUDIO_PACKAGE;
  }
};

TEST_F(Gestures, EveryFamilySucceedsAtLeast98Percent) {
  for (Family f : gestures::all_families()) {
    const gestures::FamilyReport& r = report(f);
    const std::string name(gestures::family_name(f));
    EXPECT_EQ(r.count, kCount) << name;
    EXPECT_GE(r.passed, 0.98 * r.count)
        << name << ": " << r.passed << "/" << r.count << ", first failure #"
        << (r.failed.empty() ? -1 : r.failed.front()) << ": "
        << (r.failures.empty() ? "" : r.failures.front());
  }
}

TEST_F(Gestures, SlowPressesNeverJumpForwardStrokesNeverTurn) {
  EXPECT_EQ(report(Family::slow_press).passed, kCount);
  EXPECT_EQ(report(Family::forward_stroke).passed, kCount);
}

TEST_F(Gestures, LatencyFromThePenEventMeetsTheTargets) {
  // Issue 18's targets, on the median hand; the turn-around and the standing
  // jump on the slowest too.
  EXPECT_LE(median_of(report(Family::start_walk).latencies), 0.3);  // pelvis 5 cm on
  EXPECT_LE(median_of(report(Family::stop).latencies), 0.8);        // at rest
  EXPECT_LE(max_of(report(Family::turn_around).latencies), 1.5);    // facing within 15°
  EXPECT_LE(max_of(report(Family::standing_jump).latencies), 0.4);  // pelvis 3 cm up
  for (Family f : {Family::start_walk, Family::stop, Family::turn_around, Family::standing_jump})
    EXPECT_GE(report(f).latencies.size(), 0.98 * kCount) << gestures::family_name(f);
}

TEST_F(Gestures, JumpHeightGrowsWithThePressAcrossTheExamples) {
  double light = 0, full = 0;
  int n_light = 0, n_full = 0;
  for (const auto& [pressure, height] : report(Family::standing_jump).jump_heights) {
    if (pressure < 0.55) light += height, ++n_light;
    if (pressure > 0.85) full += height, ++n_full;
  }
  ASSERT_GT(n_light, 3);
  ASSERT_GT(n_full, 3);
  // The studio's standing jumps rise 0.15 and 0.4 m.
  EXPECT_LT(light / n_light, 0.25);
  EXPECT_GT(full / n_full, 0.3);
}

TEST(GestureFamilies, SameSeedSameTraceOtherSeedOtherTrace) {
  for (Family f : gestures::all_families()) {
    const gestures::GestureInstance a = gestures::make_gesture(f, 7, 3),
                                    b = gestures::make_gesture(f, 7, 3),
                                    c = gestures::make_gesture(f, 8, 3);
    ASSERT_EQ(a.samples.size(), b.samples.size());
    for (size_t k = 0; k < a.samples.size(); ++k) {
      EXPECT_EQ(a.samples[k].t, b.samples[k].t);
      EXPECT_EQ(a.samples[k].x, b.samples[k].x);
      EXPECT_EQ(a.samples[k].pressure, b.samples[k].pressure);
    }
    EXPECT_TRUE(c.samples.size() != a.samples.size() || c.samples[5].x != a.samples[5].x)
        << gestures::family_name(f);
    EXPECT_TRUE(std::is_sorted(a.samples.begin(), a.samples.end(),
                               [](const PenSample& p, const PenSample& q) { return p.t < q.t; }));
  }
}

TEST(GestureFamilies, EveryRateAndSomeDroppedSamples) {
  std::vector<double> rates;
  int dropped = 0, samples = 0;
  for (int i = 0; i < 40; ++i) {
    const gestures::GestureInstance g = gestures::make_gesture(Family::start_walk, 1, i);
    rates.push_back(g.rate_hz);
    samples += int(g.samples.size());
    dropped += int(std::lround(g.samples.back().t * g.rate_hz)) + 1 - int(g.samples.size());
  }
  for (double hz : {100.0, 133.0, 200.0, 240.0})
    EXPECT_NE(std::find(rates.begin(), rates.end(), hz), rates.end()) << hz;
  EXPECT_NEAR(double(dropped) / (samples + dropped), 0.02, 0.01);
}

}  // namespace
}  // namespace penmime
