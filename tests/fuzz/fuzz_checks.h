#pragma once
// What every fuzz target asserts beyond "no sanitizer report": a refusal is
// one line (DESIGN §8), and what a reader accepts is internally consistent.
// A failed check aborts, which libFuzzer reports as a crash with the input.

#include <cstdio>
#include <cstdlib>
#include <string_view>

#include "penmime/clip.h"

namespace penmime::fuzz {

inline void check(bool ok, const char* what) {
  if (ok) return;
  std::fprintf(stderr, "fuzz check failed: %s\n", what);
  std::abort();
}

inline void check_one_line(std::string_view message) {
  check(!message.empty(), "an error without a message");
  check(message.find('\n') == std::string_view::npos, "an error message of several lines");
}

// Arrays sized for the frames and joints, every value finite.
inline void check_clip(const Clip& clip) {
  const size_t n = size_t(clip.frame_count) * size_t(clip.joint_count());
  check(clip.frame_count > 0 && clip.joint_count() > 0, "a clip without frames or joints");
  check(clip.rotations.size() == n && clip.translations.size() == n, "clip arrays of a wrong size");
  check(clip.scales.empty() || clip.scales.size() == n, "clip scales of a wrong size");
  check(clip.skeleton.parents.size() == size_t(clip.joint_count()), "parents of a wrong size");
  check(clip.skeleton.parents[0] == -1, "joint 0 is not the root");
  for (int j = 1; j < clip.joint_count(); ++j)
    check(clip.skeleton.parents[j] >= 0 && clip.skeleton.parents[j] < j,
          "a parent after its child");
  check(std::isfinite(clip.frame_time) && clip.frame_time > 0, "a frame time that is not positive");
  for (size_t i = 0; i < n; ++i) {
    check(clip.rotations[i].coeffs().allFinite(), "a rotation that is not finite");
    check(clip.translations[i].allFinite(), "a translation that is not finite");
  }
}

}  // namespace penmime::fuzz
