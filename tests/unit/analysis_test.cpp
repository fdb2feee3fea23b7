// Clip analysis (DESIGN §4) on real motion capture: legs, foot contacts,
// keyframes, cycle segmentation and example parameters; and one hand-built
// clip whose contacts are worked out by hand.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>
#include <tuple>

#include "penmime/pipeline/example_parameters.h"
#include "penmime/pipeline/foot_contacts.h"
#include "penmime/pipeline/import.h"
#include "penmime/pipeline/keyframes.h"
#include "penmime/pipeline/leg_joints.h"
#include "penmime/pipeline/segmentation.h"
#include "penmime/pipeline/world_frame.h"
#include "test_support.h"

namespace penmime {
namespace {

Asset import_normalised(const std::string& path, const WorldFrameOptions& options = {}) {
  Asset asset = import_file(path);
  apply_world_frame(asset, detect_world_frame(asset, options));
  return asset;
}

Clip import_clip(const std::string& path) {
  return import_normalised(path).clips.at(0);
}

// Bandai's README: every figure starts facing +Z. Detection would snap the
// side walks, whose pelvis turns toward the travel, to face +X or -X.
Clip import_bandai(const std::string& path) {
  WorldFrameOptions options;
  options.forward = Axis::pos_z;
  return import_normalised(path, options).clips.at(0);
}

const Clip& clip_named(const Asset& asset, const std::string& name) {
  for (const Clip& c : asset.clips)
    if (c.name == name) return c;
  throw std::runtime_error("no clip " + name);
}

std::vector<FootContact> contacts_of(const Clip& clip) {
  return detect_foot_contacts(clip, find_legs(clip.skeleton));
}

std::string bandai(const std::string& content, const std::string& style, int id = 1) {
  return test::shared_data("mocap/bandai-1/dataset-1_" + content + "_" + style + "_00" +
                           std::to_string(id) + ".bvh");
}

std::string describe(const std::vector<FootContact>& contacts) {
  std::string s;
  for (const FootContact& c : contacts)
    s += (c.foot == Foot::left ? "L" : "R") + std::to_string(c.first_frame) + "-" +
         std::to_string(c.last_frame) + " ";
  return s;
}

double parameter(const std::vector<std::pair<Parameter, double>>& values, Parameter p) {
  for (const auto& [q, v] : values)
    if (q == p) return v;
  ADD_FAILURE() << "no parameter " << parameter_name(p);
  return NAN;
}

const std::vector<std::string> kStyles = {"normal",   "feminine", "old",
                                          "childish", "tired",    "active"};

// A walk cycle of every style alternates the feet, keeps one foot down at any
// time, and lasts a plausible 0.8-1.4 s.
TEST(Contacts, BandaiWalksAlternateFeet) {
  PENMIME_SHARED_OR_SKIP(dir, "mocap/bandai-1");
  for (const std::string& style : kStyles) {
    SCOPED_TRACE(style);
    const Clip clip = import_bandai(bandai("walk", style));
    const auto contacts = contacts_of(clip);
    SCOPED_TRACE(describe(contacts));
    ASSERT_GE(contacts.size(), 6u);
    for (size_t i = 1; i < contacts.size(); ++i) {
      EXPECT_NE(contacts[i].foot, contacts[i - 1].foot) << "at contact " << i;
      EXPECT_LE(contacts[i].first_frame, contacts[i - 1].last_frame + 1) << "no foot down";
    }
    const auto cycles = segment_cycles(contacts);
    ASSERT_GE(cycles.size(), 2u);
    for (const FrameRange& r : cycles) {
      EXPECT_GE((r.last - r.first) * clip.frame_time, 0.8);
      EXPECT_LE((r.last - r.first) * clip.frame_time, 1.4);
    }
  }
}

// Runs and dashes have flight phases: consecutive contacts leave a gap.
TEST(Contacts, BandaiRunsHaveFlight) {
  PENMIME_SHARED_OR_SKIP(dir, "mocap/bandai-1");
  for (const std::string style : {"normal", "childish", "active"}) {
    const auto contacts = contacts_of(import_bandai(bandai("dash", style)));
    SCOPED_TRACE(describe(contacts));
    ASSERT_GE(contacts.size(), 3u);
    for (size_t i = 1; i < contacts.size(); ++i)
      EXPECT_GT(contacts[i].first_frame, contacts[i - 1].last_frame + 1);
  }
}

// No standing mocap in the shared data: RobotExpressive's Idle is a figure
// standing still (3.3 s) and its Wave one moving its arms while standing.
TEST(Contacts, StandingClipsKeepBothFeetDown) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset robot = import_normalised(path);
  for (const std::string name : {"Idle", "Wave"}) {
    const Clip& clip = clip_named(robot, name);
    const auto contacts = contacts_of(clip);
    SCOPED_TRACE(name + ": " + describe(contacts));
    EXPECT_GE(contact_fraction(contacts, Foot::left, clip.frame_count), 0.9);
    EXPECT_GE(contact_fraction(contacts, Foot::right, clip.frame_count), 0.9);
  }
}

// The longest span of frames with no foot down after the first contact.
int longest_flight(const std::vector<FootContact>& contacts) {
  int longest = 0, down_until = -1;
  for (const FootContact& c : contacts) {
    if (down_until >= 0) longest = std::max(longest, c.first_frame - down_until - 1);
    down_until = std::max(down_until, c.last_frame);
  }
  return longest;
}

TEST(Contacts, JumpsHaveFlight) {
  PENMIME_SHARED_OR_SKIP(robot_path, "gltf/RobotExpressive.glb");
  const Asset robot = import_normalised(robot_path);
  const Clip& jump = clip_named(robot, "Jump");
  const auto contacts = contacts_of(jump);
  EXPECT_GE(longest_flight(contacts) * jump.frame_time, 0.25) << describe(contacts);
  const auto keys = propose_keyframes(ModuleKind::standing_jump, contacts, 0, jump.frame_count - 1);
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].kind, KeyframeKind::takeoff);
  EXPECT_EQ(keys[1].kind, KeyframeKind::landing);
  // CMU 131_03 "Start Hop Stop" leaves the ground; its walk 131_01 never for as long.
  PENMIME_SHARED_OR_SKIP(hop_path, "mocap/cmu/131_03.bvh");
  const Clip hop = import_clip(hop_path);
  EXPECT_GE(longest_flight(contacts_of(hop)) * hop.frame_time, 0.2) << describe(contacts_of(hop));
}

