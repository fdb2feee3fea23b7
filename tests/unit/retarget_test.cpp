// Retargeting (issue 20): the joint map found for each shared skeleton
// against a hand-written expectation, and studio motions moved onto those
// skeletons measured on the result: planted feet on the ground, no slide,
// bone lengths untouched, pelvis height scaled by the leg ratio, and a round
// trip studio -> Bandai -> studio that gives the original rotations back.

#include <gtest/gtest.h>

#include <unistd.h>
#include <cmath>
#include <cstdio>
#include <map>
#include <optional>
#include <stdexcept>

#include <nlohmann/json.hpp>
#include "penmime/forward_kinematics.h"

#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/import.h"
#include "penmime/pipeline/joint_roles.h"
#include "penmime/pipeline/retarget.h"
#include "penmime/pipeline/root_motion.h"
#include "penmime/pipeline/studio_motions.h"
#include "penmime/pipeline/world_frame.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;
using Expected = std::map<std::string, std::string>;  // role -> joint name ("" for none)

Asset load(const std::string& path, const WorldFrameOptions& options = {}) {
  Asset a = import_file(path);
  apply_world_frame(a, detect_world_frame(a, options));
  return a;
}

// The studio examples as a user gets them: written by `penmime synth`, read back.
const std::map<std::string, Clip>& studio_clips() {
  static const std::map<std::string, Clip> clips = [] {
    const fs::path dir =
        fs::temp_directory_path() / ("penmime-retarget-" + std::to_string(getpid()));
    fs::create_directories(dir);
    std::map<std::string, Clip> out;
    WorldFrameOptions cm;
    cm.metres_per_unit = 0.01;
    for (const studio::StudioExample& e : studio::studio_examples()) {
      const std::string path = (dir / (e.name + ".bvh")).string();
      write_bvh(e.clip, path);
      out[e.name] = load(path, cm).clips.front();
    }
    fs::remove_all(dir);
    return out;
  }();
  return clips;
}

Clip shared_clip(const std::string& path, const std::string& clip = "") {
  const Asset a = load(path);
  for (const Clip& c : a.clips)
    if (clip.empty() || c.name == clip) return c;
  throw std::runtime_error(path + ": no clip " + clip);
}

void expect_roles(const Clip& clip, const Expected& expected, const std::string& method) {
  const RetargetProfile p = make_profile(clip);
  const Skeleton& s = clip.skeleton;
  EXPECT_EQ(p.roles.method, method);
  for (const auto& [role, name] : expected) {
    const int j = p.roles.joint(role);
    EXPECT_EQ(j < 0 ? std::string() : s.names[j], name) << "role " << role;
  }
  // No role beyond the expected ones.
  for (const auto& [role, j] : p.roles.entries())
    EXPECT_TRUE(expected.count(role)) << "unexpected role " << role << " = " << s.names[j];
}

Expected sided(Expected center, const Expected& left, const std::string& l, const std::string& r) {
  for (const auto& [role, name] : left) {
    center["left_" + role] = name;
    std::string right = name;
    if (!name.empty()) right.replace(right.find(l), l.size(), r);
    center["right_" + role] = right;
  }
  return center;
}

TEST(JointRoles, BandaiByNames) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/bandai-2/dataset-2_walk_normal_001.bvh");
  expect_roles(shared_clip(path),
               sided({{"pelvis", "Hips"},
                      {"spine_1", "Spine"},
                      {"chest", "Chest"},
                      {"neck", "Neck"},
                      {"head", "Head"}},
                     {{"clavicle", "Shoulder_L"},
                      {"shoulder", "UpperArm_L"},
                      {"elbow", "LowerArm_L"},
                      {"wrist", "Hand_L"},
                      {"upper_leg", "UpperLeg_L"},
                      {"knee", "LowerLeg_L"},
                      {"ankle", "Foot_L"},
                      {"toe", "Toes_L"}},
                     "_L", "_R"),
               "names");
}

