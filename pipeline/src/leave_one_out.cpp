#include "penmime/pipeline/leave_one_out.h"

#include <Eigen/Geometry>
#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <string>

#include "penmime/blend_weights.h"
#include "penmime/character_frame.h"
#include "penmime/clip.h"
#include "penmime/forward_kinematics.h"
#include "penmime/pipeline/blend_basis_fit.h"

namespace penmime {
namespace {

constexpr int kPhasesPerSegment = 4;
constexpr int kPhasesWithoutKeyframes = 8;

bool follows_sequence(const Module& module, const Example& example) {
  if (example.keyframes.size() != module.keyframe_sequence.size()) return false;
  for (size_t k = 0; k < example.keyframes.size(); ++k)
    if (example.keyframes[k].kind != module.keyframe_sequence[k]) return false;
  return true;
}

// The example's anchor times, as the engine's timewarp knots (timewarp.h):
// its first frame, its keyframes and its last frame, so that the whole
// example is sampled, not only the stretch between two keyframes.
std::vector<double> anchors(const Example& example, bool use_keyframes) {
  std::vector<double> times{0.0};
  if (use_keyframes)
    for (const Keyframe& k : example.keyframes) times.push_back(k.time);
  times.push_back(example.motion.duration());
  return times;
}

// Time of `phase` (anchor index plus fraction) on an example's anchors.
double aligned_time(const std::vector<double>& anchor_times, double phase) {
  const int last = static_cast<int>(anchor_times.size()) - 1;
  if (last <= 0) return anchor_times.empty() ? 0.0 : anchor_times[0];
  const int k = std::min(static_cast<int>(phase), last - 1);
  const double u = phase - k;
  return (1 - u) * anchor_times[k] + u * anchor_times[k + 1];
}

// The pose at `t` with joint 0 re-expressed relative to the pose's character
// frame, so that FK from the identity gives character-frame positions.
void canonical_pose(const Skeleton& skeleton, const Example& example, double t, int pelvis,
                    const Eigen::Vector3f& facing, Pose& pose,
                    std::vector<Eigen::Affine3f>& world) {
  sample_clip(example.motion, t, pose);
  forward_kinematics(skeleton, pose, example.motion.root_parent, world);
  const CharacterFrame frame = decompose_root(world[pelvis], facing).frame;
  const Eigen::Affine3f root = frame.to_world().inverse(Eigen::Isometry) * world[0];
  Eigen::Matrix3f rotation, scaling;
  root.computeRotationScaling(&rotation, &scaling);
  pose.rotations[0] = Eigen::Quaternionf(rotation);
  pose.translations[0] = root.translation();
  pose.scales[0] = scaling.diagonal();
}

Eigen::Vector3f quaternion_log(const Eigen::Quaternionf& q) {
  const Eigen::Vector3f v = q.vec();
  const float s = v.norm();
  if (s < 1e-8f) return v;
  return v * (std::atan2(s, q.w()) / s);
}

Eigen::Quaternionf quaternion_exp(const Eigen::Vector3f& v) {
  const float angle = v.norm();
  if (angle < 1e-8f) return Eigen::Quaternionf(1, v.x(), v.y(), v.z()).normalized();
  const Eigen::Vector3f axis = v * (std::sin(angle) / angle);
  return Eigen::Quaternionf(std::cos(angle), axis.x(), axis.y(), axis.z());
}

// Exact blend: weighted sum of hemisphere-aligned logs relative to `reference`.
void blend_poses(const std::vector<Pose>& poses, const std::vector<float>& weights, int reference,
                 Pose& out) {
  for (int j = 0; j < out.joint_count(); ++j) {
    const Eigen::Quaternionf ref = poses[reference].rotations[j];
    Eigen::Vector3f tangent = Eigen::Vector3f::Zero();
    out.translations[j].setZero();
    out.scales[j].setZero();
    for (size_t e = 0; e < poses.size(); ++e) {
      Eigen::Quaternionf relative = ref.conjugate() * poses[e].rotations[j];
      if (relative.w() < 0) relative.coeffs() = -relative.coeffs();
      tangent += weights[e] * quaternion_log(relative);
      out.translations[j] += weights[e] * poses[e].translations[j];
      out.scales[j] += weights[e] * poses[e].scales[j];
    }
    out.rotations[j] = (ref * quaternion_exp(tangent)).normalized();
  }
}

double mean_distance(const std::vector<Eigen::Affine3f>& a, const std::vector<Eigen::Affine3f>& b,
                     const Eigen::Affine3f& frame_a, const Eigen::Affine3f& frame_b) {
  double sum = 0;
  for (size_t j = 0; j < a.size(); ++j)
    sum += ((frame_a * a[j]).translation() - (frame_b * b[j]).translation()).norm();
  return sum / a.size();
}

class LeaveOneOut {
 public:
  LeaveOneOut(const Module& module, const Skeleton& skeleton, int pelvis,
              const Eigen::Vector3f& facing)
      : module_(module), skeleton_(skeleton), pelvis_(pelvis), facing_(facing) {
    use_keyframes_ = !module.keyframe_sequence.empty();
    for (const Example& e : module.examples) {
      if (e.motion.joint_count() != skeleton.joint_count() || e.motion.frame_count < 1)
        throw std::invalid_argument("leave_one_out_errors: example '" + e.name +
                                    "' does not have frames of the skeleton");
      use_keyframes_ = use_keyframes_ && follows_sequence(module, e);
    }
    for (const Example& e : module.examples) anchors_.push_back(anchors(e, use_keyframes_));
    const int joints = skeleton.joint_count();
    truth_.resize(joints, true);
    predicted_.resize(joints, true);
    world_truth_.resize(joints);
    world_predicted_.resize(joints);
  }

