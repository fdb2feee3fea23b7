#include "penmime/pipeline/error_line.h"

#include <cstdio>

namespace penmime {

std::string escaped_controls(const std::string& message) {
  std::string line;
  for (size_t k = 0; k < message.size(); ++k) {
    const auto c = static_cast<unsigned char>(message[k]);
    const auto next = k + 1 < message.size() ? static_cast<unsigned char>(message[k + 1]) : 0;
    char escaped[8];
    if (c < 0x20 || c == 0x7f) {
      std::snprintf(escaped, sizeof escaped, "\\x%02x", c);
      line += escaped;
    } else if (c == 0xc2 && next >= 0x80 && next < 0xa0) {  // U+0080-U+009F in UTF-8
      std::snprintf(escaped, sizeof escaped, "\\u%04x", next);
      line += escaped;
      ++k;
    } else {
      line += char(c);
    }
  }
  return line;
}

}  // namespace penmime