TEST(JointRoles, CmuByNames) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/cmu/131_01.bvh");
  expect_roles(shared_clip(path),
               sided({{"pelvis", "Hips"},
                      {"spine_1", "lowerback"},
                      {"spine_2", "Chest"},
                      {"chest", "Chest2"},
                      {"neck", "lowerneck"},
                      {"head", "Head"}},
                     {{"clavicle", "LeftCollar"},
                      {"shoulder", "LeftShoulder"},
                      {"elbow", "LeftElbow"},
                      {"wrist", "LeftWrist"},
                      {"upper_leg", "LeftHip"},
                      {"knee", "LeftKnee"},
                      {"ankle", "LeftAnkle"},
                      {"toe", "LeftToe"}},
                     "Left", "Right"),
               "names");
}

TEST(JointRoles, RobotExpressiveByNames) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  // An IK rig: the feet hang from the armature's root, the legs from Body
  // (the pelvis), the spine from Body through Hips; no hands, no toes.
  expect_roles(shared_clip(path, "Walking"),
               sided({{"pelvis", "Body"},
                      {"spine_1", "Hips"},
                      {"spine_2", "Abdomen"},
                      {"chest", "Torso"},
                      {"neck", "Neck"},
                      {"head", "Head"}},
                     {{"clavicle", "Shoulder.L"},
                      {"shoulder", "UpperArm.L"},
                      {"elbow", "LowerArm.L"},
                      {"upper_leg", "UpperLeg.L"},
                      {"knee", "LowerLeg.L"},
                      {"ankle", "Foot.L"}},
                     ".L", ".R"),
               "names");
}

TEST(JointRoles, CesiumManByHierarchy) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/CesiumMan.glb");
  // Unnamed nodes: the two chains reaching lowest are the legs, the chest is
  // where the spine branches, its highest branch the neck and head.
  const Expected e{
      {"pelvis", "node2"},          {"spine_1", "node11"},     {"chest", "node12"},
      {"neck", "node19"},           {"head", "node20"},        {"left_shoulder", "node16"},
      {"left_elbow", "node17"},     {"left_wrist", "node18"},  {"right_shoulder", "node13"},
      {"right_elbow", "node14"},    {"right_wrist", "node15"}, {"left_upper_leg", "node7"},
      {"left_knee", "node8"},       {"left_ankle", "node9"},   {"left_toe", "node10"},
      {"right_upper_leg", "node3"}, {"right_knee", "node4"},   {"right_ankle", "node5"},
      {"right_toe", "node6"}};
  expect_roles(shared_clip(path), e, "hierarchy");
}

const Expected kStudioRoles = sided({{"pelvis", "Hips"},
                                     {"spine_1", "Spine"},
                                     {"spine_2", "Spine1"},
                                     {"chest", "Spine2"},
                                     {"neck", "Neck"},
                                     {"head", "Head"}},
                                    {{"clavicle", "LeftShoulder"},
                                     {"shoulder", "LeftArm"},
                                     {"elbow", "LeftForeArm"},
                                     {"wrist", "LeftHand"},
                                     {"upper_leg", "LeftUpLeg"},
                                     {"knee", "LeftLeg"},
                                     {"ankle", "LeftFoot"},
                                     {"toe", "LeftToeBase"}},
                                    "Left", "Right");

TEST(JointRoles, StudioAndMixamoByNames) {
  Clip clip = studio_clips().at("walk");
  expect_roles(clip, kStudioRoles, "names");
  for (std::string& name : clip.skeleton.names) name = "mixamorig:" + name;
  Expected mixamo;
  for (const auto& [role, name] : kStudioRoles) mixamo[role] = "mixamorig:" + name;
  expect_roles(clip, mixamo, "names");
}

