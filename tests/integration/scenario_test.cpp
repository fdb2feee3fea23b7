// The paper's behaviours end to end: each pen trace in tests/traces/ replayed
// by `penmime run` on the default studio package, checked on the DESIGN §8 log.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <nlohmann/json.hpp>

#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

struct Log {
  std::vector<json> frames, events;

  double first_event_time(const std::string& event, const std::string& to = "") const {
    for (const json& e : events)
      if (e["event"] == event && (to.empty() || e.value("to", "") == to)) return e["t"];
    return NAN;
  }
  bool any_frame(const std::function<bool(const json&)>& f) const {
    return std::any_of(frames.begin(), frames.end(), f);
  }
  const json& at(double t) const {
    for (const json& f : frames)
      if (f["t"].get<double>() >= t) return f;
    return frames.back();
  }
  double yaw_change() const {
    return frames.back()["yaw"].get<double>() - frames.front()["yaw"].get<double>();
  }
};

Log replay(const std::string& trace) {
  const std::string log =
      (fs::temp_directory_path() / ("penmime-scenario-" + trace + ".jsonl")).string();
  const auto r = test::run_penmime("run '" PENMIME_STUDIO_PACKAGE "' --pen '" PENMIME_TRACES "/" +
                                   trace + ".pen.csv' --log '" + log + "'");
  EXPECT_EQ(r.exit_code, 0) << r.err;
  Log out;
  std::ifstream in(log);
  for (std::string line; std::getline(in, line);) {
    json j = json::parse(line);
    (j.contains("event") ? out.events : out.frames).push_back(std::move(j));
  }
  fs::remove(log);
  EXPECT_FALSE(out.frames.empty()) << trace;
  return out;
}

double x_of(const json& f) {
  return f["root"][0];
}
double z_of(const json& f) {
  return f["root"][2];
}

class Scenario : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_PACKAGE))
      GTEST_SKIP() << "the studio package is not built: " PENMIME_STUDIO_PACKAGE;
  }
};

TEST_F(Scenario, HoveringStillStands) {
  const Log log = replay("hover_still");
  for (const json& f : log.frames) EXPECT_EQ(f["module"], "standing") << f["t"];
  EXPECT_LT(std::hypot(x_of(log.frames.back()), z_of(log.frames.back())), 0.05);
}

TEST_F(Scenario, SlowStrokeWalksFastStrokeRunsFaster) {
  const Log walk = replay("slow_stroke"), run = replay("fast_stroke");
  for (const Log* log : {&walk, &run}) {
    EXPECT_TRUE(log->any_frame([](const json& f) { return f["module"] == "locomotion"; }));
    EXPECT_EQ(log->frames.back()["module"], "standing");  // the stroke ended
  }
  // Average forward speed while the pen moves (0.5 s to the end of the stroke).
  const double walk_speed = (z_of(walk.at(4.5)) - z_of(walk.at(1.5))) / 3.0;
  const double run_speed = (z_of(run.at(3.5)) - z_of(run.at(1.5))) / 2.0;
  EXPECT_GT(walk_speed, 0.6);
  EXPECT_LT(walk_speed, 1.4);
  EXPECT_GT(run_speed, 1.5 * walk_speed);
}

TEST_F(Scenario, CurvedStrokeCurvesTheSameWay) {
  const Log log = replay("curved_left_stroke");
  EXPECT_GT(log.yaw_change(), 45.0);  // positive yaw = turning left (DESIGN §2)
}

TEST_F(Scenario, StrokeOppositeToTheFacingTurnsAround) {
  const Log log = replay("opposite_stroke");
  const bool turned = !std::isnan(log.first_event_time("transition", "turn_left")) ||
                      !std::isnan(log.first_event_time("transition", "turn_right"));
  EXPECT_TRUE(turned);
  EXPECT_GT(std::abs(log.yaw_change()), 120.0);
}

TEST_F(Scenario, PressAndHoldDucksWithoutJumping) {
  const Log log = replay("press_and_hold");
  EXPECT_TRUE(log.any_frame([](const json& f) { return f["params"]["duck"].get<double>() > 0.2; }));
  EXPECT_TRUE(std::isnan(log.first_event_time("jump")));
}

TEST_F(Scenario, QuickPressReleaseJumps) {
  const Log log = replay("quick_press_release");
  const double jump = log.first_event_time("jump");
  ASSERT_FALSE(std::isnan(jump));
  EXPECT_FALSE(std::isnan(log.first_event_time("transition", "standing_jump")));
  std::cout << "[ latency ] press-release -> jump " << jump - 0.64 << " s\n";
}

TEST_F(Scenario, SidewaysFromStandingStepsKeepingTheFacing) {
  struct Case {
    const char* trace;
    const char* module;
    double dx, dz;  // sign of the displacement expected (figure faces +Z; its left is +X)
  };
  for (const Case& c :
       {Case{"sideways_left", "step_left", 1, 0}, Case{"sideways_right", "step_right", -1, 0},
        Case{"toward_user", "step_back", 0, -1}}) {
    SCOPED_TRACE(c.trace);
    const Log log = replay(c.trace);
    const double start = log.first_event_time("transition", c.module);
    ASSERT_FALSE(std::isnan(start));
    std::cout << "[ latency ] " << c.trace << ": stroke -> " << c.module << " " << start - 0.5
              << " s\n";
    EXPECT_LT(std::abs(log.yaw_change()), 15.0);
    const json& end = log.frames.back();
    if (c.dx != 0) EXPECT_GT(c.dx * x_of(end), 0.1);
    if (c.dz != 0) EXPECT_GT(c.dz * z_of(end), 0.1);
  }
}

TEST_F(Scenario, SlightForwardThenSidewaysTurns) {
  const Log log = replay("forward_then_sideways");
  EXPECT_FALSE(std::isnan(log.first_event_time("transition", "turn_left")));
  EXPECT_GT(log.yaw_change(), 30.0);
}

TEST_F(Scenario, PenTiltLeansTheFigure) {
  const Log log = replay("pen_tilt");
  EXPECT_GT(log.at(1.5)["params"]["bend_stretch"].get<double>(), 10);  // leaning away: bend
  EXPECT_GT(log.at(3.0)["params"]["tilt"].get<double>(), 10);          // leaning right: tilt right
  const json& walking = log.at(5.0);
  EXPECT_EQ(walking["module"], "locomotion");
  EXPECT_LT(walking["params"]["bend_stretch"].get<double>(), -10);  // leaning back: stretch
}

TEST_F(Scenario, PenLeavingRangeStops) {
  const Log log = replay("leaves_range");
  EXPECT_EQ(log.at(2.2)["module"], "locomotion");
  EXPECT_EQ(log.frames.back()["module"], "standing");
  EXPECT_EQ(log.frames.back()["params"]["speed"].get<double>(), 0.0);
}

}  // namespace
}  // namespace penmime
