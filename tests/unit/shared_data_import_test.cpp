// Every file of ../shared/data/mocap and ../shared/data/gltf imports and,
// after normalisation to the DESIGN §2 frame, looks like a person standing on
// the ground at y = 0 and moving the way the file's name says.

#include <gmock/gmock.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "penmime/pipeline/import.h"
#include "penmime/pipeline/joint_naming.h"
#include "penmime/pipeline/root_motion.h"
#include "penmime/pipeline/world_frame.h"
#include "test_support.h"

namespace penmime {
namespace {

namespace fs = std::filesystem;

std::vector<std::string> shared_files(const std::string& folder, const std::string& ext) {
  std::vector<std::string> out;
  const fs::path root = fs::path(PENMIME_SHARED_DATA) / folder;
  if (!fs::exists(root)) return out;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().extension() == ext) out.push_back(e.path().string());
  std::sort(out.begin(), out.end());
  return out;
}

Asset import_normalised(const std::string& path) {
  Asset asset = import_file(path);
  apply_world_frame(asset, detect_world_frame(asset, {}));
  return asset;
}

// "Frames:" and "Frame Time:" as the file states them, read independently of the reader.
std::pair<int, double> bvh_header(const std::string& path) {
  std::ifstream in(path);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  std::smatch m;
  EXPECT_TRUE(
      std::regex_search(text, m, std::regex(R"(Frames:\s*(\d+)\s+Frame Time:\s*([0-9.eE+-]+))")));
  return {std::stoi(m[1]), std::stod(m[2])};
}

float lowest_height(const Clip& clip) {
  float lowest = INFINITY;
  for (const auto& p : world_positions(clip)) lowest = std::min(lowest, p.y());
  return lowest;
}

// The lowest of the joints named like a foot, over the clip.
float lowest_foot_height(const Clip& clip) {
  const std::vector<int> feet = joints_named_like(clip.skeleton, {"foot"});
  const std::vector<Eigen::Vector3f> positions = world_positions(clip);
  float lowest = INFINITY;
  for (size_t i = 0; i < positions.size(); ++i)
    if (std::count(feet.begin(), feet.end(), int(i % clip.joint_count())))
      lowest = std::min(lowest, positions[i].y());
  return lowest;
}

// Horizontal speed of the character frame from the first to the last frame, and its direction.
Eigen::Vector2f mean_velocity(const Clip& clip) {
  const RootMotion root = decompose_clip_root(clip);
  return (root.frames.back().frame.ground_position - root.frames.front().frame.ground_position) /
         static_cast<float>(clip.duration());
}

TEST(SharedData, EveryBvhImportsWithItsFramesHeightAndGround) {
  const auto files = shared_files("mocap", ".bvh");
  if (files.empty()) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/mocap";
  EXPECT_EQ(files.size(), 105u);  // Bandai 66 + 36 (with the standing clips), CMU 3
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const auto [frames, frame_time] = bvh_header(path);
    const Asset asset = import_normalised(path);
    const Clip& clip = asset.clips.at(0);
    EXPECT_EQ(clip.frame_count, frames);
    EXPECT_NEAR(clip.frame_time, frame_time, 1e-7);
    const WorldFrame wf = detect_world_frame(import_file(path), {});
    EXPECT_GE(wf.standing_height_m, 1.2);
    EXPECT_LE(wf.standing_height_m, 2.0);
    EXPECT_NEAR(lowest_height(clip), 0.0f, 0.08f);
  }
}

TEST(SharedData, CmuSubject131IsAboutOnePointFourMetres) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/cmu/131_01.bvh");
  const WorldFrame wf = detect_world_frame(import_file(path), {});
  EXPECT_EQ(wf.units, "cmu");
  EXPECT_NEAR(wf.metres_per_unit, 0.056444, 1e-5);
  EXPECT_NEAR(wf.standing_height_m, 1.40, 0.08);
}

TEST(SharedData, BandaiIsCentimetresYUpFacingZ) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/bandai-1/dataset-1_walk_normal_001.bvh");
  const WorldFrame wf = detect_world_frame(import_file(path), {});
  EXPECT_EQ(wf.units, "cm");
  EXPECT_EQ(wf.up, Axis::pos_y);
  EXPECT_EQ(wf.forward, Axis::pos_z);
}

