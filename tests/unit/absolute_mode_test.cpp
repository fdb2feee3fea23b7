// The engine's side of absolute pen mode (issue 23): when the current
// module can next be left, on the studio set.

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>

#include "penmime/motion_engine.h"
#include "penmime/package.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
constexpr double kFps = 60;

const MotionSet& studio() {
  static const PackageLoadResult package = load_package_file(PENMIME_STUDIO_PACKAGE);
  EXPECT_TRUE(package) << package.error;
  return *package.set;
}

class AbsoluteMode : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!fs::exists(PENMIME_STUDIO_PACKAGE))
      GTEST_SKIP() << "the studio package is not built: " PENMIME_STUDIO_PACKAGE;
  }
};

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

}  // namespace
}  // namespace penmime
