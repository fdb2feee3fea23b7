#pragma once
// Writing a clip as binary glTF (.glb): the skeleton as a node hierarchy with
// a skin (so any glTF tool, and penmime's reader, sees a skeleton) and the
// clip as one animation, LINEAR rotation and translation channels per joint.

#include <string>

#include "penmime/clip.h"

namespace penmime {

std::string format_glb(const Clip& clip);
// Writes to a temporary file beside `path`, then renames it over `path`.
void write_glb(const Clip& clip, const std::string& path);

}  // namespace penmime
