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
