// The recorder of one measured run (motion_metrics_parts.h): foot slide,
// transition latency and smoothness, pose integrity and the plotted timeline.

#include <algorithm>
#include <cmath>

#include "motion_metrics_parts.h"
#include "penmime/forward_kinematics.h"
#include "penmime/leg_ik.h"

namespace penmime::metrics {
namespace {

constexpr float kBoneTolerance = 1e-3f;  // m: float error of FK far from the origin stays below
// A joint turning more than this between two frames of an example is a flip
// of the data (e.g. a knee's twist jumping by 180°), not motion: it is
// counted, and left out of the examples' largest angular velocity.
constexpr double kFlipAngle = M_PI / 2;

// Angle between two unit quaternions, radians.
double rotation_angle(const Eigen::Quaternionf& a, const Eigen::Quaternionf& b) {
  const Eigen::Quaternionf d = a.conjugate() * b;
  return 2.0 *
         std::atan2(static_cast<double>(d.vec().norm()), std::abs(static_cast<double>(d.w())));
}

MeanMax mean_max(const std::vector<double>& values) {
  if (values.empty()) return {};
  double sum = 0, most = 0;
  for (double v : values) {
    sum += v;
    most = std::max(most, v);
  }
  return {sum / values.size(), most};
}

MedianMax median_max(std::vector<double> values) {
  if (values.empty()) return {};
  std::sort(values.begin(), values.end());
  const size_t n = values.size();
  const double median = n % 2 ? values[n / 2] : 0.5 * (values[n / 2 - 1] + values[n / 2]);
  return {median, values.back()};
}

double mean_distance(const std::vector<Eigen::Vector3f>& a, const std::vector<Eigen::Vector3f>& b) {
  double sum = 0;
  for (size_t j = 0; j < a.size(); ++j) sum += (a[j] - b[j]).norm();
  return a.empty() ? 0 : sum / a.size();
}

bool finite(std::span<const Eigen::Affine3f> world) {
  for (const Eigen::Affine3f& m : world)
    if (!m.matrix().allFinite()) return false;
  return true;
}

// The joints from the root down to the pelvis: their offsets are animated
// (the pelvis travels), so their bones have no fixed length.
std::vector<bool> root_chain(const MotionSet& set) {
  std::vector<bool> on(set.skeleton.joint_count(), false);
  for (int j = set.pelvis; j >= 0; j = set.skeleton.parents[j]) on[j] = true;
  return on;
}

}  // namespace

void positions_in_frame(std::span<const Eigen::Affine3f> world, const CharacterFrame& frame,
                        std::vector<Eigen::Vector3f>& out) {
  const Eigen::Affine3f to_frame = frame.to_world().inverse(Eigen::Isometry);
  out.resize(world.size());
  for (size_t j = 0; j < world.size(); ++j) out[j] = to_frame * world[j].translation();
}

RunRecorder::RunRecorder(const MotionSet& set, float transition_time)
    : set_(set), transition_time_(transition_time) {
  for (int f = 0; f < 2; ++f) {
    const Leg& leg = set.legs[f];
    contact_joint_[f] = leg.toe >= 0 ? leg.toe : leg.ankle;
  }
  const int joints = set.skeleton.joint_count();
  const std::vector<bool> chain = root_chain(set);
  for (int j = 1; j < joints; ++j)
    if (!chain[j]) checked_bones_.push_back(j);
  // A detached foot (leg_ik.h) hangs off the root: its bone is the shin's.
  bone_start_ = set.skeleton.parents;
  for (const Leg& leg : set.legs)
    if (leg.knee > 0 && ankle_detached(set.skeleton, leg)) bone_start_[leg.ankle] = leg.knee;
  bone_min_.assign(joints, INFINITY);
  bone_max_.assign(joints, 0);
  Pose pose, previous;
  std::vector<Eigen::Affine3f> world(joints);
  for (const Module& m : set.modules)
    for (const Example& e : m.examples) {
      pose.resize(joints, e.motion.has_scales());
      for (int f = 0; f < e.motion.frame_count; ++f) {
        frame_pose(e.motion, f, pose);
        forward_kinematics(set.skeleton, pose, e.motion.root_parent, world);
        for (int j : checked_bones_) {
          const int p = bone_start_[j];
          const float length = (world[j].translation() - world[p].translation()).norm();
          bone_min_[j] = std::min(bone_min_[j], length);
          bone_max_[j] = std::max(bone_max_[j], length);
        }
        for (int j = 0; f > 0 && j < joints; ++j) {
          const double angle = rotation_angle(previous.rotations[j], pose.rotations[j]);
          if (angle > kFlipAngle)
            ++example_flips_;
          else
            example_angular_velocity_ =
                std::max(example_angular_velocity_, angle / e.motion.frame_time);
        }
        previous = pose;
      }
    }
}

void RunRecorder::frame(ModuleKind wanted, ModuleKind before, double request_time,
                        const ShownFrame& shown, const MotionEngine& loose,
                        const MotionEngine& unfaded) {
  loose_before_.swap(loose_now_);
  positions_in_frame(loose.world_transforms(), loose.character_frame(), loose_now_);
  positions_in_frame(unfaded.world_transforms(), unfaded.character_frame(), unfaded_now_);
  track_contacts(shown.world, shown.contacts, shown_paths_, shown_slides_);
  track_contacts(loose.world_transforms(), loose.contacts(), loose_paths_, loose_slides_);
  track_requests(wanted, before, request_time, shown, unfaded);
  track_appearance(shown.time);
  track_smoothness(shown);
  track_integrity(shown);
  record_timeline(shown);
  ++frames_;
}

void RunRecorder::track_contacts(std::span<const Eigen::Affine3f> world,
                                 std::array<bool, 2> contacts, std::array<ContactPath, 2>& paths,
                                 std::vector<double>& slides) {
  for (int f = 0; f < 2; ++f) {
    if (contact_joint_[f] < 0) continue;
    const Eigen::Vector3f p = world[contact_joint_[f]].translation();
    const Eigen::Vector2f ground(p.x(), p.z());
    ContactPath& c = paths[f];
    if (contacts[f] && c.on) c.path += (ground - c.last).norm();
    if (contacts[f] && !c.on) c.path = 0;
    if (!contacts[f] && c.on) slides.push_back(100 * c.path);
    c.on = contacts[f];
    c.last = ground;
  }
}

void RunRecorder::track_requests(ModuleKind wanted, ModuleKind before, double request_time,
                                 const ShownFrame& shown, const MotionEngine& unfaded) {
  if (wanted == before || !set_.find(wanted))
    pending_.reset();
  else if (!pending_ || pending_->module != wanted)
    pending_ = Pending{wanted, request_time};
  for (const MotionEvent& e : shown.events) {
    if (e.kind != MotionEvent::Kind::transition) continue;
    transition_log_.push_back({e.time, e.from, e.to});
    window_end_ = e.time + transition_time_;
    appearance_.reset();  // a newer transition takes over an unfinished one
    if (!pending_ || pending_->module != e.to) continue;
    ++requested_transitions_;
    latencies_.push_back(e.time - pending_->time);
    // The unfaded engine shows the new motion alone only if it changed module in step.
    const bool in_step =
        std::any_of(unfaded.events().begin(), unfaded.events().end(), [&](const MotionEvent& u) {
          return u.kind == MotionEvent::Kind::transition && u.to == e.to;
        });
    if (in_step && !loose_before_.empty()) appearance_ = Appearance{pending_->time, loose_before_};
    pending_.reset();
  }
}

void RunRecorder::track_appearance(double time) {
  if (!appearance_) return;
  if (mean_distance(loose_now_, unfaded_now_) > mean_distance(loose_now_, appearance_->held))
    return;
  visible_latencies_.push_back(time - appearance_->request_time);
  appearance_.reset();
}

void RunRecorder::track_smoothness(const ShownFrame& shown) {
  const auto& rotations = shown.pose->rotations;
  const double dt = shown.time - previous_time_;
  if (!previous_rotations_.empty() && dt > 0 && shown.time <= window_end_)
    for (size_t j = 0; j < rotations.size(); ++j)
      transition_angular_velocity_ = std::max(
          transition_angular_velocity_, rotation_angle(previous_rotations_[j], rotations[j]) / dt);
  previous_rotations_.assign(rotations.begin(), rotations.end());
}

void RunRecorder::track_integrity(const ShownFrame& shown) {
  if (!finite(shown.world)) {
    ++nan_frames_;
    return;
  }
  for (int j : checked_bones_) {
    const int p = bone_start_[j];
    const float length = (shown.world[j].translation() - shown.world[p].translation()).norm();
    if (length < bone_min_[j] - kBoneTolerance || length > bone_max_[j] + kBoneTolerance) {
      ++bone_changes_;
      return;
    }
  }
}

void RunRecorder::record_timeline(const ShownFrame& shown) {
  TimelineFrame f;
  f.t = static_cast<float>(shown.time);
  f.module = shown.module;
  f.requested_speed = shown.requested_speed;
  const double dt = shown.time - previous_time_;
  if (frames_ > 0 && dt > 0)
    f.achieved_speed =
        static_cast<float>((shown.frame.ground_position - previous_ground_).norm() / dt);
  f.weights.assign(shown.weights.begin(), shown.weights.end());
  for (int foot = 0; foot < 2; ++foot) {
    if (contact_joint_[foot] >= 0)
      f.foot_height[foot] = shown.world[contact_joint_[foot]].translation().y();
    f.contact[foot] = shown.contacts[foot];
  }
  timeline_.push_back(std::move(f));
  previous_ground_ = shown.frame.ground_position;
  previous_time_ = shown.time;
}

// A contact still on when the run ends counts with the path it has made.
void RunRecorder::close_contacts(std::array<ContactPath, 2>& paths, std::vector<double>& slides) {
  for (ContactPath& c : paths)
    if (c.on) {
      slides.push_back(100 * c.path);
      c.on = false;
    }
}

RunMeasures RunRecorder::finish() {
  close_contacts(shown_paths_, shown_slides_);
  close_contacts(loose_paths_, loose_slides_);
  RunMeasures r;
  r.frames = frames_;
  r.contacts = static_cast<int>(shown_slides_.size());
  r.foot_slide_cm = mean_max(shown_slides_);
  r.foot_slide_cm_unconstrained = mean_max(loose_slides_);
  r.transitions = requested_transitions_;
  r.latency_s = median_max(latencies_);
  r.visible_latency_s = median_max(visible_latencies_);
  r.example_angular_velocity = example_angular_velocity_;
  r.example_flips = example_flips_;
  if (window_end_ >= 0) r.transition_angular_velocity = transition_angular_velocity_;
  if (example_angular_velocity_ > 0)
    r.spike_ratio = r.transition_angular_velocity / example_angular_velocity_;
  r.nan_frames = nan_frames_;
  r.bone_length_changes = bone_changes_;
  r.timeline = std::move(timeline_);
  r.transition_log = std::move(transition_log_);
  return r;
}

}  // namespace penmime::metrics
