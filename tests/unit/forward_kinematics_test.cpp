// Forward kinematics composes parent * T * R * S down the hierarchy, starting
// from root_parent.

#include <gtest/gtest.h>

#include "penmime/clip.h"
#include "penmime/forward_kinematics.h"

namespace penmime {
namespace {

using Eigen::AngleAxisf;
using Eigen::Vector3f;

Skeleton chain() {
  Skeleton s;
  s.names = {"root", "mid", "tip"};
  s.parents = {-1, 0, 1};
  s.rest_offsets = {Vector3f::Zero(), Vector3f(0, 1, 0), Vector3f(0, 1, 0)};
  return s;
}

TEST(ForwardKinematics, RotatesChildrenAboutTheirParent) {
  const Skeleton s = chain();
  Pose pose;
  pose.resize(3, false);
  pose.translations = s.rest_offsets;
  pose.translations[0] = Vector3f(5, 0, 0);
  pose.rotations[1] = Eigen::Quaternionf(AngleAxisf(M_PI / 2, Vector3f::UnitZ()));  // y -> -x
  std::vector<Eigen::Affine3f> world(3);
  forward_kinematics(s, pose, Eigen::Affine3f::Identity(), world);
  EXPECT_TRUE(world[1].translation().isApprox(Vector3f(5, 1, 0), 1e-6f));
  EXPECT_TRUE(world[2].translation().isApprox(Vector3f(4, 1, 0), 1e-6f));
}

TEST(ForwardKinematics, AppliesRootParentAndScales) {
  const Skeleton s = chain();
  Pose pose;
  pose.resize(3, true);
  pose.translations = s.rest_offsets;
  pose.scales[1] = Vector3f(1, 3, 1);  // stretches the mid joint's children along y
  Eigen::Affine3f parent = Eigen::Affine3f::Identity();
  parent.translate(Vector3f(0, 0, 2)).scale(2.0f);
  std::vector<Eigen::Affine3f> world(3);
  forward_kinematics(s, pose, parent, world);
  EXPECT_TRUE(world[1].translation().isApprox(Vector3f(0, 2, 2), 1e-6f));
  EXPECT_TRUE(world[2].translation().isApprox(Vector3f(0, 8, 2), 1e-6f));
}

TEST(SampleClip, InterpolatesBetweenFramesAndClamps) {
  Clip clip;
  clip.skeleton = chain();
  clip.frame_time = 0.5;
  clip.allocate(2, false);
  for (int j = 0; j < 3; ++j) {
    clip.translations[j] = clip.translations[3 + j] = clip.skeleton.rest_offsets[j];
  }
  clip.translations[3] = Vector3f(2, 0, 0);
  clip.rotations[3 + 1] = Eigen::Quaternionf(AngleAxisf(M_PI / 2, Vector3f::UnitZ()));
  Pose pose;
  pose.resize(3, false);
  sample_clip(clip, 0.25, pose);
  EXPECT_TRUE(pose.translations[0].isApprox(Vector3f(1, 0, 0), 1e-6f));
  EXPECT_NEAR(pose.rotations[1].angularDistance(Eigen::Quaternionf::Identity()), M_PI / 4, 1e-5);
  sample_clip(clip, 7.0, pose);
  EXPECT_TRUE(pose.translations[0].isApprox(Vector3f(2, 0, 0), 1e-6f));
  sample_clip(clip, -1.0, pose);
  EXPECT_TRUE(pose.translations[0].isZero());
  EXPECT_DOUBLE_EQ(clip.duration(), 0.5);
}

}  // namespace
}  // namespace penmime
