// Database build of a recipe: the studio recipe (motionsets/studio/recipe.json,
// 44 examples) built into a fresh motion-set database through the pipeline
// library, as `penmime build` does: import, contacts, keyframes, parameters,
// blend fits, validation. The clips are synthesised once, outside the timing.
// Run: build/tests/bench/penmime-bench --benchmark_filter=BM_Build --benchmark_format=json

#include <benchmark/benchmark.h>
#include <unistd.h>

#include <filesystem>

#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/recipe.h"
#include "penmime/pipeline/studio_motions.h"

namespace {

namespace fs = std::filesystem;

// A temporary folder removed when the benchmark ends.
struct TempDir {
  fs::path path = fs::temp_directory_path() / ("penmime-bench-" + std::to_string(::getpid()));
  TempDir() { fs::create_directories(path); }
  ~TempDir() { fs::remove_all(path); }
};

void BM_BuildStudioRecipe(benchmark::State& state) {
  TempDir dir;
  const fs::path clips = dir.path / "clips";
  fs::create_directories(clips);
  for (const penmime::studio::StudioExample& e : penmime::studio::studio_examples())
    penmime::write_bvh(e.clip, (clips / (e.name + ".bvh")).string());
  const penmime::Recipe recipe = penmime::read_recipe(PENMIME_STUDIO_RECIPE);
  const std::string output = (dir.path / "studio.pmset.sqlite").string();
  for (auto _ : state) penmime::build_set(recipe, clips.string(), output, true);
  state.counters["examples"] = static_cast<double>(recipe.examples.size());
}
BENCHMARK(BM_BuildStudioRecipe)->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
