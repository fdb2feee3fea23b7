// The editor's emulated pens (editor/pen_emulation.h): a mouse drag or a
// gamepad stick gives the tablet motion, tilt and pressure the mapping
// promises, and a quick trigger squeeze or middle click makes the studio
// figure jump through the real pen interface. Also the preview's replay and
// the recorded performance's motion.

#include <gtest/gtest.h>

#include <filesystem>

#include "pen_emulation.h"
#include "pen_preview.h"
#include "penmime/package.h"
#include "test_support.h"

namespace penmime::editor {
namespace {

constexpr double kFrame = 1.0 / 60;

TEST(MousePen, LeftDragMovesThePenInTabletMillimetres) {
  MousePen pen;
  const float mm = pen.mapping().mm_per_pixel;
  PenSample s = pen.update(0, {.left = true});
  EXPECT_TRUE(s.in_range);
  EXPECT_FLOAT_EQ(s.x, kTabletCentre);
  // Screen right is tablet +x, screen down is tablet +y (toward the user).
  s = pen.update(kFrame, {.left = true, .dx = 40, .dy = -100});
  EXPECT_FLOAT_EQ(s.x, kTabletCentre + 40 * mm);
  EXPECT_FLOAT_EQ(s.y, kTabletCentre - 100 * mm);
  EXPECT_FLOAT_EQ(s.pressure, 0);
  EXPECT_FLOAT_EQ(s.tilt_x, 0);
  // Lifted: out of range, and the next stroke starts at the centre again.
  s = pen.update(2 * kFrame, {});
  EXPECT_FALSE(s.in_range);
  s = pen.update(3 * kFrame, {.left = true});
  EXPECT_FLOAT_EQ(s.y, kTabletCentre);
}

TEST(MousePen, RightDragTiltsWithoutMoving) {
  MousePen pen;
  pen.update(0, {.right = true});
  // 120 px right and 80 px down at 0.25 degrees per pixel: the top leans
  // right by 30 degrees and toward the user by 20.
  const PenSample s = pen.update(kFrame, {.right = true, .dx = 120, .dy = 80});
  EXPECT_FLOAT_EQ(s.tilt_x, 30);
  EXPECT_FLOAT_EQ(s.tilt_y, 20);
  EXPECT_FLOAT_EQ(s.x, kTabletCentre);
  EXPECT_FLOAT_EQ(s.y, kTabletCentre);
  // Far beyond the limit: clamped.
  EXPECT_FLOAT_EQ(pen.update(2 * kFrame, {.right = true, .dx = 10000}).tilt_x,
                  pen.mapping().max_tilt);
}

TEST(MousePen, WheelSetsThePressureAndTheMiddleButtonPressesFully) {
  MousePen pen;
  PenSample s = pen.update(0, {.left = true, .wheel = 4});
  EXPECT_FLOAT_EQ(s.pressure, 0.2f);
  EXPECT_EQ(s.buttons & 1u, 1u);
  s = pen.update(kFrame, {.left = true, .wheel = -10});
  EXPECT_FLOAT_EQ(s.pressure, 0);
  s = pen.update(2 * kFrame, {.middle = true});
  EXPECT_TRUE(s.in_range);
  EXPECT_FLOAT_EQ(s.pressure, 1);
}

TEST(GamepadPen, FullStickForOneSecondMovesByTheConfiguredSpeed) {
  GamepadPen pen;
  PenSample s;
  for (int k = 1; k <= 60; ++k) s = pen.update(k * kFrame, kFrame, {.left_y = -1});
  // Stick up: away from the user, tablet -y.
  EXPECT_NEAR(s.y, kTabletCentre - pen.mapping().speed, 1e-3);
  EXPECT_NEAR(s.x, kTabletCentre, 1e-6);
  EXPECT_TRUE(s.in_range);
  EXPECT_FLOAT_EQ(s.pressure, 0);
}

TEST(GamepadPen, DeadZoneRightStickAndTriggers) {
  GamepadPen pen;
  PenSample s = pen.update(kFrame, kFrame, {.left_x = 0.1f, .right_x = 1, .right_y = -0.5f});
  EXPECT_FLOAT_EQ(s.x, kTabletCentre) << "inside the dead zone: no motion";
  EXPECT_FLOAT_EQ(s.tilt_x, pen.mapping().max_tilt);
  EXPECT_LT(s.tilt_y, 0);
  EXPECT_GT(s.tilt_y, -pen.mapping().max_tilt);
  s = pen.update(2 * kFrame, kFrame, {.left_trigger = -1, .right_trigger = 1});
  EXPECT_FLOAT_EQ(s.pressure, 1);
  s = pen.update(3 * kFrame, kFrame, {});
  EXPECT_FLOAT_EQ(s.pressure, 0);
}

TEST(GamepadPen, FarTravelLiftsThePenAndBringsItBack) {
  GamepadPen pen;
  bool lifted = false;
  PenSample s;
  // 9 m at 100 mm/s is 90 s; 100 s of full stick must come back near the centre.
  for (int k = 1; k <= 6000; ++k) {
    s = pen.update(k * kFrame, kFrame, {.left_x = 1});
    lifted |= !s.in_range;
    ASSERT_LT(std::abs(s.x), 10000) << "the pen interface would drop this sample";
  }
  EXPECT_TRUE(lifted);
  EXPECT_TRUE(s.in_range);
}

class StudioFigure : public ::testing::Test {
 protected:
  void SetUp() override {
    if (!std::filesystem::exists(PENMIME_STUDIO_PACKAGE))
      GTEST_SKIP() << "the studio package is not built: " PENMIME_STUDIO_PACKAGE;
    package_ = load_package_file(PENMIME_STUDIO_PACKAGE);
    ASSERT_TRUE(package_) << package_.error;
  }
  PackageLoadResult package_;
};

// Frames of a figure fed one emulated sample per frame; true once it jumps.
template <typename Sample>
bool jumps_within(const MotionSet& set, int frames, Sample sample) {
  Figure figure(set);
  for (int k = 1; k <= frames; ++k) {
    const PenSample s = sample(k);
    figure.update(kFrame, std::span(&s, 1));
    if (is_jump(figure.module())) return true;
  }
  return false;
}

TEST_F(StudioFigure, QuickTriggerSqueezeReleaseJumps) {
  GamepadPen pen;
  // Rest 0.5 s, squeeze for 0.1 s, release, rest 1.5 s.
  auto squeeze = [&](int k) {
    const float trigger = k > 30 && k <= 36 ? 1.0f : -1.0f;
    return pen.update(k * kFrame, kFrame, {.right_trigger = trigger});
  };
  EXPECT_TRUE(jumps_within(*package_.set, 120, squeeze));
}

TEST_F(StudioFigure, HeldTriggerDucksWithoutJumping) {
  GamepadPen pen;
  Figure figure(*package_.set);
  for (int k = 1; k <= 240; ++k) {
    const float trigger = k > 30 && k <= 180 ? 1.0f : -1.0f;
    const PenSample s = pen.update(k * kFrame, kFrame, {.right_trigger = trigger});
    figure.update(kFrame, std::span(&s, 1));
    EXPECT_FALSE(is_jump(figure.module())) << "frame " << k;
    if (k == 180) {
      EXPECT_GT(figure.parameters()[int(Parameter::duck)], 0.2f) << "held pressure ducks";
    }
  }
}

TEST_F(StudioFigure, QuickMiddleClickJumps) {
  MousePen pen;
  auto click = [&](int k) {
    return pen.update(k * kFrame, {.left = k <= 30, .middle = k > 30 && k <= 36});
  };
  EXPECT_TRUE(jumps_within(*package_.set, 120, click));
}

TEST_F(StudioFigure, StickForwardWalksForward) {
  GamepadPen pen;
  Figure figure(*package_.set);
  for (int k = 1; k <= 180; ++k) {
    const PenSample s = pen.update(k * kFrame, kFrame, {.left_y = -0.6f});
    figure.update(kFrame, std::span(&s, 1));
  }
  EXPECT_EQ(figure.module(), ModuleKind::locomotion);
  EXPECT_GT(figure.character_frame().ground_position.y(), 1.0f) << "world +Z is forward";
}

TEST_F(StudioFigure, PerformanceMotionCoversTheTraceAndComesToRest) {
  GamepadPen pen;
  std::vector<PenSample> samples;
  for (int k = 0; k < 120; ++k) samples.push_back(pen.update(k * kFrame, kFrame, {.left_y = -1}));
  const Clip motion = performance_motion(*package_.set, samples, {0, performance_frames(samples)});
  // 2 s of samples (119 frames apart) plus the second that settles the figure.
  EXPECT_NEAR(motion.frame_count, 179, 1);
  EXPECT_EQ(motion.joint_count(), package_.set->skeleton.joint_count());
  // The root travels forward (+Z).
  const int root = 0;
  EXPECT_GT(motion.translation(motion.frame_count - 1, root).z(),
            motion.translation(0, root).z() + 1.0f);
}

TEST(PenPreviewSync, ASetWithoutExamplesGivesAReasonNotAFigure) {
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("preview-empty-" + std::to_string(::getpid()) + ".pmset.sqlite"))
                               .string();
  const test::CommandResult made = test::run_penmime("set new '" + path + "' --name empty");
  ASSERT_EQ(made.exit_code, 0) << made.err;
  {
    Document document(path);
    PenPreview preview;
    EXPECT_FALSE(preview.sync(document));
    EXPECT_EQ(preview.figure(), nullptr);
    EXPECT_FALSE(preview.error().empty());
  }
  std::filesystem::remove(path);
}

TEST(PenPreviewSync, TheStudioSetStandsReadyAndFollowsEdits) {
  if (!std::filesystem::exists(PENMIME_STUDIO_SET))
    GTEST_SKIP() << "the studio set is not built: " PENMIME_STUDIO_SET;
  Document document(PENMIME_STUDIO_SET);
  PenPreview preview;
  ASSERT_TRUE(preview.sync(document)) << preview.error();
  EXPECT_EQ(preview.figure()->module(), ModuleKind::standing);
  const Figure* first = preview.figure();
  EXPECT_TRUE(preview.sync(document));
  EXPECT_EQ(preview.figure(), first) << "no change, no new assembly";
  // A parameter typed in is a change of the set: the preview assembles it again.
  const ExampleRecord walk =
      document.contents().examples.at(0);  // a copy: apply() rereads the contents
  document.apply(set_parameter(walk.name, module_parameters(walk.module).front(), 0.123));
  ASSERT_TRUE(preview.sync(document)) << preview.error();
  float value = -1;
  for (const Module& m : preview.motion_set()->modules)
    for (const Example& e : m.examples)
      if (e.name == walk.name) value = e.parameters.front();
  EXPECT_FLOAT_EQ(value, 0.123f) << "the preview blends the edited set";
  // The rebuilt figure carries on where the old one stood, not at the origin.
  PenSample stroke;
  stroke.in_range = true;
  stroke.pressure = 0.5f;
  for (int k = 1; k <= 120; ++k) {
    stroke.t = k * kFrame;
    stroke.y = -65 * static_cast<float>(stroke.t);  // mm, away from the user: walks forward
    preview.update(kFrame, std::span(&stroke, 1));
  }
  const CharacterFrame before = preview.figure()->character_frame();
  ASSERT_GT(before.ground_position.norm(), 0.3f) << "the stroke should have moved the figure";
  document.apply(set_parameter(walk.name, module_parameters(walk.module).front(), 0.124));
  ASSERT_TRUE(preview.sync(document)) << preview.error();
  EXPECT_LT((preview.figure()->character_frame().ground_position - before.ground_position).norm(),
            1e-5f);
  EXPECT_NEAR(preview.figure()->character_frame().yaw, before.yaw, 1e-5f);
  preview.start_recording();
  PenSample s;
  s.in_range = true;
  for (int k = 1; k <= 3; ++k) {
    s.t = 10 + k * kFrame;
    preview.update(kFrame, std::span(&s, 1));
  }
  preview.stop_recording();
  ASSERT_EQ(preview.performance().size(), 3u);
  EXPECT_DOUBLE_EQ(preview.performance().front().t, 0) << "a recorded trace starts at 0";
}

// The trimmed export and the scrubbed preview step the figure alike: the
// motion's frames are the poses seek shows, forward or back.
TEST(PenPreviewSeek, TheScrubbedPoseIsTheExportedOne) {
  if (!std::filesystem::exists(PENMIME_STUDIO_SET))
    GTEST_SKIP() << "the studio set is not built: " PENMIME_STUDIO_SET;
  Document document(PENMIME_STUDIO_SET);
  PenPreview preview;
  ASSERT_TRUE(preview.sync(document)) << preview.error();
  std::vector<PenSample> stroke(120);
  for (int k = 0; k < 120; ++k) {
    stroke[k].t = k * kFrame;
    stroke[k].in_range = true;
    stroke[k].pressure = 0.5f;
    stroke[k].y = -65 * static_cast<float>(stroke[k].t);  // walks forward
  }
  preview.set_performance(stroke);
  EXPECT_EQ(preview.trim().last, performance_frames(stroke)) << "a new performance is whole";
  preview.set_trim({30, 90});
  const Clip motion =
      performance_motion(*preview.motion_set(), preview.performance(), preview.trim());
  ASSERT_EQ(motion.frame_count, 61);
  const auto root = [&] { return preview.figure()->world_transforms()[0].translation(); };
  preview.seek(90);
  preview.seek(30);  // back: simulated again from the start
  EXPECT_LT((root() - motion.translation(0, 0)).norm(), 1e-5f);
  EXPECT_NEAR(preview.seek(60).size(), 30, 1) << "forward: 30 frames on, a sample each";
  EXPECT_LT((root() - motion.translation(30, 0)).norm(), 1e-5f);
  EXPECT_GT(motion.translation(60, 0).z(), motion.translation(0, 0).z() + 0.3f) << "it walked";
  // The trace of the trim: the samples in 0.5..1.5 s, from 0.
  const std::vector<PenSample> trace = trim_trace(stroke, preview.trim());
  ASSERT_EQ(trace.size(), 61u);
  EXPECT_DOUBLE_EQ(trace.front().t, 0);
  EXPECT_NEAR(trace.back().t, 1.0, 1e-9);
  EXPECT_FLOAT_EQ(trace.front().y, stroke[30].y);
  preview.set_trim({500, 10});
  EXPECT_EQ(preview.trim().first, performance_frames(stroke) - 1) << "clamped into the motion";
  EXPECT_EQ(preview.trim().last, performance_frames(stroke));
}

TEST(TraceReplay, HandsOverSamplesAsTheClockPasses) {
  std::vector<PenSample> samples(10);
  for (int k = 0; k < 10; ++k) samples[k].t = 5 + 0.1 * k;
  TraceReplay replay(samples);
  EXPECT_EQ(replay.take(0.05).size(), 1u);
  EXPECT_EQ(replay.take(0.35).size(), 3u);
  EXPECT_EQ(replay.taken(), 4u);
  EXPECT_EQ(replay.take(100).size(), 6u);
  EXPECT_EQ(replay.taken(), samples.size());
}

}  // namespace
}  // namespace penmime::editor