// Every style's walk, run and dash cycle, cut at the right foot, has one
// locomotion sequence: the downs of DESIGN §4's walk sequence.
TEST(Keyframes, BandaiWalkAndRunCyclesShareTheLocomotionSequence) {
  PENMIME_SHARED_OR_SKIP(dir, "mocap/bandai-1");
  std::vector<ExampleKeyframes> examples;
  for (const std::string& style : kStyles)
    for (const auto& [content, id] : {std::pair{"walk", 1}, {"walk", 2}, {"run", 1}, {"dash", 1}}) {
      const Clip clip = import_bandai(bandai(content, style, id));
      const auto contacts = contacts_of(clip);
      const auto cycles = segment_cycles(contacts, Foot::right);
      if (cycles.empty()) continue;  // walk_normal_002 is a single 1 s step
      const FrameRange r = cycles[cycles.size() / 2];
      examples.push_back({content + ("_" + style) + std::to_string(id),
                          propose_keyframes(ModuleKind::locomotion, contacts, r.first, r.last)});
    }
  ASSERT_GE(examples.size(), 20u);
  using K = KeyframeKind;
  EXPECT_EQ(module_sequence(examples),
            (std::vector<K>{K::right_down, K::left_down, K::right_down}));
  for (const SequenceProblem& p : check_sequences(examples))
    ADD_FAILURE() << p.example << ": " << p.message;
}

