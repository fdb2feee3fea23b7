// Runtime package load time (DESIGN §5: the default set well under a
// millisecond) on a set of realistic size built here: 40 examples of 60 frames
// of a 31-joint skeleton in two modules; and blend weight evaluation.
// Run: build/tests/bench/penmime-bench --benchmark_filter=Package --benchmark_format=json

#include <benchmark/benchmark.h>

#include <Eigen/Geometry>
#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

#include "penmime/blend_weights.h"
#include "penmime/package.h"
#include "penmime/pipeline/blend_basis_fit.h"
#include "penmime/pipeline/package_writer.h"

namespace {

using namespace penmime;

constexpr int kJoints = 31, kFrames = 60, kExamples = 40;

Skeleton chain_skeleton() {
  Skeleton s;
  for (int j = 0; j < kJoints; ++j) {
    s.names.push_back("joint_" + std::to_string(j));
    s.parents.push_back(j == 0 ? -1 : (j - 1) / 2);
    s.rest_offsets.emplace_back(0.0f, j == 0 ? 0.9f : 0.1f, 0.0f);
  }
  return s;
}

Example random_example(const Skeleton& skeleton, std::mt19937& rng, int index,
                       const std::vector<float>& parameters) {
  std::uniform_real_distribution<float> amplitude(0.05f, 0.8f);
  Example e;
  e.name = "example_" + std::to_string(index);
  e.motion.name = e.name;
  e.motion.skeleton = skeleton;
  e.motion.allocate(kFrames, false);
  for (int j = 0; j < kJoints; ++j) {
    const float a = amplitude(rng);
    const Eigen::Vector3f axis = Eigen::Vector3f::Random().normalized();
    for (int f = 0; f < kFrames; ++f) {
      const size_t i = static_cast<size_t>(f) * kJoints + j;
      e.motion.rotations[i] = Eigen::AngleAxisf(a * std::sin(0.2f * f + j), axis);
      e.motion.translations[i] = skeleton.rest_offsets[j];
    }
  }
  const float duration = float(e.motion.duration());
  e.keyframes = {{KeyframeKind::right_down, 0},
                 {KeyframeKind::left_down, 0.5f * duration},
                 {KeyframeKind::right_down, duration}};
  e.contacts = {{Foot::right, 0, 0.3f * duration}, {Foot::left, 0.5f * duration, 0.8f * duration}};
  e.parameters = parameters;
  return e;
}

// Two modules of 20 examples with 5 and 3 parameters.
MotionSet realistic_set() {
  MotionSet set;
  set.skeleton = chain_skeleton();
  std::mt19937 rng(42);
  std::uniform_real_distribution<float> value(-1, 1);
  for (ModuleKind kind : {ModuleKind::locomotion, ModuleKind::standing}) {
    Module m;
    m.kind = kind;
    m.parameters = module_parameters(kind);
    m.keyframe_sequence = {KeyframeKind::right_down, KeyframeKind::left_down,
                           KeyframeKind::right_down};
    m.exit_keyframes = {0, 1, 2};
    std::vector<std::vector<float>> points;
    for (int i = 0; i < kExamples / 2; ++i) {
      std::vector<float> p(m.parameters.size());
      for (float& x : p) x = value(rng);
      points.push_back(p);
      m.examples.push_back(random_example(set.skeleton, rng, int(set.modules.size()) * 100 + i, p));
    }
    m.basis = fit_blend_basis(points);
    set.modules.push_back(std::move(m));
  }
  set.provenance = {1, 0, "penmime bench", "bench"};
  return set;
}

// Loads `bytes` once per iteration, reporting throughput and package size.
void load_repeatedly(benchmark::State& state, const std::vector<uint8_t>& bytes) {
  for (auto _ : state) {
    PackageLoadResult r = load_package(bytes.data(), bytes.size());
    if (!r) state.SkipWithError(r.error.c_str());
    benchmark::DoNotOptimize(r.set->modules.data());
  }
  state.SetBytesProcessed(static_cast<int64_t>(state.iterations()) * bytes.size());
  state.counters["package_bytes"] = static_cast<double>(bytes.size());
}

void BM_PackageLoad(benchmark::State& state) {
  load_repeatedly(state, write_package(realistic_set()));
}
BENCHMARK(BM_PackageLoad)->Unit(benchmark::kMicrosecond);

// The default studio set as the build makes it (motionsets/).
void BM_PackageLoadStudio(benchmark::State& state) {
  std::ifstream in(PENMIME_STUDIO_PACKAGE, std::ios::binary);
  const std::vector<uint8_t> bytes((std::istreambuf_iterator<char>(in)), {});
  if (bytes.empty()) return state.SkipWithError("no " PENMIME_STUDIO_PACKAGE);
  load_repeatedly(state, bytes);
}
BENCHMARK(BM_PackageLoadStudio)->Unit(benchmark::kMicrosecond);

void BM_PackageWrite(benchmark::State& state) {
  const MotionSet set = realistic_set();
  for (auto _ : state) benchmark::DoNotOptimize(write_package(set).data());
}
BENCHMARK(BM_PackageWrite)->Unit(benchmark::kMillisecond);

// Weights of a 5-parameter module of range(0) examples at a moving parameter point.
void BM_PackageBlendWeights(benchmark::State& state) {
  const int examples = static_cast<int>(state.range(0));
  std::mt19937 rng(1);
  std::uniform_real_distribution<float> value(-1, 1);
  std::vector<std::vector<float>> points(examples, std::vector<float>(5));
  for (auto& p : points)
    for (float& x : p) x = value(rng);
  const BlendBasis basis = fit_blend_basis(points);
  std::vector<float> weights(examples);
  float p[5] = {0.1f, -0.2f, 0.3f, 0.0f, 0.5f};
  for (auto _ : state) {
    p[0] = std::fmod(p[0] + 0.01f, 1.5f);
    blend_weights(basis, p, weights.data());
    benchmark::DoNotOptimize(weights.data());
  }
}
BENCHMARK(BM_PackageBlendWeights)->Arg(12)->Arg(20)->Arg(40);

}  // namespace