TEST(JointRoles, OverrideWinsAndRejectsUnknownNames) {
  const Clip& clip = studio_clips().at("walk");
  RoleMap r = find_roles(clip.skeleton, {});
  override_roles(r, clip.skeleton, R"({"neck": null, "spine": ["Spine"], "left_toe": "LeftFoot"})",
                 "map.json");
  EXPECT_EQ(r.neck, -1);
  ASSERT_EQ(r.spine.size(), 1u);
  EXPECT_EQ(clip.skeleton.names[r.spine[0]], "Spine");
  EXPECT_EQ(clip.skeleton.names[r.sides[0].toe], "LeftFoot");
  EXPECT_THROW(override_roles(r, clip.skeleton, R"({"tail": "Hips"})", "map.json"),
               std::invalid_argument);
  EXPECT_THROW(override_roles(r, clip.skeleton, R"({"head": "Skull"})", "map.json"),
               std::invalid_argument);
  EXPECT_THROW(override_roles(r, clip.skeleton, "{", "map.json"), std::invalid_argument);
  // What roles_json writes, override_roles reads back to the same map.
  RoleMap again = find_roles(clip.skeleton, {});
  override_roles(again, clip.skeleton, roles_json(r, clip.skeleton), "round trip");
  EXPECT_EQ(again.entries(), r.entries());
}

struct Target {
  const char* name;
  const char* file;  // "": the studio rig itself
  const char* clip;
};

const Target kTargets[] = {{"studio", "", ""},
                           {"bandai", "mocap/bandai-2/dataset-2_walk_normal_001.bvh", ""},
                           {"cmu", "mocap/cmu/131_01.bvh", ""},
                           // An IK rig (its feet children of the armature, not of
                           // the shins), hips 0.41 leg lengths apart (the
                           // studio's 0.11), no toes.
                           {"robot", "gltf/RobotExpressive.glb", ""},
                           {"cesium", "gltf/CesiumMan.glb", ""}};

// The target's figure, or nullopt when the shared data is missing.
std::optional<RetargetProfile> target_profile(const Target& t) {
  if (!*t.file) return make_profile(studio_clips().at("stand"));
  const std::string path = test::shared_data(t.file);
  if (path.empty()) return std::nullopt;
  return make_profile(shared_clip(path, t.clip));
}

// Limits of the targets (DESIGN §4) beyond the source's own: its feet pivot
// on the spot in turns and steps, and a foot carried by another's legs
// stays as near the ground as the source's, scaled.
struct Limits {
  double height_cm = 1.0, slide_cm = 0.5, pelvis_percent = 5.0;
};

// Two cases whose proportions keep one target out of reach (measured):
// the robot's hips, four times as wide, rise with the source's pelvis roll
// in a 180-degree turn, and its planted heel stays down only with the pelvis
// up to 7.3 % lower; CesiumMan's leg and foot are too short to keep its toe
// where the source's is at a jump's push-off, so it leaves the ground early.
Limits limits(const std::string& target, const std::string& motion) {
  if (target == "robot" && motion == "turn_right_180") return {1.0, 0.5, 7.5};
  if (target == "cesium" && motion == "walk_jump_fast_high") return {2.1, 0.7, 5.0};
  return {};
}

// The studio motions a set borrows, onto every shared skeleton.
TEST(Retarget, StudioMotionsOnSharedSkeletonsKeepFeetBonesAndHeight) {
  const char* motions[] = {"jump_high",    "walk_jump_fast_high", "step_left", "step_back_right",
                           "turn_left_90", "turn_right_180",      "walk",      "run"};
  const RetargetProfile studio = make_profile(studio_clips().at("stand"));
  int checked = 0;
  for (const Target& t : kTargets) {
    const std::optional<RetargetProfile> to = target_profile(t);
    if (!to) GTEST_SKIP() << "shared test data not found";
    for (const char* m : motions) {
      const Clip& source = studio_clips().at(m);
      const Clip out = retarget_clip(source, studio, *to);
      ASSERT_EQ(out.frame_count, source.frame_count);
      const RetargetQuality q = measure_retarget(source, out, studio, *to);
      std::printf(
          "%-7s %-20s ratio %.3f  contacts %2d  height %.2f cm (source %.2f)  slide %.3f cm mean "
          "%.3f max (source %.3f)  bones changed %d frames  pelvis %.3f %%\n",
          t.name, m, q.leg_ratio, q.contacts, q.contact_height_cm_max,
          q.source_contact_height_cm_max, q.slide_cm_mean, q.slide_cm_max, q.source_slide_cm_mean,
          q.frames_with_changed_bones, q.pelvis_height_error_percent_max);
      const Limits l = limits(t.name, m);
      EXPECT_GT(q.contacts, 0) << t.name << " " << m;
      EXPECT_LE(q.contact_height_cm_max - q.leg_ratio * q.source_contact_height_cm_max, l.height_cm)
          << t.name << " " << m;
      EXPECT_LE(q.slide_cm_mean - q.leg_ratio * q.source_slide_cm_mean, l.slide_cm)
          << t.name << " " << m;
      EXPECT_EQ(q.frames_with_changed_bones, 0) << t.name << " " << m;
      EXPECT_LE(q.pelvis_height_error_percent_max, l.pelvis_percent) << t.name << " " << m;
      ++checked;
    }
  }
  EXPECT_EQ(checked, 40);
}

