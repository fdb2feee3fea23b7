#pragma once
// BVH (Biovision hierarchy) reading and writing, DESIGN §3.

#include <string>
#include <string_view>

#include "penmime/clip.h"
#include "penmime/pipeline/asset.h"

namespace penmime {

// Parses BVH text. `path` is used for error messages only. End Sites become
// joints named `<Parent>_end` (so the skeleton reaches the toes and the top of
// the head). Throws ImportError("path:line: reason").
Asset parse_bvh(std::string_view text, const std::string& path);
Asset read_bvh(const std::string& path);

// Writes a clip as BVH with ZXY rotation channels (6 channels on joints whose
// translation is animated, 3 otherwise). Joints named `*_end` without children
// are written as End Sites.
std::string format_bvh(const Clip& clip);
// Writes to a temporary file beside `path`, then renames it over `path`.
void write_bvh(const Clip& clip, const std::string& path);

}  // namespace penmime
