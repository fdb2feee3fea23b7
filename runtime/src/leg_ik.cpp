#include "penmime/leg_ik.h"

#include <algorithm>
#include <cmath>
#include "cpu_clones.h"
#include "penmime/forward_kinematics.h"

namespace penmime {
namespace {

// The world rotation r as seen in the frame of a joint whose world rotation
// is W: W^-1 r W, the same angle about r's axis turned into that frame (W^T
// times it: legs are unscaled).
Eigen::Quaternionf in_joint_frame(const Eigen::Quaternionf& r, const Eigen::Matrix3f& world) {
  const Eigen::Vector3f axis = world.transpose() * r.vec();
  return {r.w(), axis.x(), axis.y(), axis.z()};
}

}  // namespace

std::optional<LegChain> leg_chain(const Skeleton& skeleton, const Leg& leg,
                                  std::span<const Eigen::Affine3f> reference) {
  if (leg.hip <= 0 || leg.knee <= 0 || leg.ankle <= 0) return std::nullopt;
  if (!skeleton.descends_from(leg.knee, leg.hip)) return std::nullopt;
  LegChain chain{leg, descendants(skeleton, leg.hip), std::nullopt};
  if (skeleton.descends_from(leg.ankle, leg.knee)) return chain;
  if (!ankle_detached(skeleton, leg)) return std::nullopt;
  chain.ankle_in_knee = reference[leg.knee].inverse() * reference[leg.ankle].translation();
  chain.below_hip.push_back(leg.ankle);
  for (int j : descendants(skeleton, leg.ankle)) chain.below_hip.push_back(j);
  std::sort(chain.below_hip.begin(), chain.below_hip.end());
  return chain;
}

bool ankle_detached(const Skeleton& skeleton, const Leg& leg) {
  return leg.hip >= 0 && leg.ankle >= 0 && !skeleton.descends_from(leg.ankle, leg.hip);
}

Eigen::Vector3f shin_end(const LegChain& chain, std::span<const Eigen::Affine3f> world) {
  return chain.ankle_in_knee ? Eigen::Vector3f(world[chain.leg.knee] * *chain.ankle_in_knee)
                             : world[chain.leg.ankle].translation();
}

PENMIME_CPU_CLONES void solve_leg_ik(const Skeleton& skeleton, const LegChain& chain,
                                     const Eigen::Vector3f& target,
                                     const Eigen::Vector3f& bend_axis, Pose& pose,
                                     std::span<Eigen::Affine3f> world) {
  const Leg& leg = chain.leg;
  const Eigen::Vector3f a = world[leg.hip].translation(), b = world[leg.knee].translation(),
                        c = shin_end(chain, world);
  const float thigh = (b - a).norm(), shin = (c - b).norm();
  const int hip_parent = skeleton.parents[leg.hip];
  if (thigh < 1e-6f || shin < 1e-6f || hip_parent < 0) return;

  // Knee: interior angle from the law of cosines for the reachable distance.
  const float margin = 1e-4f * (thigh + shin);
  const float reach =
      std::clamp((target - a).norm(), std::abs(thigh - shin) + margin, thigh + shin - margin);
  // The knee turns by wanted - now about the knee plane's normal, both
  // angles known by their cosine and sine: the turn's cosine and sine by the
  // difference formulas, and its quaternion (1 + cos, sin * axis) normalised
  // (the half-angle), with no trigonometric call.
  const float cos_wanted =
      std::clamp((thigh * thigh + shin * shin - reach * reach) / (2 * thigh * shin), -1.0f, 1.0f);
  const float sin_wanted = std::sqrt(1 - cos_wanted * cos_wanted);
  const Eigen::Vector3f u = a - b, v = c - b, cross = u.cross(v);
  const float cos_now = u.dot(v) / (thigh * shin), sin_now = cross.norm() / (thigh * shin);
  const float cos_turn = cos_wanted * cos_now + sin_wanted * sin_now;
  const float sin_turn = sin_wanted * cos_now - cos_wanted * sin_now;
  const Eigen::Vector3f normal = sin_now > 1e-6f ? Eigen::Vector3f(cross.normalized()) : bend_axis;
  const Eigen::Vector3f axis = sin_turn * normal;
  const Eigen::Quaternionf knee_turn =
      Eigen::Quaternionf(1 + cos_turn, axis.x(), axis.y(), axis.z()).normalized();

  // Hip: the smallest rotation taking the new ankle direction onto the target.
  const Eigen::Vector3f ankle = b + knee_turn * (c - b);
  const Eigen::Quaternionf hip_turn = Eigen::Quaternionf::FromTwoVectors(ankle - a, target - a);

  // A joint whose world rotation W turns by R, beyond what its parent turns,
  // has its local rotation L become L * (W^-1 R W). The hip turns by
  // hip_turn, the knee by knee_turn more, and the ankle back by both, so
  // that the foot keeps its world rotation.
  const auto turn = [&](int joint, const Eigen::Quaternionf& r) {
    pose.rotations[joint] =
        (pose.rotations[joint] * in_joint_frame(r, world[joint].linear())).normalized();
  };
  turn(leg.hip, hip_turn);
  turn(leg.knee, knee_turn);
  if (chain.ankle_in_knee) {
    // Its parent did not turn: its rotation is kept, it moves to the shin's end.
    const Eigen::Vector3f end = a + hip_turn * (ankle - a);
    pose.translations[leg.ankle] = world[skeleton.parents[leg.ankle]].inverse() * end;
  } else {
    turn(leg.ankle, (hip_turn * knee_turn).conjugate());
  }

  joint_world(world[hip_parent], pose, leg.hip, world[leg.hip]);
  for (int j : chain.below_hip) joint_world(world[skeleton.parents[j]], pose, j, world[j]);
}

std::vector<int> descendants(const Skeleton& skeleton, int joint) {
  std::vector<bool> below(skeleton.joint_count(), false);
  std::vector<int> out;
  for (int j = joint + 1; j < skeleton.joint_count(); ++j) {
    const int p = skeleton.parents[j];
    if (p == joint || (p >= 0 && below[p])) {
      below[j] = true;
      out.push_back(j);
    }
  }
  return out;
}

}  // namespace penmime