TEST(Keyframes, SequenceCheckNamesTheFirstDivergence) {
  using K = KeyframeKind;
  const std::vector<ClipKeyframe> good = {
      {10, K::right_down}, {12, K::left_up}, {27, K::left_down}};
  const std::vector<ExampleKeyframes> examples = {
      {"a", good},
      {"b", good},
      {"swapped", {{10, K::right_down}, {12, K::left_down}, {27, K::left_up}}},
      {"short", {{10, K::right_down}, {12, K::left_up}}},
      {"long", {{10, K::right_down}, {12, K::left_up}, {27, K::left_down}, {30, K::right_up}}}};
  const auto problems = check_sequences(examples);
  ASSERT_EQ(problems.size(), 3u);
  EXPECT_EQ(problems[0].example, "swapped");
  EXPECT_EQ(problems[0].message, "expected left_up, found left_down at frame 12");
  EXPECT_EQ(problems[0].frame, 12);
  EXPECT_EQ(problems[1].message, "missing left_down after frame 12");
  EXPECT_EQ(problems[2].message, "unexpected right_up at frame 30 after the end of the sequence");
}

// Cycles run from a foot's down to its next down, in order, one touching the next.
TEST(Segmentation, CyclesStartAndEndAtTheSameFootsDown) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/bandai-2/dataset-2_walk_normal_001.bvh");
  const auto contacts = contacts_of(import_clip(path));
  const auto cycles = segment_cycles(contacts, Foot::left);
  ASSERT_GE(cycles.size(), 5u);
  const auto left_down_at = [&](int frame) {
    return std::any_of(contacts.begin(), contacts.end(), [&](const FootContact& c) {
      return c.foot == Foot::left && c.first_frame == frame;
    });
  };
  for (size_t i = 0; i < cycles.size(); ++i) {
    EXPECT_TRUE(left_down_at(cycles[i].first) && left_down_at(cycles[i].last));
    EXPECT_LT(cycles[i].first, cycles[i].last);
    if (i > 0) {
      EXPECT_GE(cycles[i].first, cycles[i - 1].last);
    }
  }
}

TEST(Parameters, WalkIsSlowerThanRunIsSlowerThanDash) {
  PENMIME_SHARED_OR_SKIP(dir, "mocap/bandai-1");
  for (const std::string& style : kStyles) {
    SCOPED_TRACE(style);
    std::vector<double> speeds;
    for (const std::string content : {"walk", "run", "dash"}) {
      const Clip clip = import_bandai(bandai(content, style));
      const auto p = compute_parameters(clip, ModuleKind::locomotion, 0, clip.frame_count - 1);
      ASSERT_EQ(p.size(), module_parameters(ModuleKind::locomotion).size());
      speeds.push_back(parameter(p, Parameter::speed));
      if (content == "walk") {
        EXPECT_LT(std::abs(parameter(p, Parameter::angle)), 3.0) << "a straight walk turns";
        EXPECT_GT(speeds.back(), 0.5);
        EXPECT_LT(speeds.back(), 1.6);
      }
    }
    EXPECT_LT(speeds[0], speeds[1]);
    EXPECT_LT(speeds[1], speeds[2]);
  }
}

// Bandai's walk-turn-left goes from heading +X to -Z (about 90° counter-clockwise
// seen from above); walk-turn-right from +Z to -X.
TEST(Parameters, TurnAnglesArePositiveToTheLeft) {
  PENMIME_SHARED_OR_SKIP(dir, "mocap/bandai-2");
  for (int id = 1; id <= 3; ++id) {
    for (const auto& [content, module, sign] :
         {std::tuple{"walk-turn-left", ModuleKind::turn_left, 1.0},
          std::tuple{"walk-turn-right", ModuleKind::turn_right, -1.0}}) {
      const Clip clip =
          import_clip(dir + "/dataset-2_" + content + "_normal_00" + std::to_string(id) + ".bvh");
      const double a =
          parameter(compute_parameters(clip, module, 0, clip.frame_count - 1), Parameter::angle);
      EXPECT_NEAR(a, sign * 92.0, 20.0) << clip.name;
    }
  }
}

