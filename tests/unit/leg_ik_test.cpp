// Leg IK moves the ankle onto a reachable target, keeps the bone lengths, the
// knee in the plane the animation bent it in and the foot's world
// orientation, and leaves the world transforms consistent with the pose; an
// ankle the rig hangs off the root (an IK target) is moved with the shin.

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
  const LegChain leg{Leg{1, 2, 3, 4}, descendants(s, 1), std::nullopt};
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

    solve_leg_ik(s, leg, target, Vector3f::UnitX(), pose, world);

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

// root, pelvis, hip, knee, ankle, toe: RobotExpressive's layout, the ankle
// (an IK target) a child of the root beside the pelvis, placed where the
// shin ends in the rest pose.
Skeleton detached_foot_skeleton() {
  Skeleton s;
  s.names = {"root", "pelvis", "hip", "knee", "ankle", "toe"};
  s.parents = {-1, 0, 1, 2, 0, 4};
  s.rest_offsets = {Vector3f::Zero(),       Vector3f(0, 1, 0),        Vector3f(0.1f, -0.05f, 0),
                    Vector3f(0, -0.45f, 0), Vector3f(0.1f, 0.08f, 0), Vector3f(0, -0.05f, 0.14f)};
  return s;
}

TEST(LegIk, MovesAFootThatHangsOffTheRootWithTheShin) {
  const Skeleton s = detached_foot_skeleton();
  const Leg leg{2, 3, 4, 5};
  std::mt19937 rng(11);
  std::uniform_real_distribution<float> unit(-1, 1);
  int reached = 0;
  for (int trial = 0; trial < 200; ++trial) {
    // The reference: the ankle on the shin's end, 0.42 m below the knee.
    Pose pose;
    pose.resize(6, false);
    pose.translations = s.rest_offsets;
    std::vector<Eigen::Affine3f> world(6);
    forward_kinematics(s, pose, Eigen::Affine3f::Identity(), world);
    const std::optional<LegChain> chain = leg_chain(s, leg, world);
    ASSERT_TRUE(chain);
    ASSERT_TRUE(chain->ankle_in_knee);
    ASSERT_TRUE(chain->ankle_in_knee->isApprox(Vector3f(0, -0.42f, 0), 1e-5f));
    // A frame of the blend: the leg turned, the knee bent, the foot drawn
    // somewhere near (the root carried it on by its own travel).
    pose.rotations[1] = random_rotation(rng, 0.3f);
    pose.rotations[2] = random_rotation(rng, 0.6f);
    pose.rotations[3] =
        Quaternionf(Eigen::AngleAxisf(0.2f + 0.8f * std::abs(unit(rng)), Vector3f::UnitX()));
    pose.rotations[4] = random_rotation(rng, 0.5f);
    pose.translations[4] += 0.2f * Vector3f(unit(rng), unit(rng), unit(rng));
    forward_kinematics(s, pose, Eigen::Affine3f::Identity(), world);
    const Eigen::Matrix3f foot = world[4].linear();
    const Vector3f hip = world[2].translation();
    const Vector3f target = hip + (0.45f + 0.4f * std::abs(unit(rng))) *
                                      Vector3f(unit(rng), -1, unit(rng)).normalized();

    solve_leg_ik(s, *chain, target, Vector3f::UnitX(), pose, world);

    const float missed = (world[4].translation() - target).norm();
    EXPECT_LT(missed, 1e-4f) << "trial " << trial;
    reached += missed < 1e-4f;
    const Vector3f knee = world[3].translation();
    EXPECT_NEAR((knee - world[2].translation()).norm(), 0.45f, 1e-4f);
    EXPECT_NEAR((world[4].translation() - knee).norm(), 0.42f, 1e-4f) << "the foot left the shin";
    EXPECT_TRUE(world[4].linear().isApprox(foot, 1e-4f)) << "the foot turned";
    std::vector<Eigen::Affine3f> recomputed(6);
    forward_kinematics(s, pose, Eigen::Affine3f::Identity(), recomputed);
    for (int j = 0; j < 6; ++j)
      EXPECT_TRUE(recomputed[j].matrix().isApprox(world[j].matrix(), 1e-4f)) << j;
  }
  EXPECT_EQ(reached, 200);
}

TEST(LegIk, RefusesAnAnkleBelowTheHipButBesideTheKnee) {
  Skeleton s = detached_foot_skeleton();
  s.parents[4] = 2;  // the ankle hangs off the hip, beside the knee
  std::vector<Eigen::Affine3f> world(6);
  Pose pose;
  pose.resize(6, false);
  pose.translations = s.rest_offsets;
  forward_kinematics(s, pose, Eigen::Affine3f::Identity(), world);
  EXPECT_FALSE(leg_chain(s, Leg{2, 3, 4, 5}, world));
  EXPECT_FALSE(leg_chain(s, Leg{0, 3, 4, 5}, world)) << "the root is no hip";
}

}  // namespace
}  // namespace penmime
