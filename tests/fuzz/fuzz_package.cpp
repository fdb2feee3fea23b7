// Fuzz target: the runtime package loader (DESIGN §5), a trust boundary. Each
// input is loaded as it is, then again with the header's size and checksum
// made to match, so that mutations reach the sections behind the checksum.
// A package the loader accepts must also drive a figure without a fault and
// without a non-finite joint transform.

#include <cstdint>
#include <cstring>
#include <vector>

#include "fuzz_figure.h"
#include "penmime/package.h"

namespace {

void store_u64(uint8_t* p, uint64_t v) {
  for (int b = 0; b < 8; ++b) p[b] = uint8_t(v >> (8 * b));
}

void load(const uint8_t* data, size_t size) {
  const penmime::PackageLoadResult result = penmime::load_package(data, size);
  if (!result) {
    penmime::fuzz::check_one_line(result.error);
    return;
  }
  penmime::fuzz::drive_figure(*result.set);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  load(data, size);
  if (size < penmime::kPackageHeaderSize) return 0;
  std::vector<uint8_t> fixed(data, data + size);
  store_u64(fixed.data() + 16, size);
  store_u64(fixed.data() + penmime::kPackageChecksumOffset,
            penmime::package_checksum(fixed.data(), fixed.size()));
  if (std::memcmp(fixed.data(), data, size) != 0) load(fixed.data(), fixed.size());
  return 0;
}
