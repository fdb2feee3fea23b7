#pragma once
// Reads any supported file by its extension (.bvh, .gltf, .glb).

#include <string>

#include "penmime/pipeline/asset.h"

namespace penmime {

Asset import_file(const std::string& path);

}  // namespace penmime
