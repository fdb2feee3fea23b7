#pragma once
// Checks of a glTF's JSON that tinygltf does not make: it reads an optional
// unsigned property of the wrong type ("byteOffset": -4) as its default, and
// keeps channels that target node -1 or the path "foo" (DESIGN §3: every file
// is untrusted input; such a file is refused, not guessed at).

#include <span>
#include <string>

namespace penmime {

// Why the glTF JSON of `bytes` (a .gltf, or the JSON chunk of a .glb when
// `glb`) holds a value tinygltf would misread, or "". Run after tinygltf has
// parsed the file, so the JSON is well-formed and its nesting bounded.
std::string gltf_json_problem(std::span<const unsigned char> bytes, bool glb);

}  // namespace penmime
