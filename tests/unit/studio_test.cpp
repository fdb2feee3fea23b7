// The default `studio` motion set (issue 7): what a new user gets in their
// first minute. The clips are read back the way the pipeline reads any BVH
// file, and the pipeline's own analysis must find in them what the generator
// meant: the keyframe sequence of each module, the speeds, turns and jump
// heights; and they must look like a person: feet that stay put, knees and
// elbows that bend the right way, legs that never pass through each other.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <numbers>

#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/example_parameters.h"
#include "penmime/pipeline/foot_contacts.h"
#include "penmime/pipeline/keyframes.h"
#include "penmime/pipeline/leg_joints.h"
#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/root_motion.h"
#include "penmime/pipeline/segmentation.h"
#include "penmime/pipeline/studio_motions.h"
#include "penmime/pipeline/world_frame.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using Eigen::Vector3f;
using studio::StudioExample;

constexpr double kDegrees = 180.0 / std::numbers::pi;

// What motionsets/studio/recipe.json states about every clip: centimetres, +Y up, facing +Z.
WorldFrameOptions recipe_frame() {
  WorldFrameOptions o;
  o.metres_per_unit = 0.01;
  o.up = Axis::pos_y;
  o.forward = Axis::pos_z;
  return o;
}

// An example as the pipeline sees it: written as BVH, read back, normalised
// to metres, and analysed (contacts; the cycle for locomotion).
struct Analysed {
  const StudioExample* example;
  Clip clip;
  std::array<Leg, 2> legs;
  std::vector<FootContact> contacts;
  FrameRange range;
  std::vector<Vector3f> world;  // frame-major joint positions, metres

  Vector3f at(int frame, const std::string& joint) const {
    return world[static_cast<size_t>(frame) * clip.joint_count() + clip.skeleton.find(joint)];
  }
};

class StudioSet : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    examples_ = new std::vector<StudioExample>(studio::studio_examples());
    analysed_ = new std::vector<Analysed>();
    for (const StudioExample& e : *examples_) {
      Asset asset = parse_bvh(format_bvh(e.clip), e.name + ".bvh");
      apply_world_frame(asset, detect_world_frame(asset, recipe_frame()));
      Analysed a{&e, asset.clips.at(0), {}, {}, {e.first_frame, e.last_frame}, {}};
      a.legs = find_legs(a.clip.skeleton);
      a.contacts = detect_foot_contacts(a.clip, a.legs);
      if (e.module == ModuleKind::locomotion) {
        const std::vector<FrameRange> cycles = segment_cycles(a.contacts, Foot::right);
        if (cycles.size() == 1) a.range = cycles.front();
      }
      a.world = world_positions(a.clip);
      analysed_->push_back(std::move(a));
    }
  }
  static void TearDownTestSuite() {
    delete analysed_;
    delete examples_;
  }
  static std::vector<StudioExample>* examples_;
  static std::vector<Analysed>* analysed_;
};
std::vector<StudioExample>* StudioSet::examples_ = nullptr;
std::vector<Analysed>* StudioSet::analysed_ = nullptr;

std::string kinds_text(const std::vector<ClipKeyframe>& keys) {
  std::string s;
  for (const ClipKeyframe& k : keys)
    s += std::string(keyframe_name(k.kind)) + "@" + std::to_string(int(k.frame)) + " ";
  return s;
}

TEST_F(StudioSet, CoversEveryModuleWithAtLeastThePapersCounts) {
  const std::map<ModuleKind, int> wanted{
      {ModuleKind::locomotion, 12},   {ModuleKind::standing, 6},   {ModuleKind::jump, 4},
      {ModuleKind::standing_jump, 2}, {ModuleKind::turn_left, 4},  {ModuleKind::turn_right, 4},
      {ModuleKind::step_left, 3},     {ModuleKind::step_right, 3}, {ModuleKind::step_back, 3}};
  std::map<ModuleKind, int> count;
  for (const StudioExample& e : *examples_) ++count[e.module];
  for (const auto& [module, n] : wanted) EXPECT_GE(count[module], n) << module_name(module);
  EXPECT_EQ(examples_->front().clip.skeleton.joint_count(), 27);
}