// The character frame's turn over a clip, degrees (the yaw unwrapped frame to frame).
double frame_turn_degrees(const RootMotion& r) {
  double turn = 0;
  for (size_t f = 1; f < r.frames.size(); ++f)
    turn += std::remainder(double(r.frames[f].frame.yaw) - r.frames[f - 1].frame.yaw, 2 * M_PI);
  return turn * 180 / M_PI;
}

Eigen::Vector2f frame_travel(const RootMotion& r) {
  return r.frames.back().frame.ground_position - r.frames.front().frame.ground_position;
}

// Issue 20: the robot's body root (Bone) holds its pelvis (Body) and its
// detached feet, and the character frame is read from it: a borrowed turn or
// step carries the source's yaw and travel (scaled) on Bone, its feet still
// planted. Before, the turning went onto Body alone and every turn turned the
// frame by 0 deg.
TEST(Retarget, IkRigBodyRootCarriesTheSourcesTurnAndTravel) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const RetargetProfile studio = make_profile(studio_clips().at("stand"));
  const RetargetProfile robot = make_profile(shared_clip(path));
  for (const char* m : {"turn_left_45", "turn_left_90", "turn_right_90", "turn_left_180",
                        "turn_right_180", "step_left", "step_right", "step_back"}) {
    const Clip& source = studio_clips().at(m);
    const Clip out = retarget_clip(source, studio, robot);
    const RootMotion s = decompose_clip_root(source), t = decompose_clip_root(out);
    ASSERT_EQ(out.skeleton.names[t.pelvis], "Bone");
    const RetargetQuality q = measure_retarget(source, out, studio, robot);
    const double turn_s = frame_turn_degrees(s), turn_t = frame_turn_degrees(t);
    const Eigen::Vector2f travel_s = q.leg_ratio * frame_travel(s), travel_t = frame_travel(t);
    std::printf(
        "robot %-15s turn %7.2f deg (source %7.2f)  travel %.3f m (source %.3f scaled), %.3f m "
        "apart  slide %.3f cm mean  height %.2f cm\n",
        m, turn_t, turn_s, travel_t.norm(), travel_s.norm(), (travel_t - travel_s).norm(),
        q.slide_cm_mean, q.contact_height_cm_max);
    EXPECT_NEAR(turn_t, turn_s, 3.0) << m;
    EXPECT_LE((travel_t - travel_s).norm(), 0.05 + 0.1 * travel_s.norm()) << m;
    const Limits l = limits("robot", m);
    EXPECT_LE(q.contact_height_cm_max - q.leg_ratio * q.source_contact_height_cm_max, l.height_cm)
        << m;
    EXPECT_LE(q.slide_cm_mean - q.leg_ratio * q.source_slide_cm_mean, l.slide_cm) << m;
    EXPECT_EQ(q.frames_with_changed_bones, 0) << m;
  }
}

