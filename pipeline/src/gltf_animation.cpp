// The clips of a glTF: each animation's joint channels, resampled at the
// key rate of its densest sampler.

#include <algorithm>
#include <cmath>
#include <cstring>
#include <limits>
#include <numeric>
#include <optional>
#include <string>
#include <unordered_set>
#include <vector>

#include "gltf_reader_parts.h"
#include "penmime/input_limits.h"

namespace penmime::gltf {

namespace {

// Animations split per joint (COLLADA2GLTF) count as one when their durations
// differ by less than this, in seconds.
constexpr double kSameDurationTolerance = 1e-3;
// Used when no sampler has two distinct key times: the clip has one frame.
constexpr double kFallbackRate = 30.0;

}  // namespace

namespace {

enum class Path { translation, rotation, scale };
enum class Interpolation { linear, step, cubic };

// One channel that moves a skeleton joint, with its sampler's data.
struct Track {
  int joint = 0;
  Path path = Path::translation;
  Interpolation interpolation = Interpolation::linear;
  std::vector<float> times;
  std::vector<float> values;  // per key `width` floats; CUBICSPLINE: in-tangent, value, out-tangent
  int width = 3;              // 3 for translation/scale, 4 for rotation (x y z w)
};

std::string animation_label(const tinygltf::Model& model, int animation) {
  const std::string& name = model.animations[animation].name;
  return "animation " + std::to_string(animation) + (name.empty() ? "" : " '" + name + "'");
}

std::optional<Path> channel_path(const std::string& path) {
  if (path == "translation") return Path::translation;
  if (path == "rotation") return Path::rotation;
  if (path == "scale") return Path::scale;
  return std::nullopt;  // "weights" (morph targets) and extension paths are not joint motion
}

Interpolation parse_interpolation(const std::string& text, const std::string& where) {
  if (text.empty() || text == "LINEAR") return Interpolation::linear;
  if (text == "STEP") return Interpolation::step;
  if (text == "CUBICSPLINE") return Interpolation::cubic;
  fail(where + ": unknown interpolation '" + text + "'");
}

void check_key_times(const std::vector<float>& times, const std::string& where) {
  if (times.empty()) fail(where + " has no keys");
  for (size_t k = 1; k < times.size(); ++k)
    if (times[k] < times[k - 1]) fail(where + ": key times decrease at key " + std::to_string(k));
}

// The `width` floats at element `element` of the track's values (w = 0 for VEC3).
Eigen::Vector4f element(const Track& track, size_t element) {
  Eigen::Vector4f v = Eigen::Vector4f::Zero();
  for (int c = 0; c < track.width; ++c) v[c] = track.values[element * track.width + c];
  return v;
}

Eigen::Vector4f value_at_key(const Track& track, size_t key) {
  return element(track, track.interpolation == Interpolation::cubic ? 3 * key + 1 : key);
}

// Slerp and normalisation need non-zero key quaternions (tangents may be zero).
void check_rotation_keys(const Track& track, const std::string& where) {
  for (size_t k = 0; k < track.times.size(); ++k)
    if (value_at_key(track, k).squaredNorm() < 1e-12f)
      fail(where + ": rotation key " + std::to_string(k) + " is a zero quaternion");
}

void read_sampler(const tinygltf::Model& model, const tinygltf::AnimationSampler& sampler,
                  const std::string& where, Track& track) {
  track.interpolation = parse_interpolation(sampler.interpolation, where);
  track.times = read_floats(model, sampler.input, kKeyTimes, where + " input");
  check_key_times(track.times, where);
  track.width = track.path == Path::rotation ? 4 : 3;
  const AccessorRule& rule = track.path == Path::rotation ? kRotationValues : kVec3Values;
  track.values = read_floats(model, sampler.output, rule, where + " output");
  const size_t per_key = track.interpolation == Interpolation::cubic ? 3 : 1;
  const size_t outputs = track.values.size() / track.width;
  if (outputs != track.times.size() * per_key)
    fail(where + ": " + std::to_string(track.times.size()) + " key times but " +
         std::to_string(outputs) + " output values (expected " +
         std::to_string(track.times.size() * per_key) + ")");
  if (track.path == Path::rotation) check_rotation_keys(track, where);
}

std::vector<Track> read_tracks(const tinygltf::Model& model, int animation,
                               const SkeletonLayout& layout) {
  const tinygltf::Animation& anim = model.animations[animation];
  std::vector<Track> tracks;
  for (size_t c = 0; c < anim.channels.size(); ++c) {
    const tinygltf::AnimationChannel& channel = anim.channels[c];
    const std::string where = animation_label(model, animation) + " channel " + std::to_string(c);
    if (channel.sampler < 0 || size_t(channel.sampler) >= anim.samplers.size())
      fail(where + " uses sampler " + std::to_string(channel.sampler) + ", but the animation has " +
           std::to_string(anim.samplers.size()));
    if (channel.target_node >= 0 && size_t(channel.target_node) >= model.nodes.size())
      fail(where + " targets node " + std::to_string(channel.target_node) + ", but the file has " +
           std::to_string(model.nodes.size()) + " nodes");
    const std::optional<Path> path = channel_path(channel.target_path);
    if (channel.target_node < 0 || !path || layout.joint_of_node[channel.target_node] < 0) continue;
    Track track;
    track.joint = layout.joint_of_node[channel.target_node];
    track.path = *path;
    read_sampler(model, anim.samplers[channel.sampler],
                 animation_label(model, animation) + " sampler " + std::to_string(channel.sampler),
                 track);
    tracks.push_back(std::move(track));
  }
  return tracks;
}

struct Span {
  double start = 0.0;
  double duration = 0.0;
};

// From the earliest to the latest key of all tracks.
Span key_span(const std::vector<Track>& tracks) {
  if (tracks.empty()) return {};
  double start = tracks.front().times.front(), end = tracks.front().times.back();
  for (const Track& t : tracks) {
    start = std::min(start, double(t.times.front()));
    end = std::max(end, double(t.times.back()));
  }
  return {start, end - start};
}

// Keys per second of the densest track, or nullopt when none spans time.
std::optional<double> key_rate(const std::vector<Track>& tracks) {
  std::optional<double> rate;
  for (const Track& t : tracks) {
    const double span = double(t.times.back()) - t.times.front();
    if (t.times.size() < 2 || span <= 0) continue;
    rate = std::max(rate.value_or(0.0), (t.times.size() - 1) / span);
  }
  return rate;
}

struct Timing {
  Span span;
  double rate = kFallbackRate;
  int frames = 1;
};

Timing clip_timing(const std::vector<Track>& tracks, const std::string& name, int joints) {
  Timing timing;
  timing.span = key_span(tracks);
  // Baked keys come at a whole number per second; float key times make the
  // measured rate 24.0000005 and alike.
  timing.rate = std::max(1.0, std::round(key_rate(tracks).value_or(kFallbackRate)));
  if (!frame_time_in_range(1 / timing.rate))
    fail(name + " has keys at " + std::to_string(timing.rate) +
         " per second: frame times must be " + kFrameTimeRange);
  const double frames = std::round(timing.span.duration * timing.rate) + 1;
  if (frames * joints > kMaxClipSamples) {
    std::ostringstream reason;
    reason << name << " would need " << frames << " frames at " << timing.rate
           << " fps; it is too long to import";
    fail(reason.str());
  }
  timing.frames = static_cast<int>(frames);
  return timing;
}

Eigen::Quaternionf as_quaternion(const Eigen::Vector4f& xyzw) {
  return Eigen::Quaternionf(xyzw.w(), xyzw.x(), xyzw.y(), xyzw.z());
}

// Cubic Hermite spline of the glTF specification (Appendix C): between keys k
// and k+1, p(u) = h00 v_k + h10 dt b_k + h01 v_k+1 + h11 dt a_k+1, where b is
// the out-tangent and a the in-tangent.
Eigen::Vector4f hermite(const Track& track, size_t k, float u, float dt) {
  const float u2 = u * u, u3 = u2 * u;
  const Eigen::Vector4f v0 = element(track, 3 * k + 1), b0 = element(track, 3 * k + 2);
  const Eigen::Vector4f a1 = element(track, 3 * (k + 1)), v1 = element(track, 3 * (k + 1) + 1);
  return (2 * u3 - 3 * u2 + 1) * v0 + (u3 - 2 * u2 + u) * dt * b0 + (-2 * u3 + 3 * u2) * v1 +
         (u3 - u2) * dt * a1;
}

Eigen::Vector4f interpolate(const Track& track, size_t k, float u, float dt) {
  switch (track.interpolation) {
    case Interpolation::step:
      return value_at_key(track, k);
    case Interpolation::cubic:
      return hermite(track, k, u, dt);
    case Interpolation::linear:
      break;
  }
  const Eigen::Vector4f v0 = value_at_key(track, k), v1 = value_at_key(track, k + 1);
  if (track.path != Path::rotation) return (1 - u) * v0 + u * v1;
  return as_quaternion(v0).normalized().slerp(u, as_quaternion(v1).normalized()).coeffs();
}

// The track's value at time t, clamped to its first and last keys.
Eigen::Vector4f sample_track(const Track& track, double t) {
  const std::vector<float>& times = track.times;
  if (t <= times.front()) return value_at_key(track, 0);
  if (t >= times.back()) return value_at_key(track, times.size() - 1);
  const size_t k = std::upper_bound(times.begin(), times.end(), t) - times.begin() - 1;
  const float dt = times[k + 1] - times[k];  // > 0: times[k] <= t < times[k + 1]
  return interpolate(track, k, static_cast<float>((t - times[k]) / dt), dt);
}

void apply_sample(const Track& track, const Eigen::Vector4f& value, Trs& trs) {
  switch (track.path) {
    case Path::translation:
      trs.translation = value.head<3>();
      break;
    case Path::scale:
      trs.scale = value.head<3>();
      break;
    case Path::rotation:
      // A cubic segment may pass through zero; any key (none is zero) is then a fair guess.
      trs.rotation = value.squaredNorm() > 1e-12f
                         ? as_quaternion(value).normalized()
                         : as_quaternion(value_at_key(track, 0)).normalized();
      break;
  }
}

bool all_unit(const std::vector<Eigen::Vector3f>& scales) {
  return std::all_of(scales.begin(), scales.end(), [](const Eigen::Vector3f& s) {
    return (s.array() - 1.0f).abs().maxCoeff() < kUnitScaleTolerance;
  });
}

// Resamples the tracks (read in local node space) into a clip of the skeleton.
Clip make_clip(const std::string& name, const SkeletonLayout& layout,
               const std::vector<Track>& tracks) {
  Clip clip;
  clip.name = name;
  clip.skeleton = layout.skeleton;
  clip.root_parent = layout.root_parent;
  const int joints = clip.joint_count();
  const Timing timing = clip_timing(tracks, "clip '" + name + "'", joints);
  clip.frame_time = 1.0 / timing.rate;
  clip.allocate(timing.frames, true);
  for (int f = 0; f < timing.frames; ++f) {
    std::vector<Trs> pose = layout.rest;  // unanimated properties keep their rest value
    const double t = timing.span.start + f * clip.frame_time;
    for (const Track& track : tracks)
      apply_sample(track, sample_track(track, t), pose[track.joint]);
    for (int j = 0; j < joints; ++j) {
      const Trs folded = layout.folds[j].apply(pose[j]);
      const size_t i = size_t(f) * joints + j;
      clip.translations[i] = folded.translation;
      clip.rotations[i] = folded.rotation;
      clip.scales[i] = folded.scale;
    }
  }
  if (all_unit(clip.scales)) clip.scales.clear();
  return clip;
}

std::string clip_name(const tinygltf::Model& model, int animation) {
  const std::string& name = model.animations[animation].name;
  return name.empty() ? "animation" + std::to_string(animation) : name;
}

// COLLADA2GLTF writes one unnamed animation per joint (CesiumMan: 19 of them,
// all 2 s long); together they are one motion.
bool split_per_joint(const tinygltf::Model& model, const std::vector<std::vector<Track>>& tracks,
                     int joints) {
  if (tracks.size() < 2) return false;
  for (const tinygltf::Animation& animation : model.animations)
    if (!animation.name.empty()) return false;
  const double duration = key_span(tracks.front()).duration;
  std::vector<int> owner(joints, -1);
  for (size_t a = 0; a < tracks.size(); ++a) {
    if (std::abs(key_span(tracks[a]).duration - duration) > kSameDurationTolerance) return false;
    for (const Track& track : tracks[a]) {
      if (owner[track.joint] >= 0 && owner[track.joint] != int(a)) return false;
      owner[track.joint] = int(a);
    }
  }
  return true;
}
}  // namespace

std::vector<Clip> read_clips(const tinygltf::Model& model, const SkeletonLayout& layout) {
  if (model.animations.empty()) return {make_clip("rest", layout, {})};
  std::vector<std::vector<Track>> tracks;
  for (size_t a = 0; a < model.animations.size(); ++a)
    tracks.push_back(read_tracks(model, int(a), layout));
  if (split_per_joint(model, tracks, layout.skeleton.joint_count())) {
    std::vector<Track> merged;
    for (std::vector<Track>& t : tracks) std::move(t.begin(), t.end(), std::back_inserter(merged));
    return {make_clip("animation", layout, merged)};
  }
  // The pose limit holds for the file as for each clip: many clips each
  // under it would still exhaust memory. Counted before any is made.
  const int joints = layout.skeleton.joint_count();
  double poses = 0;
  for (size_t a = 0; a < tracks.size(); ++a) {
    poses +=
        double(clip_timing(tracks[a], "clip '" + clip_name(model, int(a)) + "'", joints).frames) *
        joints;
    if (poses > kMaxClipSamples)
      fail("its clips would need more than " + std::to_string(int64_t(kMaxClipSamples)) +
           " joint poses in all; it is too long to import");
  }
  std::vector<Clip> clips;
  for (size_t a = 0; a < tracks.size(); ++a)
    clips.push_back(make_clip(clip_name(model, int(a)), layout, tracks[a]));
  return clips;
}

}  // namespace penmime::gltf
