// The C API's figure settings (penmime.h): the pen mode and the intent
// filter reach the figure, and bad arguments are refused.

#include <gtest/gtest.h>
#include <penmime.h>

#include <cmath>
#include <filesystem>
#include <vector>

namespace {

class CApiFigure : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(PENMIME_STUDIO_PACKAGE))
      GTEST_SKIP() << "the studio package is not built: " PENMIME_STUDIO_PACKAGE;
    char error[256];
    ASSERT_EQ(pm_package_load(PENMIME_STUDIO_PACKAGE, &package_, error, sizeof error), PM_OK)
        << error;
    ASSERT_EQ(pm_figure_create(package_, &figure_), PM_OK);
  }
  void TearDown() override {
    pm_figure_destroy(figure_);
    pm_package_free(package_);
  }
  // Replays `samples` (one per frame at 60 Hz) and `extra` seconds more;
  // the largest |tilt| parameter seen.
  float play(const std::vector<pm_pen_sample>& samples, double extra) {
    float tilt = 0;
    const int frames = int(samples.size()) + int(extra * 60);
    for (int k = 0; k < frames; ++k) {
      if (k < int(samples.size()))
        EXPECT_EQ(pm_figure_push_samples(figure_, &samples[k], 1), PM_OK);
      EXPECT_EQ(pm_figure_update(figure_, 1 / 60.0), PM_OK);
      pm_figure_state s;
      EXPECT_EQ(pm_figure_get_state(figure_, &s), PM_OK);
      tilt = std::max({tilt, std::abs(s.tilt), std::abs(s.bend_stretch)});
    }
    return tilt;
  }
  pm_figure_state state() const {
    pm_figure_state s;
    EXPECT_EQ(pm_figure_get_state(figure_, &s), PM_OK);
    return s;
  }
  pm_package* package_ = nullptr;
  pm_figure* figure_ = nullptr;
};

// The pen held at tablet (x, y) for `seconds`, the tip down for the first `tip`.
std::vector<pm_pen_sample> held_pen(float x, float y, double seconds, double tip) {
  std::vector<pm_pen_sample> out;
  for (int k = 0; k < int(seconds * 60); ++k) {
    const bool down = k < tip * 60;
    out.push_back({k / 60.0, x, y, down ? 0.5f : 0.0f, 0, 0, down ? 1u : 0u, 1});
  }
  return out;
}

TEST_F(CApiFigure, RefusesBadArguments) {
  EXPECT_EQ(pm_figure_set_pen_mode(nullptr, PM_PEN_ABSOLUTE), PM_INVALID_ARGUMENT);
  EXPECT_EQ(pm_figure_set_pen_mode(figure_, 7), PM_INVALID_ARGUMENT);
  EXPECT_EQ(pm_figure_set_intent_filter(nullptr, 1), PM_INVALID_ARGUMENT);
  EXPECT_EQ(pm_figure_set_intent_filter(figure_, 2), PM_INVALID_ARGUMENT);
}

TEST_F(CApiFigure, AbsoluteModeWalksToTheFloorPointUnderThePen) {
  // 100 mm right of the default start point (108, 67.5) at 0.02 m/mm: 2 m
  // toward world -X (tablet +x is world -X, DESIGN §2).
  ASSERT_EQ(pm_figure_set_pen_mode(figure_, PM_PEN_ABSOLUTE), PM_OK);
  play(held_pen(208, 67.5f, 0.5, 0.2), 7);
  const pm_figure_state s = state();
  EXPECT_NEAR(s.root[0], -2, 0.15);
  EXPECT_NEAR(s.root[2], 0, 0.15);
}

TEST_F(CApiFigure, RelativeModeDoesNotMoveForAPenHeldStill) {
  play(held_pen(208, 67.5f, 0.5, 0.2), 7);
  EXPECT_LT(std::hypot(state().root[0], state().root[2]), 0.15);
}

// A hand's unaware wobble: +-10 degrees at 2 Hz for 3 s.
std::vector<pm_pen_sample> wobbling_pen() {
  std::vector<pm_pen_sample> out;
  for (int k = 0; k < 180; ++k) {
    const float swing = 10 * std::sin(2 * float(M_PI) * 2 * k / 60.0f);
    out.push_back({k / 60.0, 100, 100, 0, swing, 0.5f * swing, 0, 1});
  }
  return out;
}

TEST_F(CApiFigure, TheIntentFilterIgnoresAWobbleThePlainInterfaceFollows) {
  ASSERT_EQ(pm_figure_set_intent_filter(figure_, 1), PM_OK);
  EXPECT_EQ(play(wobbling_pen(), 0.5), 0);
  ASSERT_EQ(pm_figure_set_intent_filter(figure_, 0), PM_OK);
  std::vector<pm_pen_sample> later = wobbling_pen();
  for (pm_pen_sample& s : later) s.t += 4;
  EXPECT_GT(play(later, 0.5), 5);
}

}  // namespace