TEST(Retarget, RoundTripThroughBandaiGivesTheRotationsBack) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/bandai-2/dataset-2_walk_normal_001.bvh");
  const RetargetProfile studio = make_profile(studio_clips().at("stand"));
  const RetargetProfile bandai = make_profile(shared_clip(path));
  // Only the joints Bandai has a counterpart for can come back (its spine has
  // one joint where the studio's has two; it has no End Site rotations).
  std::vector<std::pair<int, int>> both;
  for (const auto& [s, b] : mapped_joints(studio.roles, bandai.roles))
    if (s != studio.roles.joint("spine_2")) both.emplace_back(s, s);
  // The transfer alone is exact; pinning the planted feet (IK on each trip,
  // from another foot shape) leaves a few degrees at the hips and knees.
  double worst = 0, worst_pinned = 0;
  for (const char* m : {"walk", "run", "jump_high", "walk_jump_slow_low", "step_right",
                        "turn_left_45", "stand_bend"}) {
    const Clip& source = studio_clips().at(m);
    for (const bool pinned : {false, true}) {
      const Clip there = retarget_clip(source, studio, bandai, pinned);
      const Clip back = retarget_clip(there, bandai, studio, pinned);
      const double angle = max_world_rotation_difference(source, back, both);
      std::string joint;
      for (const auto& pair : both)
        if (max_world_rotation_difference(source, back, {pair}) == angle)
          joint = source.skeleton.names[pair.first];
      std::printf("round trip %-20s %-14s max %.3f deg over %zu joints (%s)\n", m,
                  pinned ? "feet pinned" : "transfer only", angle, both.size(), joint.c_str());
      (pinned ? worst_pinned : worst) = std::max(pinned ? worst_pinned : worst, angle);
    }
  }
  EXPECT_LE(worst, 2.0);
  // Measured 3.05 deg (jump_high, LeftUpLeg): each trip's IK pins that
  // skeleton's own foot (Bandai's toe tip 7.4 cm below its ankle, the
  // studio's 6.0 cm, scaled 5.7), so the two corrections do not cancel.
  EXPECT_LE(worst_pinned, 3.5);
}

// Studio -> each shared skeleton -> studio, the transfer alone: the joints
// both maps hold come back within 2 degrees where the legs reach; pinned
// feet are printed (each trip pins its own foot shape).
TEST(Retarget, RoundTripThroughEverySkeletonGivesTheRotationsBack) {
  const RetargetProfile studio = make_profile(studio_clips().at("stand"));
  for (const Target& t : kTargets) {
    const std::optional<RetargetProfile> to = target_profile(t);
    if (!to) GTEST_SKIP() << "shared test data not found";
    std::vector<std::pair<int, int>> both;
    const std::vector<std::pair<int, int>> there = mapped_joints(to->roles, studio.roles);
    for (const auto& [s, x] : mapped_joints(studio.roles, to->roles))
      for (const auto& [y, back] : there)
        if (y == x && back == s) both.emplace_back(s, s);
    for (const char* m : {"walk", "jump_high", "step_left", "turn_right_90"}) {
      const Clip& source = studio_clips().at(m);
      for (const bool pinned : {false, true}) {
        const Clip back =
            retarget_clip(retarget_clip(source, studio, *to, pinned), *to, studio, pinned);
        const double angle = max_world_rotation_difference(source, back, both);
        std::printf("round trip via %-7s %-14s %-14s max %.3f deg over %zu joints\n", t.name, m,
                    pinned ? "feet pinned" : "transfer only", angle, both.size());
        // The robot's walk is the exception (7.4 deg, measured): the studio's
        // stance legs are straight, the robot's wider hips rise further
        // with the pelvis's roll, and its IK stops at a straight leg.
        const bool out_of_reach = std::string(t.name) == "robot" && std::string(m) == "walk";
        if (!pinned) EXPECT_LE(angle, out_of_reach ? 7.5 : 2.0) << t.name << " " << m;
      }
    }
  }
}

