// read(write(clip)) reproduces the clip: rotations within 1e-5 rad, positions
// within 1e-5 of the file's unit (DESIGN §3).

#include "penmime/pipeline/bvh.h"
#include "test_support.h"

#include <filesystem>

namespace penmime {
namespace {

void expect_same_clip(const Clip& a, const Clip& b) {
  ASSERT_EQ(a.skeleton.names, b.skeleton.names);
  ASSERT_EQ(a.skeleton.parents, b.skeleton.parents);
  ASSERT_EQ(a.frame_count, b.frame_count);
  EXPECT_NEAR(a.frame_time, b.frame_time, 1e-9);
  for (int j = 0; j < a.joint_count(); ++j)
    EXPECT_LT((a.skeleton.rest_offsets[j] - b.skeleton.rest_offsets[j]).norm(), 1e-5f);
  float worst_angle = 0, worst_position = 0;
  for (size_t k = 0; k < a.rotations.size(); ++k) {
    worst_angle = std::max(worst_angle, a.rotations[k].angularDistance(b.rotations[k]));
    worst_position =
        std::max(worst_position, (a.translations[k] - b.translations[k]).cwiseAbs().maxCoeff());
  }
  EXPECT_LT(worst_angle, 1e-5f);
  EXPECT_LT(worst_position, 1e-5f * std::max(1.0f, a.translations[0].norm()));
}

void round_trip(const std::string& path) {
  const Clip original = read_bvh(path).clips[0];
  const Clip again = parse_bvh(format_bvh(original), "written.bvh").clips[0];
  expect_same_clip(original, again);
}

TEST(BvhWriter, RoundTripsHandWrittenFixture) {
  round_trip(test::fixture("channel_orders.bvh"));
}

TEST(BvhWriter, RoundTripsBandaiSixChannelFile) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/bandai-1/dataset-1_walk_normal_001.bvh");
  round_trip(path);
}

TEST(BvhWriter, RoundTripsCmuFile) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/cmu/131_03.bvh");
  round_trip(path);
}

TEST(BvhWriter, RoundTripsGimbalLockedRotations) {
  Clip clip = read_bvh(test::fixture("channel_orders.bvh")).clips[0];
  // X = +-90 degrees is where Z and Y fold together in the ZXY decomposition.
  clip.rotations[1] = Eigen::Quaternionf(Eigen::AngleAxisf(M_PI / 2, Eigen::Vector3f::UnitX())) *
                      Eigen::Quaternionf(Eigen::AngleAxisf(0.3f, Eigen::Vector3f::UnitY()));
  clip.rotations[2] = Eigen::Quaternionf(Eigen::AngleAxisf(-M_PI / 2, Eigen::Vector3f::UnitX()));
  expect_same_clip(clip, parse_bvh(format_bvh(clip), "written.bvh").clips[0]);
}

// Joint names a glTF or a set may hold that a BVH token cannot: the reader
// refused what the writer wrote ("unexpected 'Leg'").
TEST(BvhWriter, NamesABvhTokenCannotHoldAreWrittenSoTheyReadBack) {
  Clip clip;  // joints in the order the reader makes: depth first
  clip.skeleton.names = {"Hips", "Left Leg", "Left Leg_end", "Left_Leg", "Tip_end",
                         "{",    "Hips end", "Hips_end_2",   "Hips_end"};
  clip.skeleton.parents = {-1, 0, 1, 0, 3, 0, 5, 0, 0};
  for (int j = 0; j < 9; ++j)
    clip.skeleton.rest_offsets.push_back(j == 0 ? Eigen::Vector3f(0, 1, 0)
                                                : Eigen::Vector3f(0.1f * j, -0.05f, 0.02f));
  clip.allocate(2, false);
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < 9; ++j) {
      const size_t k = size_t(f) * 9 + j;
      clip.rotations[k] = Eigen::AngleAxisf(0.1f * (j + 1) * (f + 1), Eigen::Vector3f::UnitY());
      clip.translations[k] = clip.skeleton.rest_offsets[j];
    }
  const Clip again = parse_bvh(format_bvh(clip), "written.bvh").clips[0];
  // "Left Leg_end", a leaf named after its parent, is an End Site named after
  // its parent's new name. "Hips_end", a leaf named after its parent too, would
  // repeat the name "Hips end" became, so it is a joint, the third of that name;
  // "Tip_end" is not named after its parent, so it stays a joint.
  const std::vector<std::string> expected{"Hips",       "Left_Leg",   "Left_Leg_end",
                                          "Left_Leg_2", "Tip_end",    "_{",
                                          "Hips_end",   "Hips_end_2", "Hips_end_3"};
  ASSERT_EQ(again.skeleton.names, expected);
  EXPECT_EQ(again.skeleton.parents, clip.skeleton.parents);
  for (size_t k = 0; k < clip.rotations.size(); ++k)
    if (k % 9 != 2)  // an End Site has no rotation
      EXPECT_LT(clip.rotations[k].angularDistance(again.rotations[k]), 1e-5f) << k;
}

// An OFFSET line 600 tabs deep is longer than the writer's old 256-byte
// buffer, which then wrote stack bytes into the file (adversarial pass 5, C1).
TEST(BvhWriter, RoundTripsA600DeepChain) {
  constexpr int depth = 600;
  Clip clip;
  for (int j = 0; j < depth; ++j) {
    clip.skeleton.names.push_back("J" + std::to_string(j));
    clip.skeleton.parents.push_back(j - 1);
    clip.skeleton.rest_offsets.push_back(j == 0 ? Eigen::Vector3f(0, 1, 0)
                                                : Eigen::Vector3f(0.0123456f, -0.01f, 0.002f));
  }
  clip.allocate(2, false);
  for (int f = 0; f < 2; ++f)
    for (int j = 0; j < depth; ++j) {
      const size_t k = size_t(f) * depth + j;
      clip.rotations[k] = Eigen::AngleAxisf(0.001f * (j % 7) * (f + 1), Eigen::Vector3f::UnitZ());
      clip.translations[k] = clip.skeleton.rest_offsets[j];
    }
  const std::string text = format_bvh(clip);
  ASSERT_EQ(text.find('\0'), std::string::npos) << "a NUL byte in the written BVH";
  expect_same_clip(clip, parse_bvh(text, "written.bvh").clips[0]);
}

TEST(BvhWriter, WriteReplacesFileAtomically) {
  const Clip clip = read_bvh(test::fixture("channel_orders.bvh")).clips[0];
  const auto dir =
      std::filesystem::temp_directory_path() / ("penmime-writer-" + std::to_string(::getpid()));
  std::filesystem::create_directories(dir);
  const std::string out = (dir / "out.bvh").string();
  write_bvh(clip, out);
  write_bvh(clip, out);
  EXPECT_EQ(std::distance(std::filesystem::directory_iterator(dir), {}), 1)
      << "temporary file left behind";
  expect_same_clip(clip, read_bvh(out).clips[0]);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace penmime
