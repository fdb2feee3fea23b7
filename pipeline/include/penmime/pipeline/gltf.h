#pragma once
// glTF 2.0 import (.gltf and .glb) through tinygltf, DESIGN §3.

#include <span>
#include <string>

#include "penmime/pipeline/asset.h"

namespace penmime {

// The first skin's joints become the skeleton (parents before children); the
// transforms of the nodes above the skeleton root become Clip::root_parent.
// Every animation is one clip (animations that each move different joints and
// share one duration, as COLLADA2GLTF writes them, are merged into one clip);
// a file without animations gives one single-frame clip of the rest pose.
// LINEAR, STEP and CUBICSPLINE samplers are resampled at the animation's key
// rate. Throws ImportError("path: reason").
Asset read_gltf(const std::string& path);
// The same for file bytes already in memory: `path` names the file in messages,
// says by its extension whether the bytes are GLB, and is where external
// buffers are looked up.
Asset parse_gltf(std::span<const unsigned char> bytes, const std::string& path);

}  // namespace penmime