// walk-back keeps facing +Z while moving along -Z. Bandai's walk-left and
// walk-right are turned walks (the pelvis turns 51-79° toward the travel,
// README), so measured from the figure's facing they point nearly ahead.
TEST(Parameters, StepAnglesFollowTheFacing) {
  PENMIME_SHARED_OR_SKIP(dir, "mocap/bandai-1");
  for (const std::string& style : kStyles) {
    SCOPED_TRACE(style);
    const Clip back = import_bandai(bandai("walk-back", style));
    const double a = parameter(
        compute_parameters(back, ModuleKind::step_back, 0, back.frame_count - 1), Parameter::angle);
    EXPECT_NEAR(a, 180.0, 25.0);  // step_back angles are in [0, 360)
    for (const std::string side : {"walk-left", "walk-right"}) {
      const Clip clip = import_bandai(bandai(side, style));
      EXPECT_LT(std::abs(parameter(
                    compute_parameters(clip, ModuleKind::step_left, 0, clip.frame_count - 1),
                    Parameter::angle)),
                60.0);
    }
  }
}

// A hand-built figure at 30 fps: hips at 0.9 m, legs straight down (ankle at
// 0.08 m, toe at 0.03 m ahead of it), facing +Z. Hip to ankle is 0.82 m.
Clip stick_figure(int frames) {
  Clip c;
  c.name = "stick";
  c.skeleton.names = {"Hips",   "Spine",      "Neck",       "UpperLeg_L", "LowerLeg_L", "Foot_L",
                      "Toes_L", "UpperLeg_R", "LowerLeg_R", "Foot_R",     "Toes_R"};
  c.skeleton.parents = {-1, 0, 1, 0, 3, 4, 5, 0, 7, 8, 9};
  c.skeleton.rest_offsets = {{0, 0.9f, 0},  {0, 0.2f, 0},   {0, 0.3f, 0},       {0.1f, 0, 0},
                             {0, -0.4f, 0}, {0, -0.42f, 0}, {0, -0.05f, 0.12f}, {-0.1f, 0, 0},
                             {0, -0.4f, 0}, {0, -0.42f, 0}, {0, -0.05f, 0.12f}};
  c.frame_time = 1.0 / 30.0;
  c.allocate(frames, false);
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < c.joint_count(); ++j) {
      c.rotations[f * c.joint_count() + j] = Eigen::Quaternionf::Identity();
      c.translations[f * c.joint_count() + j] = c.skeleton.rest_offsets[j];
    }
  return c;
}

void lift(Clip& c, int joint, int first, int last, float height) {
  for (int f = first; f <= last; ++f) c.translations[f * c.joint_count() + joint].y() += height;
}

TEST(Synthetic, LegsAreFoundByName) {
  const auto legs = find_legs(stick_figure(1).skeleton);
  EXPECT_EQ(legs[0].hip, 3);
  EXPECT_EQ(legs[0].knee, 4);
  EXPECT_EQ(legs[0].ankle, 5);
  EXPECT_EQ(legs[0].toe, 6);
  EXPECT_EQ(legs[1].hip, 7);
  EXPECT_EQ(legs[1].toe, 10);
  Skeleton armless;
  armless.names = {"Hips", "Spine"};
  armless.parents = {-1, 0};
  armless.rest_offsets.assign(2, Eigen::Vector3f::Zero());
  EXPECT_THROW(find_legs(armless), std::runtime_error);
}

