// Leg IK moves the ankle onto a reachable target, keeps the bone lengths, the
// knee in the plane the animation bent it in and the foot's world
// orientation, and leaves the world transforms consistent with the pose.

#include <gtest/gtest.h>

#include <random>

#include "penmime/forward_kinematics.h"
#include "penmime/leg_ik.h"

namespace penmime {
namespace {

using Eigen::Quaternionf;
using Eigen::Vector3f;

// pelvis, hip, knee, ankle, toe: a leg of 0.45 + 0.42 m hanging from a pelvis at 1 m.
Skeleton leg_skeleton() {
  Skeleton s;
  s.names = {"pelvis", "hip", "knee", "ankle", "toe"};
  s.parents = {-1, 0, 1, 2, 3};
  s.rest_offsets = {Vector3f(0, 1, 0), Vector3f(0.1f, -0.05f, 0), Vector3f(0, -0.45f, 0),
                    Vector3f(0, -0.42f, 0), Vector3f(0, -0.05f, 0.14f)};
  return s;
}

Quaternionf random_rotation(std::mt19937& rng, float max_angle) {
  std::uniform_real_distribution<float> unit(-1, 1);
  const Vector3f axis = Vector3f(unit(rng), unit(rng), unit(rng)).normalized();
  return Quaternionf(Eigen::AngleAxisf(max_angle * unit(rng), axis));
}

TEST(LegIk, ReachesTheTargetKeepingBonesKneePlaneAndFoot) {
  const Skeleton s = leg_skeleton();
  const Leg leg{1, 2, 3, 4};
  const std::vector<int> below_hip = descendants(s, leg.hip);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> unit(-1, 1);
  int reached = 0;
  for (int trial = 0; trial < 200; ++trial) {
    Pose pose;
    pose.resize(5, false);
    pose.translations = s.rest_offsets;
    pose.rotations[0] = random_rotation(rng, 0.5f);
    pose.rotations[1] = random_rotation(rng, 0.8f);
    // The knee bent forward some, so the leg's plane is defined.
    pose.rotations[2] =
        Quaternionf(Eigen::AngleAxisf(0.2f + 0.8f * std::abs(unit(rng)), Vector3f::UnitX()));
    pose.rotations[3] = random_rotation(rng, 0.5f);
    std::vector<Eigen::Affine3f> world(5);
    forward_kinematics(s, pose, Eigen::Affine3f::Identity(), world);
    const std::vector<Eigen::Affine3f> before = world;
    const Vector3f hip = world[1].translation(), knee = world[2].translation(),
                   ankle = world[3].translation();
    const Vector3f normal = (hip - knee).cross(ankle - knee).normalized();
    // A target within reach: somewhere between half and nearly all the leg's length.
    const Vector3f direction = Vector3f(unit(rng), -1, unit(rng)).normalized();
    const Vector3f target = hip + (0.45f + 0.4f * std::abs(unit(rng))) * direction;

    solve_leg_ik(s, leg, below_hip, target, Vector3f::UnitX(), pose, world);

    EXPECT_LT((world[3].translation() - target).norm(), 1e-4f) << "trial " << trial;
    reached += (world[3].translation() - target).norm() < 1e-4f;
    const Vector3f new_knee = world[2].translation();
    EXPECT_NEAR((new_knee - world[1].translation()).norm(), 0.45f, 1e-4f);
    EXPECT_NEAR((world[3].translation() - new_knee).norm(), 0.42f, 1e-4f);
    // The knee turned in its plane and the hip swung the plane: its normal
    // is the old one turned as the hip turned (no twist about the leg).
    const Vector3f new_normal =
        (world[1].translation() - new_knee).cross(world[3].translation() - new_knee).normalized();
    const Eigen::Matrix3f hip_turn = world[1].linear() * before[1].linear().transpose();
    EXPECT_GT(new_normal.dot(hip_turn * normal), 0.9999f) << "trial " << trial;
    EXPECT_TRUE(world[3].linear().isApprox(before[3].linear(), 1e-4f)) << "the foot turned";
    // The world transforms are those of the pose.
    std::vector<Eigen::Affine3f> recomputed(5);
    forward_kinematics(s, pose, Eigen::Affine3f::Identity(), recomputed);
    for (int j = 0; j < 5; ++j)
      EXPECT_TRUE(recomputed[j].matrix().isApprox(world[j].matrix(), 1e-4f)) << j;
  }
  EXPECT_EQ(reached, 200);
}

}  // namespace
}  // namespace penmime
