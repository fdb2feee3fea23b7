#pragma once
// Checks of a glTF's JSON that tinygltf does not make, run before it parses
// the file: tinygltf reads an optional unsigned property of the wrong type
// ("byteOffset": -4) as its default, wraps 64-bit indices to 32 bits, and
// keeps channels that target node -1 or the path "foo" (DESIGN §3: every file
// is untrusted input; such a file is refused, not guessed at).

#include <nlohmann/json.hpp>
#include <string>

namespace penmime {

// Why the glTF document `doc` (a JSON object) holds a value tinygltf would
// misread, a reference to no element, or something the importer cannot
// honour (another major version, a required extension it does not read); ""
// when there is none.
std::string gltf_json_problem(const nlohmann::json& doc);

}  // namespace penmime
