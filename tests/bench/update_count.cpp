// A fixed run of the figure update for counting instructions: callgrind
// counts the same 600 updates (advance + world transforms, new parameters
// every second, as BM_FigureUpdate_*) on every build, which Google
// Benchmark's timed iteration counts do not. CONTRIBUTING.md gives the command.
// Usage: penmime-update-count bandai|cmu31

#include <cstdio>
#include <cstring>
#include <filesystem>
#include <vector>

#include "../unit/engine_sets.h"
#include "penmime/motion_engine.h"

namespace {

using namespace penmime;

constexpr int kUpdates = 600;

MotionSet make_set(const char* which) {
  if (std::strcmp(which, "cmu31") == 0) {
    std::vector<test::WalkerSpec> specs;
    for (float speed : {0.8f, 1.4f, 2.2f, 3.0f})
      for (float turn : {-60.0f, 0.0f, 60.0f}) specs.push_back({speed, turn, 1.3f - 0.15f * speed});
    return test::walker_set(specs, 31);
  }
  const std::filesystem::path data = std::filesystem::path(PENMIME_SHARED_DATA) / "mocap";
  return test::bandai_set(data.string(), test::twelve_locomotion_files());
}

ParameterValues walking(float speed, float turn) {
  ParameterValues p{};
  p[static_cast<int>(Parameter::speed)] = speed;
  p[static_cast<int>(Parameter::angle)] = turn;
  return p;
}

// The counted function (callgrind --toggle-collect=run_updates): the engine
// is built outside it, so its cost divided by kUpdates is one update's. The
// sum of the pelvis's x over the run tells two builds' motions apart.
[[gnu::noinline]] float run_updates(MotionEngine& engine, int pelvis) {
  float sum = 0;
  for (int frame = 1; frame <= kUpdates; ++frame) {
    if ((frame - 1) % 60 == 0) engine.set_parameters(walking(1.0f + (frame / 60 % 3) * 0.6f, 20));
    engine.advance(1.0f / 60);
    sum += engine.world_transforms()[pelvis].translation().x();
  }
  return sum;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 || (std::strcmp(argv[1], "bandai") != 0 && std::strcmp(argv[1], "cmu31") != 0)) {
    std::fprintf(stderr, "usage: %s bandai|cmu31\n", argv[0]);
    return 2;
  }
  const MotionSet set = make_set(argv[1]);
  MotionEngine engine(set);
  const float x = run_updates(engine, set.pelvis);
  std::printf("%d updates, pelvis x sum %.9g\n", kUpdates, x);
  return 0;
}