// Walks move forward (+Z) at walking speed; runs of the same style are faster.
TEST(SharedData, BandaiWalksMoveForwardAndRunsAreFaster) {
  const auto files = shared_files("mocap/bandai-1", ".bvh");
  if (files.empty())
    GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/mocap/bandai-1";
  int checked = 0;
  for (const std::string style : {"normal", "feminine", "old", "childish", "tired", "active"}) {
    SCOPED_TRACE(style);
    const fs::path dir = fs::path(files.front()).parent_path();
    const Eigen::Vector2f walk = mean_velocity(
        import_normalised((dir / ("dataset-1_walk_" + style + "_001.bvh")).string()).clips[0]);
    const Eigen::Vector2f run = mean_velocity(
        import_normalised((dir / ("dataset-1_run_" + style + "_001.bvh")).string()).clips[0]);
    // ground_position is (x, z). The "old" style walks at 0.66 m/s, so the
    // issue's 0.8-2.0 m/s band is checked on the normal walk below.
    EXPECT_GT(walk.y(), 0.5f);
    EXPECT_LT(walk.norm(), 2.0f);
    if (std::string(style) == "normal") EXPECT_GT(walk.y(), 0.8f);
    EXPECT_GT(walk.y(), 5 * std::abs(walk.x())) << "walk is not along +Z";
    EXPECT_GT(run.norm(), walk.norm());
    ++checked;
  }
  EXPECT_EQ(checked, 6);
}

TEST(SharedData, BandaiFacingFollowsThePelvis) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/bandai-1/dataset-1_walk-back_normal_001.bvh");
  // walk-back moves along -Z while the figure keeps facing +Z.
  const Clip clip = import_normalised(path).clips[0];
  const RootMotion root = decompose_clip_root(clip);
  EXPECT_LT(mean_velocity(clip).y(), -0.5f);
  for (const auto& f : root.frames) EXPECT_LT(std::abs(f.frame.yaw), 0.5f);
}

TEST(SharedData, RobotExpressiveListsItsAnimationsByName) {
  PENMIME_SHARED_OR_SKIP(path, "gltf/RobotExpressive.glb");
  const Asset asset = import_normalised(path);
  std::vector<std::string> names;
  for (const Clip& c : asset.clips) names.push_back(c.name);
  EXPECT_THAT(names, ::testing::UnorderedElementsAre(
                         "Dance", "Death", "Idle", "Jump", "No", "Punch", "Running", "Sitting",
                         "Standing", "ThumbsUp", "Walking", "WalkJump", "Wave", "Yes"));
  for (const Clip& c : asset.clips) {
    SCOPED_TRACE(c.name);
    EXPECT_NEAR(c.fps(), 24.0, 1e-3);
    // The robot's fingers reach 0.15-0.19 m below its feet in Jump, Running and
    // WalkJump (the file's own data: tests/tools/independent_fk.py gives the
    // same positions), so the ground is checked on the feet.
    EXPECT_NEAR(lowest_foot_height(c), 0.0f, 0.08f);
  }
}

TEST(SharedData, EveryGltfImportsStandingOnTheGround) {
  const auto files = shared_files("gltf", ".glb");
  if (files.empty()) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/gltf";
  EXPECT_EQ(files.size(), 2u);
  for (const std::string& path : files) {
    SCOPED_TRACE(path);
    const Asset raw = import_file(path);
    const WorldFrame wf = detect_world_frame(raw, {});
    EXPECT_EQ(wf.units, "m");
    EXPECT_EQ(wf.up, Axis::pos_y);
    // CesiumMan is a person; the robot is a 3 m tall cartoon, so only the person gets the human
    // band.
    if (path.find("CesiumMan") != std::string::npos) {
      EXPECT_GE(wf.standing_height_m, 1.2);
      EXPECT_LE(wf.standing_height_m, 2.0);
    }
    const Asset asset = import_normalised(path);
    EXPECT_FALSE(asset.meshes.empty());
    EXPECT_NEAR(lowest_height(asset.clips[0]), 0.0f, 0.08f);
  }
}

}  // namespace
}  // namespace penmime
