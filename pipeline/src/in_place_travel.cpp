#include "penmime/pipeline/in_place_travel.h"

#include "penmime/pipeline/root_motion.h"

namespace penmime {
namespace {

constexpr double kStillRoot = 0.05;   // m/s: a root this slow does not travel
constexpr double kSlidingFeet = 0.2;  // m/s: planted feet this fast carry the travel

int contact_point(const Leg& leg) {
  return leg.toe >= 0 ? leg.toe : leg.ankle;
}

bool down(const std::vector<FootContact>& contacts, Foot foot, int frame) {
  for (const FootContact& c : contacts)
    if (c.foot == foot && frame >= c.first_frame && frame <= c.last_frame) return true;
  return false;
}

// Per frame step f -> f + 1: the mean horizontal motion (x, z) of the feet
// planted in both frames, or nothing when none is.
std::vector<std::optional<Eigen::Vector2f>> planted_steps(const Clip& clip,
                                                          const std::vector<FootContact>& contacts,
                                                          const std::array<Leg, 2>& legs) {
  const std::vector<Eigen::Vector3f> world = world_positions(clip);
  const int joints = clip.joint_count();
  std::vector<std::optional<Eigen::Vector2f>> out(std::max(clip.frame_count - 1, 0));
  for (int f = 0; f + 1 < clip.frame_count; ++f) {
    Eigen::Vector2f sum = Eigen::Vector2f::Zero();
    int n = 0;
    for (int side = 0; side < 2; ++side) {
      const Foot foot = static_cast<Foot>(side);
      if (!down(contacts, foot, f) || !down(contacts, foot, f + 1)) continue;
      const int j = contact_point(legs[side]);
      const Eigen::Vector3f d = world[size_t(f + 1) * joints + j] - world[size_t(f) * joints + j];
      sum += Eigen::Vector2f(d.x(), d.z());
      ++n;
    }
    if (n) out[f] = sum / float(n);
  }
  return out;
}

}  // namespace

std::optional<RootMotionMode> parse_root_motion(std::string_view text) {
  if (text == "auto") return RootMotionMode::automatic;
  if (text == "keep") return RootMotionMode::keep;
  if (text == "from-feet") return RootMotionMode::from_feet;
  return std::nullopt;
}

bool InPlaceMeasure::in_place() const {
  return root_speed < kStillRoot && foot_speed > kSlidingFeet;
}

InPlaceMeasure measure_in_place(const Clip& clip, const std::vector<FootContact>& contacts,
                                const std::array<Leg, 2>& legs) {
  InPlaceMeasure m;
  if (clip.frame_count < 2 || !(clip.duration() > 0)) return m;
  const RootMotion root = decompose_clip_root(clip);
  m.root_speed =
      (root.frames.back().frame.ground_position - root.frames.front().frame.ground_position)
          .norm() /
      clip.duration();
  double path = 0;
  int steps = 0;
  for (const auto& step : planted_steps(clip, contacts, legs))
    if (step) {
      path += step->norm();
      ++steps;
    }
  m.foot_speed = steps ? path / (steps * clip.frame_time) : 0;
  return m;
}

double add_travel_from_feet(Clip& clip, const std::vector<FootContact>& contacts,
                            const std::array<Leg, 2>& legs) {
  const auto steps = planted_steps(clip, contacts, legs);
  const Eigen::Matrix3f to_root = clip.root_parent.linear().inverse();
  // Between contacts the root keeps the last planted step's pace; before the
  // clip's first contact that is its last one (a cycle: RobotExpressive's
  // Running touches down only in frames 7 and 18 of 24).
  Eigen::Vector2f travel = Eigen::Vector2f::Zero(), last = Eigen::Vector2f::Zero();
  for (const auto& step : steps)
    if (step) last = -*step;
  for (int f = 0; f < clip.frame_count; ++f) {
    if (f > 0) {
      if (steps[f - 1]) last = -*steps[f - 1];
      travel += last;
    }
    clip.translations[size_t(f) * clip.joint_count()] +=
        to_root * Eigen::Vector3f(travel.x(), 0, travel.y());
  }
  return clip.duration() > 0 ? travel.norm() / clip.duration() : 0;
}

}  // namespace penmime
