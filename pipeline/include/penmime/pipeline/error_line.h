#pragma once
// The one line a failure prints quotes names and values from the input: its
// control characters, C0 and C1, are escaped (\x1b, \u009b), and so is every
// byte that is not part of valid UTF-8 (\x9b: a lone 0x9b is CSI on an 8-bit
// terminal), so that a terminal shows them instead of obeying them. The CLI
// and the editor share it.

#include <string>

namespace penmime {

std::string escaped_controls(const std::string& message);

}  // namespace penmime
