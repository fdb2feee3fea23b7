#pragma once
// Export of a MotionSet as a runtime package (DESIGN §5, runtime/PACKAGE_FORMAT.md).

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "penmime/motion_set.h"

namespace penmime {

// The package bytes. Deterministic: the same set gives byte-identical output
// (the only time in it is set.provenance.build_time, as given). Every example's
// clip must have the set's skeleton; the output is loaded back before it is
// returned, so a set the runtime would refuse throws std::invalid_argument
// with the reader's reason instead of producing a package.
std::vector<uint8_t> write_package(const MotionSet& set);

// A set whose package the runtime would refuse (values a fit made too large,
// say): the user's input, not penmime's fault.
class ExportError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// write_package, then write_file_atomically: a failure leaves any previous
// file at `path` untouched. Throws ExportError("path: cannot export ...").
void save_package(const MotionSet& set, const std::string& path);

}  // namespace penmime
