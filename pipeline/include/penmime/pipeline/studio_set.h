#pragma once
// The default studio motion set, built on demand: the clips of `penmime
// synth` made into a set by motionsets/studio/recipe.json (compiled in), as
// the build does. Recipes borrow modules from it ("from": "studio").

#include <string>

namespace penmime {

// Writes the studio set to `output` (replacing it), through a temporary folder of clips beside it.
void build_studio_set(const std::string& output);

}  // namespace penmime
