// Import throughput: BVH parsing (target >= 150 MB/s on one core) on the
// largest BVH file of the shared data, and glTF import of RobotExpressive.glb.
// Run: build/tests/bench/penmime-bench --benchmark_filter=BM_Import --benchmark_format=json

#include <benchmark/benchmark.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "penmime/pipeline/bvh.h"
#include "penmime/pipeline/gltf.h"

namespace {

namespace fs = std::filesystem;

fs::path largest_shared_bvh() {
  fs::path best;
  std::uintmax_t best_size = 0;
  const fs::path root = fs::path(PENMIME_SHARED_DATA) / "mocap";
  if (!fs::exists(root)) return best;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().extension() == ".bvh" && e.file_size() > best_size) {
      best = e.path();
      best_size = e.file_size();
    }
  return best;
}

void BM_ImportBvhParse(benchmark::State& state) {
  const fs::path path = largest_shared_bvh();
  if (path.empty()) {
    state.SkipWithError("no shared BVH data under " PENMIME_SHARED_DATA "/mocap");
    return;
  }
  std::ifstream in(path, std::ios::binary);
  std::stringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  for (auto _ : state) {
    penmime::Asset asset = penmime::parse_bvh(text, path.string());
    benchmark::DoNotOptimize(asset.clips.front().rotations.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * text.size());
  state.SetLabel(path.filename().string());
}
BENCHMARK(BM_ImportBvhParse)->Unit(benchmark::kMillisecond)->Repetitions(5)->ReportAggregatesOnly();

void BM_ImportGltfRobot(benchmark::State& state) {
  const fs::path path = fs::path(PENMIME_SHARED_DATA) / "gltf" / "RobotExpressive.glb";
  if (!fs::exists(path)) {
    state.SkipWithError("no " PENMIME_SHARED_DATA "/gltf/RobotExpressive.glb");
    return;
  }
  for (auto _ : state) {
    penmime::Asset asset = penmime::read_gltf(path.string());
    benchmark::DoNotOptimize(asset.clips.data());
  }
}
BENCHMARK(BM_ImportGltfRobot)
    ->Unit(benchmark::kMillisecond)
    ->Repetitions(5)
    ->ReportAggregatesOnly();

}  // namespace
