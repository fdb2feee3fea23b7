#include "penmime/pipeline/error_line.h"

#include <cstdio>

namespace penmime {
namespace {

// Length of the valid UTF-8 character at s[k] (a lead byte >= 0x80), or 0.
size_t utf8_length(const std::string& s, size_t k) {
  const auto at = [&](size_t i) { return i < s.size() ? static_cast<unsigned char>(s[i]) : 0; };
  const unsigned char c = at(k), next = at(k + 1);
  size_t n = 0;
  unsigned char low = 0x80, high = 0xbf;  // the allowed range of the second byte
  if (c >= 0xc2 && c <= 0xdf)
    n = 2;
  else if (c >= 0xe0 && c <= 0xef) {
    n = 3;
    if (c == 0xe0) low = 0xa0;   // overlong
    if (c == 0xed) high = 0x9f;  // surrogates
  } else if (c >= 0xf0 && c <= 0xf4) {
    n = 4;
    if (c == 0xf0) low = 0x90;   // overlong
    if (c == 0xf4) high = 0x8f;  // beyond U+10FFFF
  } else
    return 0;
  if (next < low || next > high) return 0;
  for (size_t i = 2; i < n; ++i)
    if ((at(k + i) & 0xc0) != 0x80) return 0;
  return n;
}

}  // namespace

std::string escaped_controls(const std::string& message) {
  std::string line;
  for (size_t k = 0; k < message.size(); ++k) {
    const auto c = static_cast<unsigned char>(message[k]);
    const auto next = k + 1 < message.size() ? static_cast<unsigned char>(message[k + 1]) : 0;
    char escaped[8];
    if (c < 0x20 || c == 0x7f) {
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      line += escaped;
    } else if (c < 0x80) {
      line += char(c);
    } else if (c == 0xc2 && next >= 0x80 && next < 0xa0) {  // U+0080-U+009F in UTF-8
      std::snprintf(escaped, sizeof escaped, "\\u%04x", next);
      line += escaped;
      ++k;
    } else if (const size_t n = utf8_length(message, k)) {
      line.append(message, k, n);
      k += n - 1;
    } else {  // not UTF-8
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      line += escaped;
    }
  }
  return line;
}

}  // namespace penmime
