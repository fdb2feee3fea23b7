#pragma once
// The JSON a user's file holds (recipes, joint maps), parsed with the one
// message a reader gives: "path:line: reason", without nlohmann's tags.

#include <cstddef>
#include <nlohmann/json.hpp>
#include <string>
#include <string_view>

namespace penmime {

// Deeper JSON is refused before parsing: nlohmann and tinygltf recurse once
// per level, reading and freeing it (a recipe, a map or a glTF nests a few).
inline constexpr int kMaxJsonDepth = 64;

// JSON text a motion set stores (a clip's world frame, a borrowed clip's
// joint map: a few hundred bytes to some kilobytes) is at most this long.
inline constexpr size_t kMaxStoredJsonBytes = size_t{1} << 20;  // 1 MiB

// The offset of the first array or object of `json` nested deeper than
// kMaxJsonDepth (strings skipped), or std::string_view::npos.
size_t too_deep_at(std::string_view json);

// Why `text` is no JSON a motion set may store, or "": "is N bytes, more
// than ..." (kMaxStoredJsonBytes), "nests deeper than 64 levels"
// (kMaxJsonDepth) or "is not JSON". Size and depth are checked before it is
// parsed.
std::string stored_json_problem(std::string_view text);

// Throws ImportError("path:line: reason") for text that is not JSON, holds
// a NUL byte or a byte-order mark (the file's own taken off already), or
// nests deeper than kMaxJsonDepth.
nlohmann::json parse_json_input(std::string_view text, const std::string& path);

}  // namespace penmime
