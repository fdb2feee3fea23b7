#include "penmime/pipeline/import_error.h"

namespace penmime {

void throw_import_error(const std::string& path, int line, const std::string& reason) {
  if (line > 0) throw ImportError(path + ":" + std::to_string(line) + ": " + reason);
  throw ImportError(path + ": " + reason);
}

}  // namespace penmime
