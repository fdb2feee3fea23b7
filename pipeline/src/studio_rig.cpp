#include "penmime/pipeline/studio_rig.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "penmime/forward_kinematics.h"

namespace penmime::studio {
namespace {

using Eigen::AngleAxisf;
using Eigen::Quaternionf;
using Eigen::Vector3f;

float radians(float degrees) {
  return degrees * std::numbers::pi_v<float> / 180.0f;
}
Quaternionf rx(float degrees) {
  return Quaternionf(AngleAxisf(radians(degrees), Vector3f::UnitX()));
}
Quaternionf ry(float degrees) {
  return Quaternionf(AngleAxisf(radians(degrees), Vector3f::UnitY()));
}
Quaternionf rz(float degrees) {
  return Quaternionf(AngleAxisf(radians(degrees), Vector3f::UnitZ()));
}

enum Joint {
  kHips,
  kLeftUpLeg,
  kLeftLeg,
  kLeftFoot,
  kLeftToe,
  kLeftToeEnd,
  kRightUpLeg,
  kRightLeg,
  kRightFoot,
  kRightToe,
  kRightToeEnd,
  kSpine,
  kSpine1,
  kSpine2,
  kNeck,
  kHead,
  kHeadEnd,
  kLeftShoulder,
  kLeftArm,
  kLeftForeArm,
  kLeftHand,
  kLeftHandEnd,
  kRightShoulder,
  kRightArm,
  kRightForeArm,
  kRightHand,
  kRightHandEnd,
  kJointCount
};

// +1 for the figure's left (+X), -1 for its right.
float side_sign(Foot side) {
  return side == Foot::left ? 1.0f : -1.0f;
}

Vector3f mirrored(Vector3f v, Foot side) {
  v.x() *= side_sign(side);
  return v;
}

Skeleton build_skeleton() {
  const Proportions& b = kBody;
  Skeleton s;
  const auto add = [&s](const char* name, int parent, Vector3f offset) {
    s.names.emplace_back(name);
    s.parents.push_back(parent);
    s.rest_offsets.push_back(offset);
  };
  add("Hips", -1, {0, b.hip_height, 0});
  for (Foot side : {Foot::left, Foot::right}) {
    const bool left = side == Foot::left;
    const int up_leg = s.joint_count();
    add(left ? "LeftUpLeg" : "RightUpLeg", kHips, mirrored(b.hip_offset, side));
    add(left ? "LeftLeg" : "RightLeg", up_leg, {0, -b.thigh, 0});
    add(left ? "LeftFoot" : "RightFoot", up_leg + 1, {0, -b.shin, 0});
    add(left ? "LeftToeBase" : "RightToeBase", up_leg + 2, b.ball);
    add(left ? "LeftToeBase_end" : "RightToeBase_end", up_leg + 3, b.toe_tip);
  }
  add("Spine", kHips, {0, b.pelvis_to_spine, 0});
  add("Spine1", kSpine, {0, b.spine[0], 0});
  add("Spine2", kSpine1, {0, b.spine[1], 0});
  add("Neck", kSpine2, {0, b.spine[2], 0});
  add("Head", kNeck, {0, 0.10f, 0});
  add("Head_end", kHead, {0, 0.18f, 0});
  for (Foot side : {Foot::left, Foot::right}) {
    const bool left = side == Foot::left;
    const int shoulder = s.joint_count();
    add(left ? "LeftShoulder" : "RightShoulder", kSpine2, mirrored({0.03f, 0.10f, 0}, side));
    add(left ? "LeftArm" : "RightArm", shoulder, mirrored({0.14f, 0, 0}, side));
    add(left ? "LeftForeArm" : "RightForeArm", shoulder + 1, mirrored({0.28f, 0, 0}, side));
    add(left ? "LeftHand" : "RightHand", shoulder + 2, mirrored({0.25f, 0, 0}, side));
    add(left ? "LeftHand_end" : "RightHand_end", shoulder + 3, mirrored({0.18f, 0, 0}, side));
  }
  return s;
}

// Spine rotation (degrees, spread evenly over Spine, Spine1, Spine2) that leans
// the pelvis-to-neck line by `lean` degrees: the first 10 cm, pelvis to Spine,
// stay upright, so the spine bends a little more than the line leans.
float spine_angle_for_lean(float lean) {
  const Proportions& b = kBody;
  const auto line_angle = [&b](float spine) {
    float x = 0, y = b.pelvis_to_spine;
    for (int i = 0; i < 3; ++i) {
      const float a = radians(spine * (i + 1) / 3.0f);
      x += b.spine[i] * std::sin(a);
      y += b.spine[i] * std::cos(a);
    }
    return std::atan2(x, y) * 180.0f / std::numbers::pi_v<float>;
  };
  float lo = -120, hi = 120;
  for (int i = 0; i < 40; ++i) {
    const float mid = 0.5f * (lo + hi);
    (line_angle(mid) < lean ? lo : hi) = mid;
  }
  return 0.5f * (lo + hi);
}

Quaternionf hips_rotation(const BodyPose& b) {
  return ry(b.facing + b.hip_yaw) * rx(b.hip_pitch) * rz(b.hip_roll);
}

// A frame whose -Y points from `from` to `to`, its X the knee's hinge axis
// (perpendicular to the bone): the thigh's and the shin's frames then differ
// by a turn about X alone. Taking Z from a forward direction instead flips
// the frame when the bone points along it (a running back-kick's shin).
Quaternionf bone_frame(const Vector3f& from, const Vector3f& to, const Vector3f& hinge) {
  const Vector3f y = (from - to).normalized();
  const Vector3f x = (hinge - hinge.dot(y) * y).normalized();
  Eigen::Matrix3f m;
  m << x, y, x.cross(y);
  return Quaternionf(m);
}

struct LegSolution {
  Quaternionf thigh, shin;  // world rotations
};

// Two-joint IK (hip, knee, ankle): the law of cosines gives the hip's angle
// between the thigh and the hip-to-target line; the knee bends toward `pole`.
// A target out of reach straightens the leg toward it.
LegSolution solve_leg(const Vector3f& hip, const Vector3f& target, const Vector3f& pole) {
  const float a = kBody.thigh, b = kBody.shin;
  const Vector3f to_target = target - hip;
  const float d = std::clamp(to_target.norm(), std::abs(a - b) + 1e-4f, a + b - 1e-4f);
  const Vector3f u = to_target.normalized();
  const Vector3f v = (pole - pole.dot(u) * u).normalized();
  const float cos_hip = (a * a + d * d - b * b) / (2 * a * d);
  const Vector3f knee = hip + a * (cos_hip * u + std::sqrt(1 - cos_hip * cos_hip) * v);
  const Vector3f ankle = hip + d * u;
  const Vector3f hinge = v.cross(u);  // both bones lie in the plane of u and v
  return {bone_frame(hip, knee, hinge), bone_frame(knee, ankle, hinge)};
}

}  // namespace

const Skeleton& studio_skeleton() {
  static const Skeleton skeleton = build_skeleton();
  return skeleton;
}

FootPose planted_foot(const Eigen::Vector2f& spot, float yaw) {
  return {{spot.x(), kBody.ankle_height, spot.y()}, yaw, 0, 0, false};
}

FootPose rolled_foot(const Eigen::Vector2f& spot, float yaw, float pitch) {
  FootPose foot = planted_foot(spot, yaw);
  if (pitch <= 0) {
    foot.pitch = pitch;
    return foot;
  }
  const Vector3f ball = foot.ankle + ry(yaw) * kBody.ball;
  foot.ankle = ball - ry(yaw) * rx(pitch) * kBody.ball;
  foot.pitch = pitch;
  foot.toe = -pitch;
  return foot;
}

Eigen::Vector3f hip_joint(const BodyPose& body, Foot side) {
  return body.pelvis + hips_rotation(body) * mirrored(kBody.hip_offset, side);
}

Pose solve_pose(const BodyPose& b) {
  const Skeleton& s = studio_skeleton();
  std::array<Quaternionf, kJointCount> world;
  world.fill(Quaternionf::Identity());
  world[kHips] = hips_rotation(b);

  // The spine turns from the hips' yaw to the shoulders' and leans evenly.
  const float spine_bend = spine_angle_for_lean(b.bend), spine_tilt = spine_angle_for_lean(b.tilt);
  for (int i = 0; i < 3; ++i) {
    const float f = (i + 1) / 3.0f;
    world[kSpine + i] = ry(b.facing + b.hip_yaw + (b.shoulder_yaw - b.hip_yaw) * f) *
                        rx(spine_bend * f) * rz(spine_tilt * f);
  }
  // The head keeps the eyes near the horizon: it takes back most of the lean.
  world[kHead] =
      ry(b.facing + b.head_yaw) * rx(0.3f * spine_bend + b.head_pitch) * rz(0.3f * spine_tilt);
  world[kNeck] = world[kSpine2].slerp(0.5f, world[kHead]);
  world[kHeadEnd] = world[kHead];

  // Arms hang from the shoulders, half following the lean, half gravity.
  const Quaternionf upper =
      ry(b.facing + b.shoulder_yaw) * rx(0.5f * spine_bend) * rz(0.5f * spine_tilt);
  for (Foot side : {Foot::left, Foot::right}) {
    const int shoulder = side == Foot::left ? kLeftShoulder : kRightShoulder;
    const ArmPose& arm = b.arms[static_cast<int>(side)];
    const float sign = side_sign(side);
    world[shoulder] = world[kSpine2];
    world[shoulder + 1] = upper * rx(-arm.swing) * rz(-sign * (80.0f - arm.spread));
    world[shoulder + 2] = world[shoulder + 1] * ry(-sign * arm.elbow);
    world[shoulder + 3] = world[shoulder + 2];
    world[shoulder + 4] = world[shoulder + 3];
  }

  for (Foot side : {Foot::left, Foot::right}) {
    const int up_leg = side == Foot::left ? kLeftUpLeg : kRightUpLeg;
    const FootPose& foot = b.feet[static_cast<int>(side)];
    // Knees point over the toes, a little toward where the body faces.
    const Vector3f pole =
        (ry(foot.yaw) * Vector3f::UnitZ() + ry(b.facing) * Vector3f::UnitZ()).normalized();
    const LegSolution leg = solve_leg(hip_joint(b, side), foot.ankle, pole);
    world[up_leg] = leg.thigh;
    world[up_leg + 1] = leg.shin;
    world[up_leg + 2] = ry(foot.yaw) * rx(foot.pitch);
    world[up_leg + 3] = world[up_leg + 2] * rx(foot.toe);
    world[up_leg + 4] = world[up_leg + 3];
  }

  Pose pose;
  pose.resize(kJointCount, false);
  for (int j = 0; j < kJointCount; ++j) {
    const int parent = s.parents[j];
    pose.rotations[j] = parent < 0 ? world[j] : (world[parent].conjugate() * world[j]).normalized();
    pose.translations[j] = s.rest_offsets[j];
  }
  pose.translations[kHips] = b.pelvis;
  return pose;
}

float facing_from_sides(const BodyPose& body) {
  const Skeleton& s = studio_skeleton();
  const Pose pose = solve_pose(body);
  std::vector<Eigen::Affine3f> world(s.joint_count());
  forward_kinematics(s, pose, Eigen::Affine3f::Identity(), world);
  Vector3f lateral = Vector3f::Zero();
  for (int j = 0; j < s.joint_count(); ++j)
    if (s.names[j].starts_with("Left"))
      lateral +=
          world[j].translation() - world[s.find("Right" + s.names[j].substr(4))].translation();
  const Vector3f local = ry(body.facing).conjugate() * lateral;
  return -std::atan2(local.z(), local.x()) * 180.0f / std::numbers::pi_v<float>;
}

Clip studio_clip(const std::string& name, const std::vector<BodyPose>& frames, double fps) {
  constexpr float kCentimetres = 100.0f;
  Clip clip;
  clip.name = name;
  clip.skeleton = studio_skeleton();
  for (Vector3f& offset : clip.skeleton.rest_offsets) offset *= kCentimetres;
  clip.frame_time = 1.0 / fps;
  clip.allocate(static_cast<int>(frames.size()), false);
  const size_t joints = clip.joint_count();
  for (size_t f = 0; f < frames.size(); ++f) {
    const Pose pose = solve_pose(frames[f]);
    for (size_t j = 0; j < joints; ++j) {
      clip.rotations[f * joints + j] = pose.rotations[j];
      clip.translations[f * joints + j] = pose.translations[j] * kCentimetres;
    }
  }
  return clip;
}

}  // namespace penmime::studio
