#include "penmime/pipeline/foot_contacts.h"

#include <algorithm>
#include <cmath>

#include "penmime/pipeline/root_motion.h"

namespace penmime {
namespace {

// Heights and speeds of one joint over the clip.
struct Track {
  std::vector<float> height, speed;
};

Track track(const std::vector<Eigen::Vector3f>& world, int joints, int joint, int frames,
            double dt) {
  Track t;
  const auto at = [&](int f) { return world[static_cast<size_t>(f) * joints + joint]; };
  for (int f = 0; f < frames; ++f) {
    const int a = std::max(f - 1, 0), b = std::min(f + 1, frames - 1);
    t.height.push_back(at(f).y());
    t.speed.push_back(b > a ? static_cast<float>((at(b) - at(a)).norm() / ((b - a) * dt)) : 0.0f);
  }
  return t;
}

float percentile(std::vector<float> v, double q) {
  const auto k = static_cast<size_t>(q * (v.size() - 1));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Down/up states of one joint: Schmitt trigger on height above `ground` and speed.
std::vector<bool> planted(const Track& t, float ground, float scale, const ContactThresholds& c) {
  std::vector<bool> down(t.height.size());
  bool state = false;
  for (size_t f = 0; f < down.size(); ++f) {
    const float h = t.height[f] - ground, v = t.speed[f];
    if (state)
      state = !(h > c.off_height * scale || v > c.off_speed * scale);
    else
      state = h < c.on_height * scale && v < c.on_speed * scale;
    down[f] = state;
  }
  return down;
}

// Sets every run of `value` shorter than `min_frames` to !value; runs that
// touch the clip ends are kept (they may continue outside the recording).
void drop_short_runs(std::vector<bool>& v, bool value, int min_frames) {
  for (size_t f = 0; f < v.size();) {
    size_t e = f;
    while (e < v.size() && v[e] == v[f]) ++e;
    const bool inner = f > 0 && e < v.size();
    if (v[f] == value && inner && static_cast<int>(e - f) < min_frames)
      std::fill(v.begin() + f, v.begin() + e, !value);
    f = e;
  }
}

float leg_length(const std::vector<Eigen::Vector3f>& world, const Leg& leg) {
  return (world[leg.hip] - world[leg.knee]).norm() + (world[leg.knee] - world[leg.ankle]).norm();
}

}  // namespace

std::vector<FootContact> detect_foot_contacts(const Clip& clip, const std::array<Leg, 2>& legs,
                                              const ContactThresholds& thresholds) {
  std::vector<FootContact> out;
  const int frames = clip.frame_count, joints = clip.joint_count();
  if (frames == 0) return out;
  const std::vector<Eigen::Vector3f> world = world_positions(clip);
  const float scale = 0.5f * (leg_length(world, legs[0]) + leg_length(world, legs[1]));

  std::array<Track, 2> heel, toe;
  std::vector<float> heel_heights, toe_heights;
  for (int s = 0; s < 2; ++s) {
    heel[s] = track(world, joints, legs[s].ankle, frames, clip.frame_time);
    heel_heights.insert(heel_heights.end(), heel[s].height.begin(), heel[s].height.end());
    if (legs[s].toe < 0) continue;
    toe[s] = track(world, joints, legs[s].toe, frames, clip.frame_time);
    toe_heights.insert(toe_heights.end(), toe[s].height.begin(), toe[s].height.end());
  }
  const float heel_ground = percentile(heel_heights, 0.05);
  const float toe_ground = toe_heights.empty() ? 0.0f : percentile(toe_heights, 0.05);
  const int min_frames = static_cast<int>(std::ceil(thresholds.min_duration / clip.frame_time));

  for (int s = 0; s < 2; ++s) {
    std::vector<bool> down = planted(heel[s], heel_ground, scale, thresholds);
    if (legs[s].toe >= 0) {
      const std::vector<bool> toe_down = planted(toe[s], toe_ground, scale, thresholds);
      for (int f = 0; f < frames; ++f) down[f] = down[f] || toe_down[f];
    }
    drop_short_runs(down, false, min_frames);  // a blip off the ground is noise
    drop_short_runs(down, true, min_frames);   // so is a graze of the swing foot
    for (int f = 0; f < frames;) {
      if (!down[f]) {
        ++f;
        continue;
      }
      int e = f;
      while (e + 1 < frames && down[e + 1]) ++e;
      out.push_back({static_cast<Foot>(s), f, e});
      f = e + 1;
    }
  }
  std::sort(out.begin(), out.end(), [](const FootContact& a, const FootContact& b) {
    return a.first_frame != b.first_frame ? a.first_frame < b.first_frame : a.foot < b.foot;
  });
  return out;
}

double contact_fraction(const std::vector<FootContact>& contacts, Foot foot, int frame_count) {
  int frames = 0;
  for (const FootContact& c : contacts)
    if (c.foot == foot) frames += c.last_frame - c.first_frame + 1;
  return frame_count > 0 ? static_cast<double>(frames) / frame_count : 0.0;
}

}  // namespace penmime
