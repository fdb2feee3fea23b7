#pragma once
// The runtime package (`*.pmpkg`, DESIGN §5; byte layout in
// runtime/PACKAGE_FORMAT.md): one little-endian file holding a MotionSet.
// Loading validates every offset, count and size against the bytes present
// and the semantic sanity of what it reads; a bad package yields a one-line
// reason, never a crash or a huge allocation.

#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>

#include "penmime/motion_set.h"

namespace penmime {

inline constexpr char kPackageMagic[8] = {'P', 'M', 'P', 'K', 'G', '\0', '\0', '\0'};
inline constexpr uint32_t kPackageFormatVersion = 1;
inline constexpr size_t kPackageHeaderSize = 32;
inline constexpr size_t kPackageChecksumOffset = 24;  // the u64 the checksum skips
inline constexpr size_t kPackageSectionEntrySize = 24;

enum class PackageSection : uint32_t {
  provenance = 1,
  skeleton = 2,
  rig = 3,  // pelvis, facing, legs
  modules = 4,
  bases = 5,
  config = 6,
  blend_tracks = 7,  // optional: without it the reader computes them (prepare_blending)
};

struct PackageLoadResult {
  std::optional<MotionSet> set;
  std::string error;  // one line, empty on success

  explicit operator bool() const { return set.has_value(); }
};

PackageLoadResult load_package(const uint8_t* data, size_t size);
PackageLoadResult load_package_file(const std::string& path);

// The header's checksum of a package (PACKAGE_FORMAT.md): a four-lane FNV-1a
// 64 over its words, the checksum field read as 0. `size` must be at least
// kPackageHeaderSize.
uint64_t package_checksum(const uint8_t* data, size_t size);

}  // namespace penmime
