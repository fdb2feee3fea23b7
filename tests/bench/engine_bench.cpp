// The motion engine's update budget (issue 4): one figure update (advance +
// world transforms + foot IK) for locomotion with 12 examples on a 31-joint
// CMU-size skeleton and on the Bandai skeleton (target <= 2 us median), a
// crowd of 10,000 figures sharing one set for one 60 Hz frame on 2 threads
// (target <= 16.7 ms), and the parts alone: weights, sampling, IK.
// Run: build/tests/bench/penmime-bench --benchmark_filter='FigureUpdate|Crowd|Engine'
//      --benchmark_format=json

#include <benchmark/benchmark.h>

#include <filesystem>
#include <memory>
#include <thread>
#include <vector>

#include "../unit/engine_sets.h"
#include "penmime/blend_weights.h"
#include "penmime/forward_kinematics.h"
#include "penmime/leg_ik.h"
#include "penmime/motion_engine.h"
#include "penmime/pose_blend.h"
#include "penmime/timewarp.h"

namespace {

using namespace penmime;

constexpr float kFrame = 1.0f / 60;

// Twelve synthetic walkers on the 31-joint skeleton: 0.8 to 3 m/s, turning up to ±60 °/s.
const MotionSet& cmu_size_set() {
  static const MotionSet set = [] {
    std::vector<test::WalkerSpec> specs;
    for (float speed : {0.8f, 1.4f, 2.2f, 3.0f})
      for (float turn : {-60.0f, 0.0f, 60.0f}) specs.push_back({speed, turn, 1.3f - 0.15f * speed});
    return test::walker_set(specs, 31);
  }();
  return set;
}

// The twelve Bandai locomotion examples of the engine tests, or null without the data.
const MotionSet* bandai_set() {
  static const std::unique_ptr<MotionSet> set = []() -> std::unique_ptr<MotionSet> {
    const std::filesystem::path data = std::filesystem::path(PENMIME_SHARED_DATA) / "mocap";
    if (!std::filesystem::exists(data / "bandai-2")) return nullptr;
    return std::make_unique<MotionSet>(
        test::bandai_set(data.string(), test::twelve_locomotion_files()));
  }();
  return set.get();
}

ParameterValues walking(float speed, float turn) {
  ParameterValues p{};
  p[static_cast<int>(Parameter::speed)] = speed;
  p[static_cast<int>(Parameter::angle)] = turn;
  return p;
}

// A figure walking and curving, its speed and turn changing every second.
void figure_update(benchmark::State& state, const MotionSet& set) {
  MotionEngine engine(set);
  int frame = 0;
  for (auto _ : state) {
    if (frame++ % 60 == 0) engine.set_parameters(walking(1.0f + (frame / 60 % 3) * 0.6f, 20));
    engine.advance(kFrame);
    benchmark::DoNotOptimize(engine.world_transforms().data());
  }
  state.counters["joints"] = set.skeleton.joint_count();
}

void BM_FigureUpdate_Cmu31(benchmark::State& state) {
  figure_update(state, cmu_size_set());
}
BENCHMARK(BM_FigureUpdate_Cmu31);

void BM_FigureUpdate_Bandai(benchmark::State& state) {
  const MotionSet* set = bandai_set();
  if (!set) return state.SkipWithError("shared Bandai data not found");
  figure_update(state, *set);
}
BENCHMARK(BM_FigureUpdate_Bandai);

// 10,000 figures at varied speeds and phases, one 60 Hz frame, 2 threads.
void crowd(benchmark::State& state, const MotionSet& set) {
  constexpr int kFigures = 10000;
  std::vector<MotionEngine> figures;
  figures.reserve(kFigures);
  for (int i = 0; i < kFigures; ++i) {
    figures.emplace_back(set);
    figures.back().set_parameters(walking(0.8f + 0.0002f * i, -30.0f + 0.006f * i));
    figures.back().advance(0.013f * (i % 97));
  }
  auto advance_range = [&](int begin, int end) {
    for (int i = begin; i < end; ++i) figures[i].advance(kFrame);
  };
  for (auto _ : state) {
    std::thread other(advance_range, 0, kFigures / 2);
    advance_range(kFigures / 2, kFigures);
    other.join();
  }
  state.counters["figures"] = kFigures;
}

void BM_Crowd_Cmu31(benchmark::State& state) {
  crowd(state, cmu_size_set());
}
BENCHMARK(BM_Crowd_Cmu31)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_Crowd_Bandai(benchmark::State& state) {
  const MotionSet* set = bandai_set();
  if (!set) return state.SkipWithError("shared Bandai data not found");
  crowd(state, *set);
}
BENCHMARK(BM_Crowd_Bandai)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_EngineWeights_12(benchmark::State& state) {
  const BlendBasis& basis = cmu_size_set().modules.front().basis;
  float params[5] = {1.5f, 20, 0, 0, 0}, weights[kMaxBlendExamples];
  for (auto _ : state) {
    params[0] += 1e-6f;
    blend_weights(basis, params, weights);
    benchmark::DoNotOptimize(weights);
  }
}
BENCHMARK(BM_EngineWeights_12);

// Sampling and blending the twelve examples' poses at their warped times.
void BM_EngineSampleBlend_12(benchmark::State& state) {
  const MotionSet* set = bandai_set();
  if (!set) return state.SkipWithError("shared Bandai data not found");
  const Module& m = set->modules.front();
  const float w = 1.0f / m.examples.size();
  BlendBuffer buffer;
  buffer.resize(*set);
  Pose out;
  out.resize(set->skeleton.joint_count(), false);
  double g = 0;
  for (auto _ : state) {
    g = std::fmod(g + 0.01, segment_count(m));
    for (size_t i = 0; i < m.examples.size(); ++i)
      add_to_blend(m, static_cast<int>(i),
                   locate_frame(m.examples[i].motion, example_time(m.examples[i], g)), w, buffer);
    finish_blend(buffer, m.blend_tracks, out);
    benchmark::DoNotOptimize(out.rotations.data());
  }
}
BENCHMARK(BM_EngineSampleBlend_12);

void BM_EngineLegIK(benchmark::State& state) {
  const MotionSet& set = cmu_size_set();
  const Example& e = set.modules.front().examples.front();
  Pose pose;
  pose.resize(set.skeleton.joint_count(), false);
  frame_pose(e.motion, 0, pose);
  std::vector<Eigen::Affine3f> world(set.skeleton.joint_count());
  forward_kinematics(set.skeleton, pose, Eigen::Affine3f::Identity(), world);
  const Leg& leg = set.legs[0];
  const LegChain chain = *leg_chain(set.skeleton, leg, world);
  const Eigen::Vector3f target =
      world[leg.ankle].translation() + Eigen::Vector3f(0.02f, 0.05f, 0.03f);
  Pose solved = pose;
  std::vector<Eigen::Affine3f> solved_world = world;
  for (auto _ : state) {
    std::copy(pose.rotations.begin(), pose.rotations.end(), solved.rotations.begin());
    std::copy(world.begin(), world.end(), solved_world.begin());
    solve_leg_ik(set.skeleton, chain, target, Eigen::Vector3f::UnitX(), solved, solved_world);
    benchmark::DoNotOptimize(solved_world.data());
  }
}
BENCHMARK(BM_EngineLegIK);

}  // namespace
