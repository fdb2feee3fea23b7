#pragma once
// The JSON a user's file holds (recipes, joint maps), parsed with the one
// message a reader gives: "path:line: reason", without nlohmann's tags.

#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace penmime {

// Deeper JSON is refused before parsing: nlohmann and tinygltf recurse once
// per level, reading and freeing it (a recipe, a map or a glTF nests a few).
inline constexpr int kMaxJsonDepth = 64;

// The offset of the first array or object of `json` nested deeper than
// kMaxJsonDepth (strings skipped), or std::string_view::npos.
size_t too_deep_at(std::string_view json);

// Throws ImportError("path:line: reason") for text that is not JSON, holds
// a NUL byte or a byte-order mark (the file's own taken off already), or
// nests deeper than kMaxJsonDepth.
nlohmann::json parse_json_input(std::string_view text, const std::string& path);

}  // namespace penmime