TEST_F(StudioSet, GeneratesTheSameClipsEveryTime) {
  const std::vector<StudioExample> again = studio::studio_examples();
  ASSERT_EQ(again.size(), examples_->size());
  for (size_t i = 0; i < again.size(); ++i)
    EXPECT_EQ(format_bvh(again[i].clip), format_bvh((*examples_)[i].clip)) << again[i].name;
}

TEST_F(StudioSet, RecipeBuildsASetThatValidatesAndExports) {
  const fs::path dir = fs::temp_directory_path() / "penmime_studio_test";
  fs::remove_all(dir);
  const fs::path recipe =
      fs::path(PENMIME_FIXTURES).parent_path().parent_path() / "motionsets/studio/recipe.json";
  const std::string set = (dir / "studio.pmset.sqlite").string();
  ASSERT_EQ(test::run_penmime("synth -o " + (dir / "clips").string()).exit_code, 0);
  const test::CommandResult build = test::run_penmime("build " + recipe.string() + " --data " +
                                                      (dir / "clips").string() + " -o " + set);
  ASSERT_EQ(build.exit_code, 0) << build.err;
  const test::CommandResult validate = test::run_penmime("set validate " + set);
  EXPECT_EQ(validate.exit_code, 0) << validate.out << validate.err;
  EXPECT_EQ(test::run_penmime("export " + set + " -o " + (dir / "studio.pmpkg").string()).exit_code,
            0);

  MotionSetDb db = MotionSetDb::open(set, false);
  EXPECT_EQ(db.examples().size(), examples_->size())
      << "every clip of the synth run is in the recipe";
  fs::remove_all(dir);
}

TEST_F(StudioSet, AnalysisFindsTheKeyframesTheGeneratorPlaced) {
  for (const Analysed& a : *analysed_) {
    const StudioExample& e = *a.example;
    SCOPED_TRACE(e.name);
    if (e.module == ModuleKind::locomotion) {
      ASSERT_EQ(segment_cycles(a.contacts, Foot::right).size(), 1u) << "exactly one cycle";
      EXPECT_EQ(a.range.last - a.range.first, e.last_frame - e.first_frame) << "one whole cycle";
    }
    const std::vector<ClipKeyframe> found =
        propose_keyframes(e.module, a.contacts, a.range.first, a.range.last);
    ASSERT_EQ(found.size(), e.keyframes.size())
        << "found " << kinds_text(found) << " meant " << kinds_text(e.keyframes);
    for (size_t k = 0; k < found.size(); ++k) {
      EXPECT_EQ(found[k].kind, e.keyframes[k].kind) << k;
      EXPECT_NEAR(found[k].frame, e.keyframes[k].frame, 6) << keyframe_name(found[k].kind);
    }
  }
}

// How far a point of the foot (ankle, toe tip) travels along the ground while
// it is on the ground (within 0.5 cm of its lowest) during a contact.
double slide(const Analysed& a, const FootContact& c, int joint) {
  const int joints = a.clip.joint_count();
  float ground = INFINITY;
  for (int f = 0; f < a.clip.frame_count; ++f)
    ground = std::min(ground, a.world[f * joints + joint].y());
  double worst = 0;
  std::optional<Eigen::Vector2f> first;
  for (int f = c.first_frame; f <= c.last_frame; ++f) {
    const Vector3f p = a.world[f * joints + joint];
    if (p.y() > ground + 0.005f) continue;
    const Eigen::Vector2f g(p.x(), p.z());
    if (!first) first = g;
    worst = std::max(worst, double((g - *first).norm()));
  }
  return worst;
}

