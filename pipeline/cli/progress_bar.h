#pragma once
// A progress bar on stderr for long work, drawn only on a terminal (DESIGN §8:
// never into pipes or logs).

#include <string>

#include "penmime/pipeline/set_edits.h"

namespace penmime::cli {

// A Progress that redraws "label [#####.....] 3/10 item" in place and ends
// the line when done == total; a no-op when stderr is not a terminal.
Progress terminal_progress(const std::string& label);

}  // namespace penmime::cli
