#include "progress_bar.h"

#include <unistd.h>

#include <cstdio>

namespace penmime::cli {

Progress terminal_progress(const std::string& label) {
  if (!isatty(STDERR_FILENO)) return {};
  return [label](size_t done, size_t total, const std::string& item) {
    constexpr int kWidth = 30;
    const int filled = total ? static_cast<int>(kWidth * done / total) : kWidth;
    std::fprintf(stderr, "\r\033[K%s [%s%s] %zu/%zu %s", label.c_str(),
                 std::string(filled, '#').c_str(), std::string(kWidth - filled, '.').c_str(), done,
                 total, item.c_str());
    if (done >= total) std::fputc('\n', stderr);
    std::fflush(stderr);
  };
}

}  // namespace penmime::cli
