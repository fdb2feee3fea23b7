#pragma once
// What a name (of a joint, clip, example or set) may be: names reach
// terminals, JSON, BVH files and packages, so they hold text and nothing else.
// One rule for the importers, the set reader and the package loader.

#include <string>
#include <string_view>

namespace penmime {

// Why `text` cannot be a name: "is empty", "has a control character" or "is
// not valid UTF-8"; "" when it can.
std::string name_problem(std::string_view text);

}  // namespace penmime