// An A-pose skeleton (the studio's with its arms 45 degrees down at rest)
// takes a T-pose skeleton's arm motion with every arm bone in the same direction.
TEST(Retarget, TPoseArmsMapOntoAPoseArms) {
  const Clip& walk = studio_clips().at("walk");
  Clip a_pose = walk;
  Skeleton& s = a_pose.skeleton;
  for (const char* side : {"Left", "Right"}) {
    const float sign = std::string(side) == "Left" ? -1.0f : 1.0f;
    const Eigen::AngleAxisf down(sign * float(M_PI / 4), Eigen::Vector3f::UnitZ());
    for (const std::string j : {"ForeArm", "Hand", "Hand_end"}) {
      const int k = s.find(side + j);
      if (k < 0) continue;
      s.rest_offsets[k] = down * s.rest_offsets[k];
      for (int f = 0; f < a_pose.frame_count; ++f)
        a_pose.translations[size_t(f) * s.joint_count() + k] = s.rest_offsets[k];
    }
  }
  // The A-pose figure's own clip: its rest pose, held.
  a_pose.frame_count = 1;
  a_pose.allocate(1, false);
  for (int j = 0; j < s.joint_count(); ++j) {
    a_pose.rotations[j] = Eigen::Quaternionf::Identity();
    a_pose.translations[j] = s.rest_offsets[j];
  }
  a_pose.translations[0] = walk.translation(0, 0);
  const RetargetProfile from = make_profile(studio_clips().at("stand"));
  const RetargetProfile to = make_profile(a_pose);
  const Clip out = retarget_clip(walk, from, to);
  double worst = 0;
  Pose ps, pt;
  ps.resize(walk.joint_count(), false);
  pt.resize(out.joint_count(), false);
  std::vector<Eigen::Affine3f> ws(walk.joint_count()), wt(out.joint_count());
  for (int f = 0; f < walk.frame_count; ++f) {
    frame_pose(walk, f, ps);
    frame_pose(out, f, pt);
    forward_kinematics(walk.skeleton, ps, Eigen::Affine3f::Identity(), ws);
    forward_kinematics(out.skeleton, pt, Eigen::Affine3f::Identity(), wt);
    for (const auto& [bone, end] : {std::pair{"LeftArm", "LeftForeArm"},
                                    {"LeftForeArm", "LeftHand"},
                                    {"RightArm", "RightForeArm"},
                                    {"RightForeArm", "RightHand"}}) {
      const int j = s.find(bone), child = s.find(end);
      const Eigen::Vector3f a = ws[child].translation() - ws[j].translation();
      const Eigen::Vector3f b = wt[child].translation() - wt[j].translation();
      worst = std::max(
          worst, std::acos(std::clamp(double(a.normalized().dot(b.normalized())), -1.0, 1.0)) *
                     180 / M_PI);
    }
  }
  EXPECT_LE(worst, 0.5) << "largest arm bone direction difference, degrees";
}

}  // namespace
}  // namespace penmime

namespace penmime {
namespace {

std::string quoted(const fs::path& p) {
  return "'" + p.string() + "'";
}

nlohmann::json set_info(const fs::path& set) {
  const test::CommandResult r = test::run_penmime("set info --json " + quoted(set));
  EXPECT_EQ(r.exit_code, 0) << r.err;
  return nlohmann::json::parse(r.out);
}

const nlohmann::json* module_of(const nlohmann::json& info, const std::string& name) {
  for (const nlohmann::json& m : info["modules"])
    if (m["module"] == name) return &m;
  return nullptr;
}

// `penmime set borrow` / `unborrow`, `retarget` and `inspect --roles`, as a user runs them.
TEST(RetargetCommands, BorrowIsOneEditShownInInfoRepeatableAndRemovable) {
  PENMIME_SHARED_OR_SKIP(walk, "mocap/bandai-2/dataset-2_walk_normal_001.bvh");
  PENMIME_SHARED_OR_SKIP(stand, "mocap/bandai-2/dataset-2_raise-up-both-hands_normal_001.bvh");
  const fs::path dir = test::fresh_test_dir("borrow");
  ASSERT_EQ(test::run_penmime("synth -o " + quoted(dir / "studio")).exit_code, 0);
  const std::string cm = " --units 0.01 --up +y --forward +z";
  const fs::path studio = dir / "studio.pmset.sqlite", bandai = dir / "bandai.pmset.sqlite";
  for (const std::string& cmd :
       {"set new " + quoted(studio) + " --name studio-mini",
        "set add " + quoted(studio) + " " + quoted(dir / "studio/stand.bvh") +
            " --module standing" + cm,
        "set add " + quoted(studio) + " " + quoted(dir / "studio/jump_low.bvh") + " " +
            quoted(dir / "studio/jump_high.bvh") + " --module standing_jump" + cm,
        "set new " + quoted(bandai) + " --name bandai",
        "set add " + quoted(bandai) + " '" + stand + "' --module standing --name stand" + cm}) {
    const test::CommandResult r = test::run_penmime(cmd);
    ASSERT_EQ(r.exit_code, 0) << cmd << ": " << r.err;
  }
  const std::string borrow =
      "set borrow " + quoted(bandai) + " --from " + quoted(studio) + " --module standing_jump";
  test::CommandResult r = test::run_penmime(borrow);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("borrowed examples (2): jump_low jump_high"), std::string::npos) << r.out;

