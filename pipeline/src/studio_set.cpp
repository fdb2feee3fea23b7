#include "penmime/pipeline/studio_set.h"

#include <filesystem>

#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/recipe.h"
#include "penmime/pipeline/studio_motions.h"
#include "schema_sql.h"  // kStudioRecipe, generated from motionsets/studio/recipe.json

namespace penmime {

void build_studio_set(const std::string& output) {
  namespace fs = std::filesystem;
  const fs::path clips = output + ".clips-tmp";
  fs::remove_all(clips);
  fs::create_directories(clips);
  try {
    for (const studio::StudioExample& e : studio::studio_examples())
      write_bvh(e.clip, (clips / (e.name + ".bvh")).string());
    build_set(parse_recipe(kStudioRecipe, "motionsets/studio/recipe.json"), clips.string(), output,
              true);
  } catch (...) {
    fs::remove_all(clips);
    throw;
  }
  fs::remove_all(clips);
}

}  // namespace penmime
