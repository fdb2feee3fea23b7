#include "penmime/name_rules.h"

#include <cstdint>

namespace penmime {

std::string name_problem(std::string_view text) {
  if (text.empty()) return "is empty";
  for (size_t k = 0; k < text.size();) {
    const auto c = static_cast<unsigned char>(text[k]);
    if (c < 0x20 || c == 0x7f) return "has a control character";
    // UTF-8: a lead byte and 0 to 3 continuation bytes, shortest form, no surrogates.
    const int length = c < 0x80                ? 1
                       : c >= 0xc2 && c < 0xe0 ? 2
                       : c >= 0xe0 && c < 0xf0 ? 3
                       : c >= 0xf0 && c < 0xf5 ? 4
                                               : 0;
    if (length == 0 || k + length > text.size()) return "is not valid UTF-8";
    uint32_t code = length == 1 ? c : c & (0x7f >> length);
    for (int i = 1; i < length; ++i) {
      const auto next = static_cast<unsigned char>(text[k + i]);
      if ((next & 0xc0) != 0x80) return "is not valid UTF-8";
      code = code << 6 | (next & 0x3f);
    }
    constexpr uint32_t kShortest[] = {0, 0, 0x80, 0x800, 0x10000};
    if (code < kShortest[length] || code > 0x10ffff || (code >= 0xd800 && code < 0xe000))
      return "is not valid UTF-8";
    // C1 controls (U+0080-U+009F): U+009B starts a terminal escape sequence.
    if (code >= 0x80 && code < 0xa0) return "has a control character";
    k += length;
  }
  return "";
}

}  // namespace penmime
