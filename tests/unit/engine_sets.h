#pragma once
// Motion sets for the engine's tests and benchmarks: synthetic walkers on a
// simple legged skeleton (exact, known speeds and turning rates) and sets
// built from the shared Bandai-Namco mocap through the pipeline.

#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <numbers>
#include <string>
#include <vector>

#include "penmime/motion_set.h"
#include "penmime/pipeline/blend_basis_fit.h"
#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/recipe.h"
#include "penmime/pipeline/set_assembly.h"
#include "penmime/pose_blend.h"

namespace penmime::test {

// Pelvis (root), spine, chest, head, then hip, knee, ankle, toe of the left
// (+X) and right legs; joints beyond 12 hang off the chest in arm-like
// chains of five (31 joints: the size of a CMU skeleton).
inline Skeleton walker_skeleton(int joints = 12) {
  Skeleton s;
  auto add = [&](std::string name, int parent, Eigen::Vector3f offset) {
    s.names.push_back(std::move(name));
    s.parents.push_back(parent);
    s.rest_offsets.push_back(offset);
    return s.joint_count() - 1;
  };
  add("pelvis", -1, {0, 0, 0});
  add("spine", 0, {0, 0.1f, 0});
  const int chest = add("chest", 1, {0, 0.2f, 0});
  add("head", chest, {0, 0.25f, 0});
  for (float side : {1.0f, -1.0f}) {
    const int hip = add(side > 0 ? "hip_l" : "hip_r", 0, {0.1f * side, -0.05f, 0});
    const int knee = add(side > 0 ? "knee_l" : "knee_r", hip, {0, -0.42f, 0});
    const int ankle = add(side > 0 ? "ankle_l" : "ankle_r", knee, {0, -0.42f, 0});
    add(side > 0 ? "toe_l" : "toe_r", ankle, {0, -0.06f, 0.12f});
  }
  for (int chain = 0; s.joint_count() < joints; ++chain) {
    int parent = chest;
    for (int k = 0; k < 5 && s.joint_count() < joints; ++k)
      parent = add("arm" + std::to_string(chain) + "_" + std::to_string(k), parent,
                   k == 0 ? Eigen::Vector3f((chain % 2 ? -0.15f : 0.15f), 0.15f, 0)
                          : Eigen::Vector3f(0, -0.1f, 0));
  }
  return s;
}

inline std::array<Leg, 2> walker_legs() {
  return {Leg{4, 5, 6, 7}, Leg{8, 9, 10, 11}};
}

// One gait cycle walking at `speed` m/s (ground speed along the path) while
// turning at `turn` degrees per second: right foot down at 0 and at the end,
// left foot down half-way; legs swing sinusoidally.
// `sway` degrees: the pelvis turns that far either way and back in a cycle,
// as real capture's does (10-15 degrees in Bandai's walks).
inline Example walker_cycle(const Skeleton& s, float speed, float turn, float cycle,
                            const std::string& name, float sway = 0) {
  Example e;
  e.name = name;
  Clip& c = e.motion;
  c.name = name;
  c.skeleton = s;
  c.frame_time = 1.0 / 30;
  const int frames = static_cast<int>(std::lround(cycle * 30)) + 1;
  c.allocate(frames, false);
  const float omega = turn * std::numbers::pi_v<float> / 180;
  for (int f = 0; f < frames; ++f) {
    const float t = f / 30.0f, phase = 2 * std::numbers::pi_v<float> * t / cycle;
    const float yaw = omega * t;
    const Eigen::Vector2f ground =
        std::abs(omega) > 1e-6f
            ? Eigen::Vector2f(speed / omega * (1 - std::cos(yaw)), speed / omega * std::sin(yaw))
            : Eigen::Vector2f(0, speed * t);
    for (int j = 0; j < s.joint_count(); ++j) {
      c.translations[f * s.joint_count() + j] = s.rest_offsets[j];
      c.rotations[f * s.joint_count() + j] = Eigen::Quaternionf::Identity();
    }
    auto rot = [&](int j) -> Eigen::Quaternionf& { return c.rotations[f * s.joint_count() + j]; };
    c.translations[f * s.joint_count()] = {ground.x(), 0.9f + 0.02f * std::cos(2 * phase),
                                           ground.y()};
    rot(0) = Eigen::AngleAxisf(yaw + sway * std::numbers::pi_v<float> / 180 * std::sin(phase),
                               Eigen::Vector3f::UnitY());
    const float swing = 0.25f + 0.1f * speed;
    for (int side = 0; side < 2; ++side) {
      const float p = phase + (side == 0 ? std::numbers::pi_v<float> : 0.0f);
      rot(4 + 4 * side) = Eigen::AngleAxisf(-swing * std::cos(p), Eigen::Vector3f::UnitX());
      rot(5 + 4 * side) =
          Eigen::AngleAxisf(0.2f + 0.5f * std::max(0.0f, std::sin(p)), Eigen::Vector3f::UnitX());
    }
    rot(1) = Eigen::AngleAxisf(0.05f * std::sin(phase), Eigen::Vector3f::UnitY());
  }
  e.keyframes = {{KeyframeKind::right_down, 0},
                 {KeyframeKind::left_down, static_cast<float>(c.duration() / 2)},
                 {KeyframeKind::right_down, static_cast<float>(c.duration())}};
  const float d = static_cast<float>(c.duration());
  e.contacts = {{Foot::right, 0, 0.55f * d}, {Foot::left, 0, 0.05f * d}, {Foot::left, 0.5f * d, d}};
  // The pipeline's definitions: chord speed over the cycle, yaw change / duration.
  const Eigen::Vector3f end = c.translations[(frames - 1) * s.joint_count()];
  e.parameters = {Eigen::Vector2f(end.x(), end.z()).norm() / d, turn, 0, 0, 0};
  return e;
}

struct WalkerSpec {
  float speed, turn, cycle, sway = 0;
};

inline MotionSet walker_set(const std::vector<WalkerSpec>& specs, int joints = 12) {
  MotionSet set;
  set.skeleton = walker_skeleton(joints);
  set.pelvis = 0;
  set.legs = walker_legs();
  Module m;
  m.kind = ModuleKind::locomotion;
  m.parameters = module_parameters(m.kind);
  m.keyframe_sequence = {KeyframeKind::right_down, KeyframeKind::left_down,
                         KeyframeKind::right_down};
  m.exit_keyframes = {0, 1, 2};
  std::vector<std::vector<float>> points;
  for (const WalkerSpec& w : specs) {
    m.examples.push_back(walker_cycle(set.skeleton, w.speed, w.turn, w.cycle,
                                      "walk " + std::to_string(m.examples.size()), w.sway));
    points.push_back(m.examples.back().parameters);
  }
  m.basis = fit_blend_basis(points);
  set.modules.push_back(std::move(m));
  prepare_blending(set);
  return set;
}

// A standing module of one example: `source`'s first frame held for `seconds`,
// both feet down, no keyframes.
inline void add_standing(MotionSet& set, const Example& source, float seconds = 2.0f) {
  Module m;
  m.kind = ModuleKind::standing;
  m.parameters = module_parameters(m.kind);
  Example e;
  e.name = "stand";
  e.motion.name = "stand";
  e.motion.skeleton = source.motion.skeleton;
  e.motion.frame_time = source.motion.frame_time;
  e.motion.root_parent = source.motion.root_parent;
  const int frames = static_cast<int>(seconds / source.motion.frame_time) + 1;
  e.motion.allocate(frames, false);
  const int joints = e.motion.joint_count();
  for (int f = 0; f < frames; ++f)
    for (int j = 0; j < joints; ++j) {
      e.motion.rotations[f * joints + j] = source.motion.rotation(0, j);
      e.motion.translations[f * joints + j] = source.motion.translation(0, j);
    }
  const float d = static_cast<float>(e.motion.duration());
  e.contacts = {{Foot::left, 0, d}, {Foot::right, 0, d}};
  e.parameters = {0, 0, 0};
  m.examples.push_back(std::move(e));
  m.basis = fit_blend_basis({{0, 0, 0}});
  set.modules.push_back(std::move(m));
  prepare_blending(set);
}

// A standing_jump module of two examples (heights 0.2 and 0.4 m): `source`'s
// first frame, the pelvis rising on a parabola between take-off at 0.3 s and
// landing at 0.3 + flight, then 0.3 s standing.
inline void add_standing_jumps(MotionSet& set, const Example& source) {
  Module m;
  m.kind = ModuleKind::standing_jump;
  m.parameters = module_parameters(m.kind);
  m.keyframe_sequence = {KeyframeKind::takeoff, KeyframeKind::landing};
  m.exit_keyframes = {1};
  const int joints = source.motion.joint_count();
  for (float height : {0.2f, 0.4f}) {
    Example e;
    e.name = "jump " + std::to_string(height);
    e.motion.name = e.name;
    e.motion.skeleton = source.motion.skeleton;
    e.motion.frame_time = source.motion.frame_time;
    const float flight = 2 * std::sqrt(2 * height / 9.81f), takeoff = 0.3f;
    const int frames = static_cast<int>((2 * takeoff + flight) / e.motion.frame_time) + 1;
    e.motion.allocate(frames, false);
    for (int f = 0; f < frames; ++f) {
      const float t = static_cast<float>(f * e.motion.frame_time) - takeoff;
      const float rise =
          t > 0 && t < flight ? height - 0.5f * 9.81f * (t - flight / 2) * (t - flight / 2) : 0;
      for (int j = 0; j < joints; ++j) {
        e.motion.rotations[f * joints + j] = source.motion.rotation(0, j);
        e.motion.translations[f * joints + j] = source.motion.translation(0, j);
      }
      e.motion.translations[f * joints + set.pelvis].y() += std::max(rise, 0.0f);
    }
    const float d = static_cast<float>(e.motion.duration());
    e.keyframes = {{KeyframeKind::takeoff, takeoff}, {KeyframeKind::landing, takeoff + flight}};
    e.contacts = {{Foot::left, 0, takeoff},
                  {Foot::right, 0, takeoff},
                  {Foot::left, takeoff + flight, d},
                  {Foot::right, takeoff + flight, d}};
    e.parameters = {height};
    m.examples.push_back(std::move(e));
  }
  m.basis = fit_blend_basis({{0.2f}, {0.4f}});
  set.modules.push_back(std::move(m));
  prepare_blending(set);
}

// A set built by the pipeline from middle gait cycles of shared Bandai files
// ("bandai-1/dataset-1_walk_normal_001.bvh", ...) as locomotion examples.
// Tilt, bend_stretch and duck are set to 0 by hand, as an author does when
// the examples are not meant to span them: the posture layer does them.
// `extra` adds other modules' examples (file, module). Throws when the data
// is missing.
inline MotionSet bandai_set(const std::string& data, const std::vector<std::string>& locomotion,
                            const std::vector<std::pair<std::string, ModuleKind>>& extra = {}) {
  Recipe recipe;
  recipe.name = "engine-test";
  auto add = [&](const std::string& file, ModuleKind module) {
    RecipeExample e;
    e.file = file;
    e.add.module = module;
    e.add.cycles = CycleSplit::middle_cycle;
    e.add.name = std::filesystem::path(file).stem().string();
    if (module == ModuleKind::locomotion)
      e.parameters = {{"tilt", 0.0}, {"bend_stretch", 0.0}, {"duck", 0.0}};
    recipe.examples.push_back(e);
  };
  for (const std::string& f : locomotion) add(f, ModuleKind::locomotion);
  for (const auto& [f, m] : extra) add(f, m);
  const auto dir = std::filesystem::temp_directory_path() /
                   ("penmime-engine-" + std::to_string(::getpid()) + "-" +
                    std::to_string(reinterpret_cast<uintptr_t>(&recipe)));
  std::filesystem::create_directories(dir);
  const std::string path = (dir / "set.pmset.sqlite").string();
  build_set(recipe, data, path, true);
  MotionSet set;
  {
    MotionSetDb db = MotionSetDb::open(path, false);
    set = assemble_motion_set(db, 0);
  }
  std::filesystem::remove_all(dir);
  return set;
}

// Twelve locomotion examples: straight walks, runs and dashes of Bandai-1
// styles (0.6 to 3.5 m/s) and Bandai-2's walks curving left and right
// (about ±50 and ±67 °/s).
inline std::vector<std::string> twelve_locomotion_files() {
  std::vector<std::string> out;
  for (const char* take : {"walk_normal", "walk_feminine", "walk_old", "run_feminine",
                           "run_childish", "run_active", "dash_feminine", "dash_active"})
    out.push_back(std::string("bandai-1/dataset-1_") + take + "_001.bvh");
  for (const char* take :
       {"left_normal_001", "right_normal_001", "left_normal_002", "right_normal_002"})
    out.push_back(std::string("bandai-2/dataset-2_walk-turn-") + take + ".bvh");
  return out;
}

}  // namespace penmime::test