  double error(int left_out) {
    std::vector<int> others;
    std::vector<std::vector<float>> parameters;
    for (int e = 0; e < static_cast<int>(module_.examples.size()); ++e)
      if (e != left_out) {
        others.push_back(e);
        parameters.push_back(module_.examples[e].parameters);
      }
    const BlendBasis basis = fit_module_basis(module_.kind, parameters);
    std::vector<float> weights(others.size());
    blend_weights(basis, module_.examples[left_out].parameters.data(), weights.data());
    const int reference =
        static_cast<int>(std::max_element(weights.begin(), weights.end()) - weights.begin());

    std::vector<Pose> poses(others.size());
    for (Pose& p : poses) p.resize(skeleton_.joint_count(), true);
    const double last_phase = static_cast<double>(anchors_[left_out].size()) - 1;
    const int steps =
        use_keyframes_ ? kPhasesPerSegment * static_cast<int>(last_phase) : kPhasesWithoutKeyframes;
    double sum = 0;
    for (int s = 0; s <= steps; ++s) {
      const double phase = last_phase * s / steps;
      for (size_t o = 0; o < others.size(); ++o)
        canonical_pose(skeleton_, module_.examples[others[o]],
                       aligned_time(anchors_[others[o]], phase), pelvis_, facing_, poses[o],
                       world_predicted_);
      blend_poses(poses, weights, reference, predicted_);
      canonical_pose(skeleton_, module_.examples[left_out], aligned_time(anchors_[left_out], phase),
                     pelvis_, facing_, truth_, world_truth_);
      sum += distance_in_own_frames();
    }
    return sum / (steps + 1);
  }

 private:
  // Truth and prediction each relative to their own character frame.
  double distance_in_own_frames() {
    const Eigen::Affine3f identity = Eigen::Affine3f::Identity();
    forward_kinematics(skeleton_, truth_, identity, world_truth_);
    forward_kinematics(skeleton_, predicted_, identity, world_predicted_);
    const auto to_frame = [&](const std::vector<Eigen::Affine3f>& world) {
      return decompose_root(world[pelvis_], facing_).frame.to_world().inverse(Eigen::Isometry);
    };
    return mean_distance(world_truth_, world_predicted_, to_frame(world_truth_),
                         to_frame(world_predicted_));
  }

  const Module& module_;
  const Skeleton& skeleton_;
  int pelvis_;
  Eigen::Vector3f facing_;
  bool use_keyframes_ = false;
  std::vector<std::vector<double>> anchors_;
  Pose truth_, predicted_;
  std::vector<Eigen::Affine3f> world_truth_, world_predicted_;
};

}  // namespace

std::vector<double> leave_one_out_errors(const Module& module, const Skeleton& skeleton, int pelvis,
                                         const Eigen::Vector3f& facing_in_pelvis) {
  const int n = static_cast<int>(module.examples.size());
  std::vector<double> errors(n, std::numeric_limits<double>::quiet_NaN());
  if (n < 3) return errors;
  LeaveOneOut loo(module, skeleton, pelvis, facing_in_pelvis);
  for (int i = 0; i < n; ++i) errors[i] = loo.error(i);
  return errors;
}

}  // namespace penmime
