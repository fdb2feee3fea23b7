// Fuzz target: the recipe reader (`penmime build RECIPE`), from JSON text in memory.

#include <cstdint>
#include <string_view>

#include "fuzz_checks.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/recipe.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string_view text(reinterpret_cast<const char*>(data), size);
  try {
    const penmime::Recipe recipe = penmime::parse_recipe(text, "fuzz.json");
    penmime::fuzz::check(!recipe.examples.empty(), "a recipe without examples");
    for (const penmime::RecipeExample& e : recipe.examples) {
      penmime::fuzz::check(e.add.module.has_value(), "an example without a module");
      if (e.add.range) penmime::fuzz::check(e.add.range->first < e.add.range->last, "a range");
    }
  } catch (const penmime::ImportError& e) {
    penmime::fuzz::check_one_line(e.what());
  }
  return 0;
}
