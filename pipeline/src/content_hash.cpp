#include "penmime/pipeline/asset.h"

namespace penmime {

uint64_t content_hash(const void* data, size_t size, uint64_t from) {
  uint64_t h = from;
  const auto* bytes = static_cast<const unsigned char*>(data);
  for (size_t i = 0; i < size; ++i) h = (h ^ bytes[i]) * 0x100000001b3ull;
  return h;
}

}  // namespace penmime
