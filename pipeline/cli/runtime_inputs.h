#pragma once
// The runtime files a command replays (`run`, `metrics`): a package and a pen
// trace, refused with one line that names the file once (exit 2).

#include <string>
#include <vector>

#include "penmime/motion_set.h"
#include "penmime/pen_sample.h"

namespace penmime::cli {

// The package at `path`; a motion-set database given instead says to export it.
MotionSet load_package_input(const std::string& path);

// The samples of the trace at `path`; a trace lasting longer than `max_seconds`
// is refused before anything is replayed (its frames would fill memory).
std::vector<PenSample> read_pen_input(const std::string& path, double max_seconds);

}  // namespace penmime::cli