  const nlohmann::json info = set_info(bandai), source = set_info(studio);
  const nlohmann::json* jumps = module_of(info, "standing_jump");
  ASSERT_NE(jumps, nullptr);
  ASSERT_EQ((*jumps)["examples"].size(), 2u);
  for (size_t k = 0; k < 2; ++k) {
    const nlohmann::json& e = (*jumps)["examples"][k];
    EXPECT_EQ(e["borrowed_from"]["set"], studio.string());
    EXPECT_EQ(e["borrowed_from"]["name"], "studio-mini");
    // The jump height is measured again on Bandai's figure: the studio's, scaled by the legs.
    const double ratio = e["borrowed_from"]["leg_ratio"];
    const double here = e["parameters"]["height"]["value"];
    const double there =
        (*module_of(source, "standing_jump"))["examples"][k]["parameters"]["height"]["value"];
    EXPECT_NEAR(here, ratio * there, 0.05 * ratio * there) << e["name"];
    EXPECT_FALSE(e["keyframes"].empty());
  }
  EXPECT_EQ(test::run_penmime("set validate " + quoted(bandai)).exit_code, 0);

  // Again: nothing changes.
  r = test::run_penmime(borrow);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("already borrowed (no change)"), std::string::npos) << r.out;
  EXPECT_EQ(set_info(bandai)["clips"].size(), info["clips"].size());

  // One command takes it all out again.
  r = test::run_penmime("set unborrow " + quoted(bandai) + " --module standing_jump");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("removed (2): jump_low jump_high"), std::string::npos) << r.out;
  const nlohmann::json after = set_info(bandai);
  EXPECT_EQ(module_of(after, "standing_jump"), nullptr);
  EXPECT_EQ(after["clips"].size(), 1u);

  // A module the source lacks, a missing set: one line, exit 2, nothing changed.
  r = test::run_penmime("set borrow " + quoted(bandai) + " --from " + quoted(studio) +
                        " --module jump");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.err.find("no examples of module jump"), std::string::npos) << r.err;
  EXPECT_EQ(test::run_penmime("set borrow " + quoted(bandai) + " --from " +
                              quoted(dir / "none.pmset.sqlite") + " --module jump")
                .exit_code,
            2);

  // `penmime retarget`, and the map `inspect --roles` prints.
  const fs::path out = dir / "jump_on_bandai.bvh";
  r = test::run_penmime("retarget " + quoted(dir / "studio/jump_high.bvh") + cm + " --to '" + walk +
                        "' -o " + quoted(out));
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("frames with changed bone lengths: 0"), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_regular_file(out));
  r = test::run_penmime("retarget " + quoted(out) + " --to " + quoted(bandai) + " -o " +
                        quoted(out));
  EXPECT_EQ(r.exit_code, 2) << "an output that is the input";
  r = test::run_penmime("inspect '" + walk + "' --roles");
  ASSERT_EQ(r.exit_code, 0) << r.err;
  EXPECT_NE(r.out.find("  left_knee        LowerLeg_L\n"), std::string::npos) << r.out;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace penmime
