// Fuzz target: the runtime package loader (DESIGN §5) under structural
// mutations. A custom mutator edits a valid package the way a hostile writer
// would: a section's numbers set to the values that break arithmetic (0, -1,
// 1e-300 as f64, NaN, huge counts), section table entries moved, shrunk or
// repeated; then it recomputes the file size and the checksum, so what is
// tested is the loader's bounds, not the checksum. A package the loader
// accepts must drive a figure without a fault or a non-finite transform.

#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include "fuzz_figure.h"
#include "penmime/package.h"

namespace {

constexpr size_t kTableEntry = 24;

uint32_t load_u32(const uint8_t* p) {
  uint32_t v;
  std::memcpy(&v, p, 4);
  return v;
}

void store_u64(uint8_t* p, uint64_t v) {
  std::memcpy(p, &v, 8);
}

// Size and checksum that match the bytes, as a writer would leave them.
void seal(uint8_t* data, size_t size) {
  if (size < penmime::kPackageHeaderSize) return;
  store_u64(data + 16, size);
  store_u64(data + penmime::kPackageChecksumOffset, penmime::package_checksum(data, size));
}

template <typename T>
void put(uint8_t* data, size_t size, size_t offset, T value) {
  if (offset + sizeof value <= size) std::memcpy(data + offset, &value, sizeof value);
}

// One typed edit at a random 4-byte-aligned place past the header.
void edit_value(uint8_t* data, size_t size, std::mt19937& random) {
  if (size <= penmime::kPackageHeaderSize + 8) return;
  const size_t offset =
      (penmime::kPackageHeaderSize + random() % (size - penmime::kPackageHeaderSize - 8)) &
      ~size_t{3};
  static const float kFloats[] = {0.0f,
                                  -0.0f,
                                  -1.0f,
                                  1e-38f,
                                  1e-45f,
                                  1e30f,
                                  3.4e38f,
                                  std::numeric_limits<float>::quiet_NaN(),
                                  std::numeric_limits<float>::infinity()};
  static const uint32_t kCounts[] = {0, 1, 2, 127, 128, 129, 0x7fffffff, 0x80000000, 0xffffffff};
  static const double kDoubles[] = {0.0, 1e-300, -1.0, 1e300,
                                    std::numeric_limits<double>::quiet_NaN()};
  switch (random() % 4) {
    case 0:
      put(data, size, offset, kFloats[random() % std::size(kFloats)]);
      break;
    case 1:
      put(data, size, offset, kCounts[random() % std::size(kCounts)]);
      break;
    case 2:
      put(data, size, offset, kDoubles[random() % std::size(kDoubles)]);
      break;
    default:  // a nearby integer: an index or a count off by a little
      put(data, size, offset, load_u32(data + offset) + uint32_t(int(random() % 5) - 2));
  }
}

// One edit of the section table: an entry's offset or size moved, or an
// entry copied over another (a section twice, another missing).
void edit_table(uint8_t* data, size_t size, std::mt19937& random) {
  if (size < penmime::kPackageHeaderSize) return;
  const uint32_t sections = load_u32(data + 12);
  if (sections == 0 || penmime::kPackageHeaderSize + sections * kTableEntry > size) return;
  uint8_t* entry = data + penmime::kPackageHeaderSize + (random() % sections) * kTableEntry;
  uint64_t field;
  switch (random() % 3) {
    case 0:  // the offset
      std::memcpy(&field, entry + 8, 8);
      store_u64(entry + 8, field + int64_t(random() % 17) - 8);
      break;
    case 1:  // the size
      std::memcpy(&field, entry + 16, 8);
      store_u64(entry + 16, random() % 2 ? field / 2 : field + int64_t(random() % 9) - 4);
      break;
    default: {
      const uint8_t* other =
          data + penmime::kPackageHeaderSize + (random() % sections) * kTableEntry;
      std::memmove(entry, other, kTableEntry);
    }
  }
}

}  // namespace

extern "C" size_t LLVMFuzzerMutate(uint8_t* data, size_t size, size_t max_size);

extern "C" size_t LLVMFuzzerCustomMutator(uint8_t* data, size_t size, size_t max_size,
                                          unsigned int seed) {
  std::mt19937 random(seed);
  const int edits = 1 + int(random() % 4);
  for (int k = 0; k < edits; ++k) {
    switch (random() % 8) {
      case 0:
        size = LLVMFuzzerMutate(data, size, max_size);  // bytes, as the plain target does
        break;
      case 1:
        edit_table(data, size, random);
        break;
      default:
        edit_value(data, size, random);
    }
  }
  seal(data, size);
  return size;
}

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const penmime::PackageLoadResult result = penmime::load_package(data, size);
  if (!result) {
    penmime::fuzz::check_one_line(result.error);
    return 0;
  }
  penmime::fuzz::drive_figure(*result.set);
  return 0;
}
