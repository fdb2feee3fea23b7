// Fuzz target: the BVH reader (DESIGN §3), from text in memory.

#include <cstdint>
#include <string_view>

#include "fuzz_checks.h"
#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/import_error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const penmime::Asset asset = penmime::parse_bvh(text, "fuzz.bvh");
    penmime::fuzz::check(asset.clips.size() == 1, "a BVH file gives one clip");
    penmime::fuzz::check_clip(asset.clips[0]);
  } catch (const penmime::ImportError& e) {
    penmime::fuzz::check_one_line(e.what());
  }
  return 0;
}
