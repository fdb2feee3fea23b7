#include "penmime/pipeline/example_parameters.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "penmime/pipeline/joint_naming.h"
#include "penmime/pipeline/joint_roles.h"
#include "penmime/pipeline/leg_joints.h"
#include "penmime/pipeline/root_motion.h"

namespace penmime {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

double wrap(double radians) {
  return std::remainder(radians, 2.0 * std::numbers::pi);
}

// Everything the parameters are measured from, for frames [first, last].
struct Measure {
  const Clip& clip;
  int first, last;
  RootMotion root = decompose_clip_root(clip);
  std::vector<Eigen::Vector3f> world = world_positions(clip);
  int neck = -1;            // set for posture only, like the legs:
  std::array<Leg, 2> legs;  // turns and jumps need neither

  Eigen::Vector3f at(int frame, int joint) const {
    return world[static_cast<size_t>(frame) * clip.joint_count() + joint];
  }
  double duration() const { return std::max(last - first, 1) * clip.frame_time; }
  Eigen::Vector2f displacement() const {
    return root.frames[last].frame.ground_position - root.frames[first].frame.ground_position;
  }
  // Yaw change summed frame by frame, so turns beyond 180° keep their size.
  double yaw_change() const {
    double sum = 0;
    for (int f = first; f < last; ++f)
      sum += wrap(root.frames[f + 1].frame.yaw - root.frames[f].frame.yaw);
    return sum;
  }
};

int spine_top(const Skeleton& s) {
  for (const char* part : {"neck", "head", "chest", "spine"})
    if (const auto j = joints_named_like(s, {part}); !j.empty()) return j.front();
  throw std::runtime_error("cannot measure the lean: no neck, head, chest or spine joint");
}

// (tilt, bend) of the pelvis-to-neck line in degrees, in the character frame
// (facing +Z, the figure's left +X).
Eigen::Vector2d lean(const Measure& m, int f) {
  const Eigen::Vector3f v = m.at(f, m.neck) - m.at(f, m.root.pelvis);
  const Eigen::Vector3f c =
      Eigen::AngleAxisf(-m.root.frames[f].frame.yaw, Eigen::Vector3f::UnitY()) * v;
  return {std::atan2(-c.x(), c.y()) * kDegrees, std::atan2(c.z(), c.y()) * kDegrees};
}

// Hips below their height with straight legs standing on the planted ankles.
double hip_drop(const Measure& m, int f, float ankle_ground) {
  double drop = 0;
  for (const Leg& leg : m.legs) {
    const float length = (m.at(f, leg.hip) - m.at(f, leg.knee)).norm() +
                         (m.at(f, leg.knee) - m.at(f, leg.ankle)).norm();
    drop += 0.5 * (ankle_ground + length - m.at(f, leg.hip).y());
  }
  return drop;
}

float lowest_ankle(const Measure& m) {
  float low = INFINITY;
  for (int f = 0; f < m.clip.frame_count; ++f)
    for (const Leg& leg : m.legs) low = std::min(low, m.at(f, leg.ankle).y());
  return low;
}

// Lean (tilt, bend) and duck: extremes for standing, means for locomotion.
Eigen::Vector3d posture(Measure& m, bool standing) {
  m.neck = spine_top(m.clip.skeleton);
  m.legs = find_legs(m.clip.skeleton);
  const float ground = lowest_ankle(m);
  const Eigen::Vector2d lean0 = lean(m, m.first);
  const double duck0 = hip_drop(m, m.first, ground);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero(), extreme = Eigen::Vector3d::Zero();
  for (int f = m.first; f <= m.last; ++f) {
    const Eigen::Vector3d p(lean(m, f).x(), lean(m, f).y(), hip_drop(m, f, ground));
    sum += p;
    const Eigen::Vector3d d(p.x() - lean0.x(), p.y() - lean0.y(), p.z() - duck0);
    for (int k = 0; k < 2; ++k)
      if (std::abs(d[k]) > std::abs(extreme[k])) extreme[k] = d[k];
    extreme.z() = std::max(extreme.z(), d.z());
  }
  Eigen::Vector3d out = standing ? extreme : Eigen::Vector3d(sum / (m.last - m.first + 1));
  out.z() = std::max(out.z(), 0.0);
  return out;
}

// The rise of the hips: the pelvis by its role, which an IK rig's body root
// (holding the feet as well) stays below on the ground.
double jump_height(const Measure& m) {
  const std::span<const Eigen::Vector3f> first(&m.world[size_t(m.first) * m.clip.joint_count()],
                                               m.clip.joint_count());
  const int role = find_roles(m.clip.skeleton, first).pelvis;
  const int hips = role >= 0 ? role : m.root.pelvis;
  const float start = m.at(m.first, hips).y();
  float top = start;
  for (int f = m.first; f <= m.last; ++f) top = std::max(top, m.at(f, hips).y());
  return top - start;
}

double step_angle(const Measure& m) {
  const Eigen::Vector2f d = m.displacement();
  if (d.norm() < 1e-3f) return 0.0;
  const double travel = std::atan2(d.x(), d.y());  // yaw of (x, 0, z)
  double a = wrap(travel - m.root.frames[m.first].frame.yaw) * kDegrees;
  return a <= -180.0 ? a + 360.0 : a;
}

double angle(const Measure& m, ModuleKind module) {
  switch (module) {
    case ModuleKind::step_back: {
      // Backward steps straddle ±180°: measured in [0, 360) they blend without a seam.
      const double a = step_angle(m);
      return a < 0 ? a + 360.0 : a;
    }
    case ModuleKind::locomotion:
      return m.yaw_change() * kDegrees / m.duration();
    case ModuleKind::turn_left:
    case ModuleKind::turn_right:
      return m.yaw_change() * kDegrees;
    default:
      return step_angle(m);
  }
}

}  // namespace

std::vector<std::pair<Parameter, double>> compute_parameters(const Clip& clip, ModuleKind module,
                                                             int first_frame, int last_frame) {
  if (first_frame < 0 || last_frame >= clip.frame_count || first_frame > last_frame)
    throw std::runtime_error("frames " + std::to_string(first_frame) + ".." +
                             std::to_string(last_frame) + " are outside clip '" + clip.name +
                             "' of " + std::to_string(clip.frame_count) + " frames");
  Measure m{clip, first_frame, last_frame, decompose_clip_root(clip), world_positions(clip),
            -1,   {}};
  const std::vector<Parameter>& wanted = module_parameters(module);
  const bool lean_wanted = std::find(wanted.begin(), wanted.end(), Parameter::tilt) != wanted.end();
  const Eigen::Vector3d pose =
      lean_wanted ? posture(m, module == ModuleKind::standing) : Eigen::Vector3d::Zero();
  std::vector<std::pair<Parameter, double>> out;
  for (Parameter p : wanted) {
    switch (p) {
      case Parameter::speed:
        out.emplace_back(p, m.displacement().norm() / m.duration());
        break;
      case Parameter::angle:
        out.emplace_back(p, angle(m, module));
        break;
      case Parameter::tilt:
        out.emplace_back(p, pose.x());
        break;
      case Parameter::bend_stretch:
        out.emplace_back(p, pose.y());
        break;
      case Parameter::duck:
        out.emplace_back(p, pose.z());
        break;
      case Parameter::height:
        out.emplace_back(p, jump_height(m));
        break;
    }
  }
  return out;
}

}  // namespace penmime
