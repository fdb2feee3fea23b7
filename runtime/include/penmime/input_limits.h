#pragma once
// The limits every reader enforces on untrusted input (README "Limits",
// SECURITY.md): beyond them a file is refused with a message, never read
// into unbounded memory, time or stack. Far above any real skeleton, take
// or setting, so that only broken or hostile input meets them.

#include <cmath>
#include <cstddef>
#include <string>
#include <string_view>

#include "penmime/motion_set.h"

namespace penmime {

inline constexpr int kMaxJoints = 10000;         // joints of a skeleton (End Sites included)
inline constexpr int kMaxHierarchyDepth = 1000;  // joints from the root to the deepest leaf
inline constexpr int kMaxFrames = 10'000'000;    // frames of a clip (46 h at 60 fps)
inline constexpr double kMaxClipSamples = 5e7;   // frames x joints of a clip (1.4 GB of poses)
inline constexpr size_t kMaxInputBytes = size_t{1} << 30;  // any file read whole (1 GiB)
// Vertices of a glTF's meshes, every node that uses a mesh counted (a mesh
// used by 10,000 nodes is read 10,000 times): about 1.3 GB of geometry.
inline constexpr size_t kMaxMeshVertices = 10'000'000;
// Seconds per frame: 10 kHz to one frame in 10 s. Within them, every time
// derived from frames (keyframes, contacts, durations) is finite and distinct
// in float, and so is every frame index derived from a time.
inline constexpr double kMinFrameTime = 1e-4;
inline constexpr double kMaxFrameTime = 10;
inline constexpr const char* kFrameTimeRange = "0.0001 to 10 s (10,000 to 0.1 frames per second)";
inline bool frame_time_in_range(double t) {
  return t >= kMinFrameTime && t <= kMaxFrameTime;
}
inline constexpr double kMinMetresPerUnit = 1e-6;  // --units and a recipe's "units"
inline constexpr double kMaxMetresPerUnit = 1e3;
// Magnitudes a package may hold (the loader's bounds): metres for positions,
// offsets and translations; factors for joint scales.
inline constexpr double kMaxDistance = 1e4;
inline constexpr double kMaxScale = 100;
// |value| of an example parameter: m/s, degrees (per second), metres.
inline constexpr double kMaxParameterMagnitude = 1e4;
inline constexpr double kMaxRunSeconds = 3600;  // `penmime run --max-duration` default

// Why `value` is no acceptable metres-per-unit scale, or "".
inline std::string metres_per_unit_problem(double value) {
  if (std::isfinite(value) && value >= kMinMetresPerUnit && value <= kMaxMetresPerUnit) return "";
  return "metres per unit must be a number from 1e-06 to 1000";
}

// Why `value` is no acceptable value of an example parameter, or "".
inline std::string parameter_value_problem(double value) {
  if (std::isfinite(value) && std::abs(value) <= kMaxParameterMagnitude) return "";
  return "a parameter value must be a number from -10000 to 10000";
}

// Why `value` is no acceptable value of the InterfaceConfig field `key`
// (its range in kInterfaceConfigFields), or "".
inline std::string config_value_problem(std::string_view key, double value) {
  for (const InterfaceConfigField& f : kInterfaceConfigFields)
    if (f.name == key && !f.allows(value)) return config_range_problem(f, value);
  return "";
}

}  // namespace penmime
