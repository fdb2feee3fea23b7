// The intent filter for new users (issue 23 part 4): the gates' hysteresis
// and fades; on the studio package, a walk with unintended tilt and pressure
// leaves the trunk and pelvis as the same walk without them when the filter is
// on, and does not when it is off; and the deliberate gestures still work
// with it on.

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>

#include "penmime/intent_filter.h"
#include "penmime/package.h"
#include "penmime/pipeline/gesture_checks.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using gestures::Family;

constexpr float kDt = 1 / 60.0f;
constexpr int kCount = 40;     // instances per family
constexpr uint64_t kSeed = 5;  // other hands than gesture_test's and the CLI's

TEST(IntentFilterGates, ASwingWithinTenDegreesNeverLeans) {
  for (float hz : {1.0f, 1.7f, 3.0f}) {
    IntentFilter f;
    for (int k = 0; k < 600; ++k) {
      const float swing = 10 * std::sin(2 * float(M_PI) * hz * k * kDt);
      EXPECT_EQ(f.tilt({swing * 0.6f, swing * 0.8f}, kDt).norm(), 0) << hz << " Hz, tick " << k;
    }
  }
}

TEST(IntentFilterGates, AHeldTiltPassesInFullSoonAndHoldsDownToTheRelease) {
  IntentFilter f;
  int first = -1;  // the tick it first leans
  for (int k = 0; k < 60 && first < 0; ++k)
    if (f.tilt({0, 10}, kDt).y() > 0) first = k;
  EXPECT_GE(first, 1);
  EXPECT_LE(first * kDt, 0.3);  // a 10-degree hold engages within 0.3 s
  for (int k = 0; k < 12; ++k) f.tilt({0, 10}, kDt);
  EXPECT_FLOAT_EQ(f.tilt({0, 10}, kDt).y(), 10);  // whole after the fade
  // Engaged, a small tilt passes until the held tilt falls below the release ...
  EXPECT_FLOAT_EQ(f.tilt({2, 0}, kDt).x(), 2);
  int released = -1;
  for (int k = 0; k < 120 && released < 0; ++k)
    if (f.tilt({2, 0}, kDt).x() < 2) released = k;
  EXPECT_GT(released, 10);
  // ... then fades out.
  for (int k = 0; k < 12; ++k) f.tilt({2, 0}, kDt);
  EXPECT_EQ(f.tilt({2, 0}, kDt).x(), 0);
}

TEST(IntentFilterGates, DuckEngagesAboveItsThresholdAndReleasesBelowTheOther) {
  IntentFilter f;
  for (int k = 0; k < 60; ++k) EXPECT_EQ(f.duck_pressure(0.2f, kDt), 0);
  for (int k = 0; k < 30; ++k) f.duck_pressure(0.5f, kDt);
  EXPECT_FLOAT_EQ(f.duck_pressure(0.5f, kDt), 0.5f);
  EXPECT_FLOAT_EQ(f.duck_pressure(0.25f, kDt), 0.25f);  // between the two: held
  f.duck_pressure(0.1f, kDt);
  EXPECT_LT(f.duck_pressure(0.1f, kDt), 0.1f);
  EXPECT_TRUE(IntentFilter::deliberate_press(0.4f));
  EXPECT_FALSE(IntentFilter::deliberate_press(0.2f));
}

class IntentFilterOnStudio : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_PACKAGE))
      GTEST_SKIP() << "the studio package is not built: " PENMIME_STUDIO_PACKAGE;
  }
  static MotionSet studio(bool filter) {
    const PackageLoadResult package = load_package_file(PENMIME_STUDIO_PACKAGE);
    EXPECT_TRUE(package) << package.error;
    MotionSet set = *package.set;
    set.config.intent_filter = filter ? 1 : 0;
    return set;
  }
};

struct UnintendedSummary {
  int passed = 0;
  double worst_lean = 0, worst_drop = 0;
};

UnintendedSummary unintended_walks(const MotionSet& set) {
  UnintendedSummary s;
  for (int i = 0; i < kCount; ++i) {
    const gestures::GestureOutcome o =
        gestures::judge_gesture(set, gestures::make_gesture(Family::unintended_walk, kSeed, i));
    s.passed += o.success;
    s.worst_lean = std::max(s.worst_lean, o.lean);
    s.worst_drop = std::max(s.worst_drop, o.drop);
  }
  return s;
}

TEST_F(IntentFilterOnStudio, UnintendedTiltAndPressureLeaveTheWalkAsItWasWithTheFilterOn) {
  const UnintendedSummary on = unintended_walks(studio(true));
  const UnintendedSummary off = unintended_walks(studio(false));
  std::printf(
      "unintended_walk, %d instances: filter on %d passed, lean <= %.2f deg, drop <= "
      "%.2f cm; off %d passed, lean <= %.2f deg, drop <= %.2f cm\n",
      kCount, on.passed, on.worst_lean, 100 * on.worst_drop, off.passed, off.worst_lean,
      100 * off.worst_drop);
  EXPECT_EQ(on.passed, kCount);
  EXPECT_LE(on.worst_lean, 3);
  EXPECT_LE(on.worst_drop, 0.01);
  // Off, the paper's interface follows the hand: the same measure sees it.
  EXPECT_LE(off.passed, kCount / 4);
}

TEST_F(IntentFilterOnStudio, DeliberateGesturesStillWorkWithTheFilterOn) {
  const MotionSet set = studio(true);
  const Family deliberate[] = {
      Family::held_duck,     Family::held_tilt_left, Family::held_tilt_right,
      Family::held_bend,     Family::held_stretch,   Family::lean_walk,
      Family::standing_jump, Family::walking_jump,   Family::slow_press};
  for (const gestures::FamilyReport& r : gestures::run_families(set, deliberate, kSeed, kCount)) {
    std::printf("%s with the filter on: %d/%d\n", std::string(family_name(r.family)).c_str(),
                r.passed, r.count);
    EXPECT_GE(r.passed, 0.95 * r.count) << family_name(r.family) << ", first failure #"
                                        << (r.failed.empty() ? -1 : r.failed.front()) << ": "
                                        << (r.failures.empty() ? "" : r.failures.front());
  }
}

}  // namespace
}  // namespace penmime