// The left leg rises 15 cm for frames 10-19 and 10 cm at frame 25. Worked by
// hand with central-difference speeds (0.15 m over 2 frames = 2.25 m/s, above
// the 1.5 x 0.82 = 1.23 m/s off speed): frame 9 and frame 20 move too fast to
// be down, frame 21 is still again. The 10 cm blip at frame 25 lifts frames
// 24-26 (1.5 m/s); the default 0.06 s gap filter (2 frames) keeps that 3-frame
// gap, a 0.12 s one (4 frames) closes it. The right foot never moves.
TEST(Synthetic, ContactsWorkedOutByHand) {
  Clip c = stick_figure(30);
  lift(c, 3, 10, 19, 0.15f);
  lift(c, 3, 25, 25, 0.10f);
  const auto legs = find_legs(c.skeleton);
  EXPECT_EQ(describe(detect_foot_contacts(c, legs)), "L0-8 R0-29 L21-23 L27-29 ");
  EXPECT_EQ(describe(detect_foot_contacts(c, legs, {.min_duration = 0.12})), "L0-8 R0-29 L21-29 ");
  // turn_left keeps the ups (locomotion aligns on the downs only).
  const auto keys = propose_keyframes(ModuleKind::turn_left, detect_foot_contacts(c, legs), 5, 29);
  ASSERT_EQ(keys.size(), 4u);  // no down at frame 0, no up of the right foot still down at 29
  EXPECT_EQ(keys[0].kind, KeyframeKind::left_up);
  EXPECT_EQ(keys[0].frame, 9);  // the first frame off the ground
  EXPECT_EQ(keys[1].kind, KeyframeKind::left_down);
  EXPECT_EQ(keys[1].frame, 21);
}

// Both feet up for frames 10-19: a standing jump from frame 8 to frame 21.
TEST(Synthetic, JumpAndStepParameters) {
  Clip c = stick_figure(30);
  lift(c, 0, 10, 19, 0.3f);
  const auto contacts = detect_foot_contacts(c, find_legs(c.skeleton));
  const auto keys = propose_keyframes(ModuleKind::standing_jump, contacts, 0, 29);
  ASSERT_EQ(keys.size(), 2u);
  EXPECT_EQ(keys[0].frame, 8);
  EXPECT_EQ(keys[1].frame, 21);
  EXPECT_NEAR(parameter(compute_parameters(c, ModuleKind::standing_jump, 0, 29), Parameter::height),
              0.3, 1e-5);

  Clip step = stick_figure(31);
  for (int f = 0; f < 31; ++f) step.translations[f * step.joint_count()].x() += f * 0.01f;
  EXPECT_NEAR(parameter(compute_parameters(step, ModuleKind::step_left, 0, 30), Parameter::angle),
              90.0, 1e-3);  // +X is the left of a figure facing +Z
  const auto loco = compute_parameters(step, ModuleKind::locomotion, 0, 30);
  EXPECT_NEAR(parameter(loco, Parameter::speed), 0.3, 1e-4);  // 0.3 m in 1 s
  EXPECT_NEAR(parameter(loco, Parameter::tilt), 0.0, 1e-4);
  EXPECT_NEAR(parameter(loco, Parameter::duck), 0.0, 1e-4);

  Clip turn = stick_figure(31);
  for (int f = 0; f < 31; ++f)
    turn.rotations[f * turn.joint_count()] = Eigen::Quaternionf(
        Eigen::AngleAxisf(f / 30.0f * std::numbers::pi_v<float>, Eigen::Vector3f::UnitY()));
  EXPECT_NEAR(parameter(compute_parameters(turn, ModuleKind::turn_left, 0, 30), Parameter::angle),
              180.0, 1e-2);  // summed frame by frame, so a half turn keeps its sign
}

// The spine bends 20 degrees forward from frame 10 on, while standing.
TEST(Synthetic, StandingLean) {
  Clip c = stick_figure(20);
  for (int f = 10; f < 20; ++f)
    c.rotations[f * c.joint_count() + 1] = Eigen::Quaternionf(
        Eigen::AngleAxisf(20.0f * std::numbers::pi_v<float> / 180, Eigen::Vector3f::UnitX()));
  const auto p = compute_parameters(c, ModuleKind::standing, 0, 19);
  // The neck moves 0.3 m along the leaning bone, 0.2 m above the hips.
  const double a = 20.0 * std::numbers::pi / 180;
  const double expected =
      std::atan2(0.3 * std::sin(a), 0.2 + 0.3 * std::cos(a)) * 180 / std::numbers::pi;
  EXPECT_NEAR(parameter(p, Parameter::bend_stretch), expected, 1e-3);
  EXPECT_NEAR(parameter(p, Parameter::tilt), 0.0, 1e-3);
  EXPECT_NEAR(parameter(p, Parameter::duck), 0.0, 1e-4);
}

}  // namespace
}  // namespace penmime