TEST_F(StudioSet, FeetDoNotSlideWhileInContact) {
  double worst = 0;
  std::string where;
  for (const Analysed& a : *analysed_)
    for (const FootContact& c : a.contacts) {
      const Leg& leg = a.legs[static_cast<int>(c.foot)];
      for (int joint : {leg.ankle, leg.toe}) {
        const double s = slide(a, c, joint);
        EXPECT_LT(s, 0.005) << a.example->name << " " << a.clip.skeleton.names[joint] << " frames "
                            << c.first_frame << ":" << c.last_frame;
        if (s > worst) {
          worst = s;
          where = a.example->name + " " + a.clip.skeleton.names[joint];
        }
      }
    }
  std::printf("largest foot slide in contact: %.2f mm (%s)\n", worst * 1000, where.c_str());
}

// Flexion (degrees) at the middle joint of a chain: 0 when straight.
double flexion(const Vector3f& a, const Vector3f& b, const Vector3f& c) {
  return std::acos(std::clamp((b - a).normalized().dot((c - b).normalized()), -1.0f, 1.0f)) *
         kDegrees;
}

// Signed distance of `b` from the line a-c along `direction`.
double ahead_of_line(const Vector3f& a, const Vector3f& b, const Vector3f& c,
                     const Vector3f& direction) {
  const Vector3f u = (c - a).normalized();
  const Vector3f off = (b - a) - (b - a).dot(u) * u;
  return off.dot(direction);
}

TEST_F(StudioSet, KneesAndElbowsBendWithinHumanLimits) {
  double knee_max = 0, elbow_max = 0;
  for (const Analysed& a : *analysed_)
    for (int f = 0; f < a.clip.frame_count; ++f)
      for (const char* side : {"Left", "Right"}) {
        const std::string s = side;
        const Vector3f hip = a.at(f, s + "UpLeg"), knee = a.at(f, s + "Leg"),
                       ankle = a.at(f, s + "Foot");
        const Vector3f toe = a.at(f, s + "ToeBase");
        Vector3f toward_toes = toe - ankle;
        toward_toes.y() = 0;
        const double k = flexion(hip, knee, ankle);
        knee_max = std::max(knee_max, k);
        ASSERT_LE(k, 150) << a.example->name << " frame " << f << " " << s << " knee";
        ASSERT_GT(ahead_of_line(hip, knee, ankle, toward_toes.normalized()), -0.001)
            << a.example->name << " frame " << f << " " << s << " knee bends backward";

        const Vector3f shoulder = a.at(f, s + "Arm"), elbow = a.at(f, s + "ForeArm"),
                       wrist = a.at(f, s + "Hand");
        const Vector3f chest_forward =
            (a.at(f, "LeftArm") - a.at(f, "RightArm")).cross(Vector3f::UnitY()).normalized();
        const double e = flexion(shoulder, elbow, wrist);
        elbow_max = std::max(elbow_max, e);
        ASSERT_LE(e, 150) << a.example->name << " frame " << f << " " << s << " elbow";
        ASSERT_LT(ahead_of_line(shoulder, elbow, wrist, chest_forward), 0.001)
            << a.example->name << " frame " << f << " " << s << " elbow bends backward";
      }
  std::printf("largest knee flexion %.0f deg, elbow %.0f deg\n", knee_max, elbow_max);
}

// Joint positions cannot see a bone twisting about itself; a skinned mesh
// does. The generator once built a running back-kick's shin frame from a
// forward direction the shin pointed along, and the knee's local rotation
// flipped by 180° for a frame. A fast run's knee turns 42° a frame at 30 fps.
TEST_F(StudioSet, NoJointTwistsOrTurnsMoreThanSixtyDegreesBetweenFrames) {
  double fastest = 0;
  for (const Analysed& a : *analysed_)
    for (int f = 1; f < a.clip.frame_count; ++f)
      for (int j = 0; j < a.clip.joint_count(); ++j) {
        const double turn = a.clip.rotation(f - 1, j).angularDistance(a.clip.rotation(f, j)) * 180 /
                            std::numbers::pi;
        fastest = std::max(fastest, turn);
        ASSERT_LT(turn, 60) << a.example->name << " frame " << f << " " << a.clip.skeleton.names[j];
      }
  std::printf("fastest joint turn between frames: %.1f deg\n", fastest);
}

