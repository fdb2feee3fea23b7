#include "runtime_inputs.h"

#include <cstdio>
#include <cstring>

#include "penmime/input_file.h"
#include "penmime/package.h"
#include "penmime/pen_trace.h"
#include "penmime/pipeline/import_error.h"

namespace penmime::cli {

MotionSet load_package_input(const std::string& path) {
  std::string bytes;
  if (const std::string reason = read_input_file(path, bytes); !reason.empty())
    throw_import_error(path, 0, reason);
  constexpr std::string_view kSqliteMagic("SQLite format 3\0", 16);
  if (std::string_view(bytes).starts_with(kSqliteMagic))
    throw_import_error(path, 0,
                       "a motion-set database, not a package: export it first (penmime export "
                       "SET -o SET.pmpkg)");
  PackageLoadResult package =
      load_package(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size());
  if (!package) throw_import_error(path, 0, package.error);
  return std::move(*package.set);
}

std::vector<PenSample> read_pen_input(const std::string& path, double max_seconds) {
  PenTraceResult trace = read_pen_trace(path);
  if (!trace) throw ImportError(trace.error);
  if (trace.samples.size() > 1) {
    const double duration = trace.samples.back().t - trace.samples.front().t;
    if (duration > max_seconds) {
      char reason[160];
      std::snprintf(reason, sizeof reason,
                    "the trace lasts %.6g s, longer than the %.6g s allowed (--max-duration)",
                    duration, max_seconds);
      throw_import_error(path, 0, reason);
    }
  }
  return std::move(trace.samples);
}

}  // namespace penmime::cli
