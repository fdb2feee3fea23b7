// The BVH reader on hand-written fixtures whose world positions are worked
// out below by hand (Rx(90): y->z, z->-y; Ry(90): z->x, x->-z; Rz(90): x->y, y->-x).

#include <gmock/gmock.h>

#include "penmime/forward_kinematics.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/import_error.h"
#include "test_support.h"

namespace penmime {
namespace {

using Eigen::Vector3f;

std::vector<Vector3f> world_positions(const Clip& clip, int frame) {
  Pose pose;
  pose.resize(clip.joint_count(), false);
  frame_pose(clip, frame, pose);
  std::vector<Eigen::Affine3f> world(clip.joint_count());
  forward_kinematics(clip.skeleton, pose, clip.root_parent, world);
  std::vector<Vector3f> out;
  for (const auto& m : world) out.push_back(m.translation());
  return out;
}

void expect_near(const Vector3f& actual, const Vector3f& expected, const std::string& what) {
  EXPECT_LT((actual - expected).norm(), 1e-4f)
      << what << ": got " << actual.transpose() << ", expected " << expected.transpose();
}

// Joint order of channel_orders.bvh: Hips, A (XYZ), B (YZX), B_end, C (6 channels), C_end.
void check_channel_orders(const std::string& path) {
  const Asset asset = read_bvh(path);
  ASSERT_EQ(asset.clips.size(), 1u);
  const Clip& clip = asset.clips[0];
  EXPECT_THAT(clip.skeleton.names, ::testing::ElementsAre("Hips", "A", "B", "B_end", "C", "C_end"));
  EXPECT_EQ(clip.frame_count, 2);
  EXPECT_DOUBLE_EQ(clip.frame_time, 0.5);

  // Frame 0: no rotation; C's position channels (2,0,0) replace its OFFSET (100,100,100).
  const auto p0 = world_positions(clip, 0);
  expect_near(p0[0], {1, 2, 3}, "Hips");
  expect_near(p0[1], {1, 12, 3}, "A");
  expect_near(p0[2], {1, 22, 3}, "B");
  expect_near(p0[3], {1, 27, 3}, "B_end");
  expect_near(p0[4], {3, 2, 3}, "C");
  expect_near(p0[5], {3, 2, 4}, "C_end");

  // Frame 1: Hips Rz(90); A = Rx(90) Ry(90) (XYZ order); B = Ry(0) Rz(90) Rx(90) (YZX order).
  // A = (1,2,3) + Rz(0,10,0) = (-9,2,3).
  // B = A + Rz Rx Ry (0,10,0) = A + Rz Rx (0,10,0) = A + Rz (0,0,10) = (-9,2,13).
  // B_end = B + Rz Rx Ry Rz Rx (0,5,0) = B + Rz Rx Ry (0,0,5) = B + Rz (5,0,0) = (-9,7,13).
  // The wrong order (Ry Rx for A) would put B at (1,2,3) + Rz (10,0,0) = (1,12,3).
  const auto p1 = world_positions(clip, 1);
  expect_near(p1[0], {1, 2, 3}, "Hips");
  expect_near(p1[1], {-9, 2, 3}, "A");
  expect_near(p1[2], {-9, 2, 13}, "B");
  expect_near(p1[3], {-9, 7, 13}, "B_end");
  expect_near(p1[4], {1, 4, 3}, "C");  // (1,2,3) + Rz (2,0,0)
  expect_near(p1[5], {1, 4, 4}, "C_end");
}

TEST(BvhReader, HonoursPerJointChannelOrderAndPositionChannels) {
  check_channel_orders(test::fixture("channel_orders.bvh"));
}

TEST(BvhReader, ReadsCrlfAndTabsLikeLf) {
  check_channel_orders(test::fixture("channel_orders_crlf.bvh"));
}

TEST(BvhReader, ErrorNamesFileAndLine) {
  const std::string text =
      "HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 3 Xrotation Yrotation Wrotation\n";
  try {
    parse_bvh(text, "mem.bvh");
    FAIL() << "accepted an unknown channel";
  } catch (const ImportError& e) {
    EXPECT_STREQ(e.what(), "mem.bvh:5: unknown channel 'Wrotation'");
  }
}

TEST(BvhReader, CmuFileHasPerJointOrdersAndFrameTimeWithoutLeadingZero) {
  PENMIME_SHARED_OR_SKIP(path, "mocap/cmu/131_01.bvh");
  const Asset asset = read_bvh(path);
  const Clip& clip = asset.clips[0];
  EXPECT_EQ(clip.frame_count, 994);
  EXPECT_NEAR(clip.fps(), 120.0, 0.01);
  EXPECT_EQ(clip.joint_count(), 31 + 7);  // 31 joints and 7 End Sites
}

}  // namespace
}  // namespace penmime