// Closest distance between segments p0-p1 and q0-q1 (sampled finely enough for bones).
double segment_distance(const Vector3f& p0, const Vector3f& p1, const Vector3f& q0,
                        const Vector3f& q1) {
  double best = INFINITY;
  for (int i = 0; i <= 20; ++i)
    for (int j = 0; j <= 20; ++j)
      best = std::min(best,
                      double((p0 + (p1 - p0) * (i / 20.0f) - q0 - (q1 - q0) * (j / 20.0f)).norm()));
  return best;
}

TEST_F(StudioSet, LegsNeverPassThroughEachOther) {
  double closest = INFINITY;
  std::string where;
  for (const Analysed& a : *analysed_) {
    for (int f = 0; f < a.clip.frame_count; ++f) {
      std::array<std::array<Vector3f, 3>, 2> leg;
      for (int s = 0; s < 2; ++s) {
        const std::string side = s == 0 ? "Left" : "Right";
        leg[s] = {a.at(f, side + "UpLeg"), a.at(f, side + "Leg"), a.at(f, side + "Foot")};
      }
      for (int i = 0; i < 2; ++i)
        for (int j = 0; j < 2; ++j) {
          const double d = segment_distance(leg[0][i], leg[0][i + 1], leg[1][j], leg[1][j + 1]);
          if (d < closest) {
            closest = d;
            where = a.example->name + " frame " + std::to_string(f);
          }
        }
      // The left ankle stays on the pelvis's left of the right ankle.
      const Vector3f left = leg[0][0] - leg[1][0];
      EXPECT_GT(left.dot(leg[0][2] - leg[1][2]), 0) << a.example->name << " frame " << f;
    }
  }
  std::printf("closest approach of the legs' bones: %.1f cm (%s)\n", closest * 100, where.c_str());
  EXPECT_GT(closest, 0.08) << where;
}

TEST_F(StudioSet, PipelineMeasuresTheSpeedsTurnsAndHeightsTheGeneratorMeant) {
  std::printf("%-22s %-12s %10s %10s\n", "example", "parameter", "intended", "measured");
  for (const Analysed& a : *analysed_) {
    const std::vector<std::pair<Parameter, double>> measured =
        compute_parameters(a.clip, a.example->module, a.range.first, a.range.last);
    for (const auto& [parameter, intended] : a.example->intended) {
      const auto it = std::find_if(measured.begin(), measured.end(),
                                   [&](const auto& m) { return m.first == parameter; });
      ASSERT_NE(it, measured.end());
      std::printf("%-22s %-12s %10.3f %10.3f\n", a.example->name.c_str(),
                  std::string(parameter_name(parameter)).c_str(), intended, it->second);
      if (parameter != Parameter::speed && parameter != Parameter::angle &&
          parameter != Parameter::height)
        continue;
      const double floor = parameter == Parameter::angle ? 0.5 : 0.01;  // for intended zeros
      // A direction is the same at 180 and -180 degrees: a step straight back reads either.
      const bool direction =
          parameter == Parameter::angle && a.example->module != ModuleKind::locomotion;
      const double error =
          direction ? std::remainder(it->second - intended, 360.0) : it->second - intended;
      EXPECT_LE(std::abs(error), std::max(0.05 * std::abs(intended), floor))
          << a.example->name << " " << parameter_name(parameter) << " measured " << it->second;
    }
  }
}

}  // namespace
}  // namespace penmime
