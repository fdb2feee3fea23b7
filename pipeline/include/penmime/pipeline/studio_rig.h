#pragma once
// The studio figure: a 1.75 m humanoid skeleton and the animator's rig that
// poses it. A pose is described the way an animator keys it (where the
// pelvis is, how the hips and shoulders turn, how far the spine leans, where
// each foot is planted, how the arms swing) and the rig solves the joint
// rotations: two-joint IK for the legs, the lean spread over the spine.
//
// World frame of DESIGN §2 (metres, +Y up, the figure faces +Z, its left is
// +X). Angles in the rig's inputs are degrees, like an animator's channels.

#include <array>
#include <string>
#include <vector>

#include "penmime/clip.h"
#include "penmime/motion_set.h"

namespace penmime::studio {

// Proportions of the figure, metres.
struct Proportions {
  float hip_height = 0.99f;  // Hips joint above the ground, standing
  float thigh = 0.43f, shin = 0.42f;
  float ankle_height = 0.08f;                       // ankle joint above the ground
  Eigen::Vector3f ball{0.0f, -0.06f, 0.13f};        // ankle to the ball of the foot
  Eigen::Vector3f toe_tip{0.0f, 0.0f, 0.06f};       // ball to the tip of the toes
  Eigen::Vector3f hip_offset{0.09f, -0.06f, 0.0f};  // Hips to the left hip joint
  std::array<float, 3> spine{0.12f, 0.12f, 0.14f};  // Spine -> Spine1 -> Spine2 -> Neck
  float pelvis_to_spine = 0.10f;
  float leg() const { return thigh + shin; }
};
inline const Proportions kBody{};

// Hips, Spine, Spine1, Spine2, Neck, Head, Left/Right Shoulder, Arm, ForeArm,
// Hand, UpLeg, Leg, Foot, ToeBase and End Sites (`*_end`): 27 joints, in the
// order a BVH file lists them, rest pose a T-pose.
const Skeleton& studio_skeleton();

// A foot in the world: where its ankle is, which way it points, how far it is
// pitched (> 0 toes down, heel up) and how far the toes bend back up (< 0).
struct FootPose {
  Eigen::Vector3f ankle = Eigen::Vector3f::Zero();
  float yaw = 0, pitch = 0, toe = 0;  // degrees
  bool airborne = false;              // carried by the body in a jump, not by the ground
};

struct ArmPose {
  float swing = 0;   // degrees, > 0 forward of hanging straight down
  float elbow = 0;   // degrees of flexion
  float spread = 0;  // degrees away from the side, > 0 out
};

// One frame of the animator's channels.
struct BodyPose {
  Eigen::Vector3f pelvis = Eigen::Vector3f::Zero();  // world position of the Hips joint
  float facing = 0;  // degrees of yaw (DESIGN §2: 0 faces +Z, > 0 turns left)
  // Relative to the facing, degrees: the hips turn with the striding leg and
  // drop on the swing side; the shoulders counter-rotate against them.
  float hip_yaw = 0, hip_roll = 0, hip_pitch = 0, shoulder_yaw = 0;
  // Lean of the line from the pelvis to the neck, degrees (> 0 forward / to the
  // figure's right): what the pipeline measures as bend_stretch and tilt.
  float bend = 0, tilt = 0;
  float head_yaw = 0, head_pitch = 0;  // relative to the facing and the horizon
  std::array<FootPose, 2> feet;        // indexed by Foot
  std::array<ArmPose, 2> arms;         // indexed by Foot (the arm on that side)
};

// Flat-footed on the ground: the ankle above `spot` (world x, z).
FootPose planted_foot(const Eigen::Vector2f& spot, float yaw);
// The same foot rolled by `pitch` degrees about its heel (pitch < 0, the
// ankle stays put) or about the ball of the foot (pitch > 0, the ball and the
// toes stay flat on the ground): a planted foot never slides while it rolls.
FootPose rolled_foot(const Eigen::Vector2f& spot, float yaw, float pitch);

// World position of the hip joint of `side` for a pose's pelvis channels.
Eigen::Vector3f hip_joint(const BodyPose& body, Foot side);

// The facing (yaw, degrees) that the body's left-to-right line gives, summed
// over every left/right joint pair (as importers and analysis find a figure's
// facing), relative to the pose's facing: 0 when the limbs balance front to back.
float facing_from_sides(const BodyPose& body);

// The joint rotations of a pose (two-joint IK for the legs, knees toward the toes).
Pose solve_pose(const BodyPose& body);

// A clip of the studio skeleton from one pose per frame, in centimetres (as
// BVH files usually are; the importer converts them back to metres).
Clip studio_clip(const std::string& name, const std::vector<BodyPose>& frames, double fps);

}  // namespace penmime::studio
