// The motion generation engine (DESIGN §6) as a figure's user sees it: the
// weights it blends with, the speed and turning rate it achieves, a phase that
// only moves forward, feet that stay put, transitions that are quick and
// smooth, and a pose that never turns into NaN. Sets come from small
// synthetic walkers (exact values) and from the shared Bandai mocap.

#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <memory>
#include <numbers>
#include <random>

#include "allocation_counter.h"
#include "engine_sets.h"
#include "penmime/blend_weights.h"
#include "penmime/character_frame.h"
#include "penmime/motion_engine.h"
#include "penmime/pipeline/blend_basis_fit.h"
#include "penmime/pose_blend.h"
#include "penmime/timewarp.h"
#include "test_support.h"

namespace penmime {
namespace {

constexpr float kDegrees = 180 / std::numbers::pi_v<float>;

ParameterValues locomotion(float speed, float angle = 0) {
  ParameterValues p{};
  p[static_cast<int>(Parameter::speed)] = speed;
  p[static_cast<int>(Parameter::angle)] = angle;
  return p;
}

const Module& module_of(const MotionSet& set, ModuleKind kind) {
  const Module* m = set.find(kind);
  EXPECT_NE(m, nullptr);
  return *m;
}

float example_parameter(const Example& e, const Module& m, Parameter p) {
  for (size_t k = 0; k < m.parameters.size(); ++k)
    if (m.parameters[k] == p) return e.parameters[k];
  return 0;
}

// Speed and turning rate the character frame achieves over whole cycles at
// fixed parameters, after two cycles to settle.
struct Achieved {
  float speed = 0, turn = 0;  // m/s, degrees/s
  float cycle = 0;            // seconds per cycle
};

Achieved run_cycles(MotionEngine& engine, const ParameterValues& p, int cycles = 3,
                    float dt = 1.0f / 120) {
  engine.set_parameters(p);
  int wraps = 0;
  float previous_phase = engine.phase(), start_time = 0, yaw_sum = 0, previous_yaw = 0;
  Eigen::Vector2f cycle_start = Eigen::Vector2f::Zero();
  float chords = 0;
  for (int step = 0; step < 100000 && wraps < cycles + 2; ++step) {
    engine.advance(dt);
    const CharacterFrame f = engine.character_frame();
    if (wraps >= 2) yaw_sum += std::remainder(f.yaw - previous_yaw, 2 * std::numbers::pi_v<float>);
    previous_yaw = f.yaw;
    if (engine.phase() < previous_phase) {
      ++wraps;
      if (wraps == 2) {
        start_time = engine.time();
        yaw_sum = 0;
      } else if (wraps > 2) {
        chords += (f.ground_position - cycle_start).norm();
      }
      cycle_start = f.ground_position;
    }
    previous_phase = engine.phase();
  }
  const float seconds = engine.time() - start_time;
  return {chords / seconds, yaw_sum * kDegrees / seconds, seconds / cycles};
}

EngineOptions unsmoothed() {
  EngineOptions o;
  o.smoothing = 0;
  return o;
}

bool finite(const MotionEngine& e) {
  for (const Eigen::Affine3f& m : e.world_transforms())
    if (!m.matrix().allFinite()) return false;
  for (const auto& q : e.local_pose().rotations)
    if (!q.coeffs().allFinite()) return false;
  const CharacterFrame f = e.character_frame();
  return f.ground_position.allFinite() && std::isfinite(f.yaw) && std::isfinite(e.phase());
}

// ---------------------------------------------------------------- synthetic

// Two straight walkers and two curving ones: speeds 1 and 2 m/s, turning 0 and ±30 °/s.
MotionSet four_walkers() {
  return test::walker_set(
      {{1.0f, 0, 1.2f}, {2.0f, 0, 0.8f}, {1.5f, 30.0f, 1.0f}, {1.5f, -30.0f, 1.0f}});
}

TEST(MotionEngineWeights, ReproduceEachExampleAtItsParameters) {
  const MotionSet set = four_walkers();
  const Module& m = module_of(set, ModuleKind::locomotion);
  for (size_t i = 0; i < m.examples.size(); ++i) {
    MotionEngine engine(set, unsmoothed());
    const Example& e = m.examples[i];
    engine.set_parameters(locomotion(example_parameter(e, m, Parameter::speed),
                                     example_parameter(e, m, Parameter::angle)));
    engine.advance(0.01f);
    const auto w = engine.weights();
    ASSERT_EQ(w.size(), m.examples.size());
    for (size_t j = 0; j < w.size(); ++j) EXPECT_NEAR(w[j], i == j ? 1.0f : 0.0f, 1e-5f) << i << j;
  }
}

TEST(MotionEngineWeights, SumToOneAndChangeContinuouslyAlongRandomPaths) {
  const MotionSet set = four_walkers();
  MotionEngine engine(set, unsmoothed());
  std::mt19937 rng(4);
  std::uniform_real_distribution<float> step(-0.01f, 0.01f);
  float speed = 1.5f, angle = 0;
  engine.set_parameters(locomotion(speed, angle));
  engine.advance(1.0f / 60);
  std::vector<float> previous(engine.weights().begin(), engine.weights().end());
  for (int k = 0; k < 5000; ++k) {
    // A walk in parameter space that also leaves the examples' box and returns.
    speed = std::clamp(speed + step(rng) * 1.0f, -1.0f, 4.0f);
    angle = std::clamp(angle + step(rng) * 60.0f, -90.0f, 90.0f);
    engine.set_parameters(locomotion(speed, angle));
    engine.advance(1.0f / 60);
    float sum = 0, change = 0;
    const auto w = engine.weights();
    for (size_t j = 0; j < w.size(); ++j) {
      sum += w[j];
      change = std::max(change, std::abs(w[j] - previous[j]));
      previous[j] = w[j];
    }
    EXPECT_NEAR(sum, 1.0f, 1e-5f);
    // A step of 1% of the examples' range moves no weight by more than a few %.
    EXPECT_LT(change, 0.05f) << "speed " << speed << " angle " << angle;
    for (float x : w) EXPECT_TRUE(std::isfinite(x) && std::abs(x) < 3);
  }
}

TEST(MotionEngineSynthetic, ReproducesRequestedSpeedAndTurningRate) {
  const MotionSet set = four_walkers();
  for (float speed : {1.0f, 1.25f, 1.5f, 1.75f, 2.0f}) {
    MotionEngine engine(set);
    const Achieved a = run_cycles(engine, locomotion(speed));
    EXPECT_NEAR(a.speed, speed, 0.01f * speed);
    EXPECT_NEAR(a.turn, 0, 0.3f);
  }
  for (float turn : {-30.0f, -15.0f, 15.0f, 30.0f}) {
    MotionEngine engine(set);
    const Achieved a = run_cycles(engine, locomotion(1.5f, turn));
    EXPECT_NEAR(a.turn, turn, 0.01f * std::abs(turn));
  }
}

TEST(MotionEngineSynthetic, PhaseOnlyMovesForwardWhateverTheParameters) {
  const MotionSet set = four_walkers();
  MotionEngine engine(set);
  std::mt19937 rng(7);
  std::uniform_real_distribution<float> speed(0.5f, 2.5f), angle(-40, 40), dt(0, 0.05f);
  float previous = engine.phase();
  int wraps = 0;
  for (int k = 0; k < 3000; ++k) {
    if (k % 20 == 0) engine.set_parameters(locomotion(speed(rng), angle(rng)));
    engine.advance(dt(rng));
    const float p = engine.phase();
    if (p < previous) {
      // Only a wrap into the next cycle may lower it.
      EXPECT_GT(previous, 0.8f);
      EXPECT_LT(p, 0.2f);
      ++wraps;
    }
    previous = p;
  }
  EXPECT_GT(wraps, 10);
}

// Placing a figure (a spawn point; the editor keeps its figure where it
// stood when an edit rebuilds the set) moves its whole motion rigidly: it
// walks as the same figure at the origin would, turned and carried there.
TEST(MotionEngineSynthetic, APlacedFigureMovesLikeOneAtTheOriginCarriedThere) {
  const MotionSet set = four_walkers();
  MotionEngine here(set), there(set);
  const CharacterFrame spawn{{5, -3}, std::numbers::pi_v<float> / 2};
  const Eigen::Affine3f carry = spawn.to_world() * here.character_frame().to_world().inverse();
  there.place(spawn);
  float worst = 0;
  for (int k = 0; k < 180; ++k) {
    for (MotionEngine* e : {&here, &there}) {
      e->set_parameters(locomotion(1.2f + 0.005f * k, 20));
      e->advance(1.0f / 60);
    }
    for (size_t j = 0; j < here.world_transforms().size(); ++j)
      worst = std::max(worst, ((carry * here.world_transforms()[j]).translation() -
                               there.world_transforms()[j].translation())
                                  .norm());
  }
  EXPECT_LT(worst, 1e-3f) << "metres between the placed figure's joints and the carried ones";
  const float yaw_change = there.character_frame().yaw - here.character_frame().yaw;
  EXPECT_NEAR(std::remainder(yaw_change - spawn.yaw, 2 * std::numbers::pi_v<float>), 0, 1e-4f);
  there.place({{NAN, 0}, 0});
  EXPECT_TRUE(there.character_frame().ground_position.allFinite()) << "a NaN place is ignored";
}

TEST(MotionEngineSynthetic, AdvanceAllocatesNothing) {
  MotionSet set = four_walkers();
  test::add_standing(set, set.modules[0].examples[0]);
  MotionEngine engine(set);
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> dt(0, 0.1f);
  const long before = test::allocations();
  for (int k = 0; k < 2000; ++k) {
    engine.set_parameters(locomotion(k % 400 < 200 ? 1.5f : 0.0f, 10));
    if (k % 100 == 0) engine.request(k % 200 ? ModuleKind::standing : ModuleKind::locomotion);
    engine.advance(dt(rng));
  }
  EXPECT_EQ(test::allocations() - before, 0);
}

// The figure's yaw (root motion, turning rates) comes from yaw_of's
// polynomial atan2: every direction, the axes and their signed zeros.
TEST(MotionEngineRootMotion, YawOfMatchesAtan2WithinTwentyMicroradians) {
  float worst = 0;
  for (int k = 0; k <= 100000; ++k) {
    const float a = -3.2f + 6.4f * k / 100000;
    for (float radius : {1e-6f, 1.0f, 1e4f}) {
      const Eigen::Vector3f d(radius * std::sin(a), 0.3f, radius * std::cos(a));
      worst = std::max(worst, std::abs(yaw_of(d) - std::atan2(d.x(), d.z())));
    }
  }
  EXPECT_LT(worst, 2e-5f);
  for (float x : {0.0f, -0.0f, 1.0f, -1.0f})
    for (float z : {0.0f, -0.0f, 1.0f, -1.0f})
      if (x == 0 || z == 0) EXPECT_EQ(yaw_of({x, 0, z}), std::atan2(x, z)) << x << ", " << z;
}

// Every joint, and the pelvis in the character frame, is blended from
// tangent tracks about the module's references: against the exact exp-map
// blend about the same references (atan2, sin, cos, from slerped frames) it
// must stay within DESIGN's 0.5°, and it must stay near the weighted
// spherical mean (the blend about its own result), which a badly placed
// reference would leave. Translations that differ only in their last bits
// (the Bandai skeleton's constant offsets) are kept once, not summed: the
// blend stays within 0.1 mm of the exact weighted sum all the same.
TEST(MotionEngineRotationBlend, TangentTrackBlendStaysWithinHalfADegreeOfTheExactOne) {
  PENMIME_SHARED_OR_SKIP(data, "mocap/bandai-1");
  const MotionSet set = test::bandai_set(data + "/..", test::twelve_locomotion_files());
  const Module& m = module_of(set, ModuleKind::locomotion);
  const std::vector<Eigen::Quaternionf>& reference = m.blend_tracks.reference;
  std::mt19937 rng(11);
  const BlendBasis& b = m.basis;
  std::uniform_real_distribution<float> unit(-0.75f, 0.75f);  // the examples' box and margin
  const int joints = set.skeleton.joint_count(), n = static_cast<int>(m.examples.size());
  std::vector<float> w(n);
  std::vector<Pose> poses(n);
  std::vector<Eigen::Quaternionf> q(n), pelvis(n);
  Pose blended;
  blended.resize(joints, false);
  BlendBuffer buffer;
  buffer.resize(set);
  float worst_tracks = 0, worst_mean = 0, worst_translation = 0;
  auto check = [&](std::span<const Eigen::Quaternionf> q, const Eigen::Quaternionf& reference,
                   const Eigen::Quaternionf& blended) {
    const Eigen::Quaternionf exact = blend_rotations_exact(q, w.data(), reference);
    worst_tracks = std::max(worst_tracks, blended.angularDistance(exact) * kDegrees);
    Eigen::Quaternionf mean = exact;
    for (int k = 0; k < 10; ++k) mean = blend_rotations_exact(q, w.data(), mean);
    worst_mean = std::max(worst_mean, exact.angularDistance(mean) * kDegrees);
  };
  for (int trial = 0; trial < 400; ++trial) {
    float params[kMaxBlendDims] = {};
    for (int k = 0; k < b.dims; ++k)
      params[k] = b.scale[k] != 0 ? b.offset[k] + unit(rng) / b.scale[k] : b.offset[k];
    blend_weights(b, params, w.data());
    const double g = std::uniform_real_distribution<double>(0, segment_count(m))(rng);
    for (int i = 0; i < n; ++i) {
      const float t = example_time(m.examples[i], g);
      poses[i].resize(joints, false);
      sample_clip(m.examples[i].motion, t, poses[i]);
      const FrameSample s = locate_frame(m.examples[i].motion, t);
      add_to_blend(m, i, s, w[i], buffer);
      const std::vector<RootSample>& roots = m.blend_tracks.roots[i];
      pelvis[i] = roots[s.frame].pelvis_rotation.slerp(s.u, roots[s.frame + 1].pelvis_rotation);
    }
    check(pelvis, m.blend_tracks.pelvis_reference,
          finish_blend(buffer, m.blend_tracks, blended).rotation);
    // The joints from the root to the pelvis are not blended as local
    // rotations: the pelvis is blended in the character frame.
    for (int j = set.pelvis + 1; j < joints; ++j) {
      for (int i = 0; i < n; ++i) q[i] = poses[i].rotations[j];
      check(q, reference[j], blended.rotations[j]);
      Eigen::Vector3f sum = Eigen::Vector3f::Zero();
      for (int i = 0; i < n; ++i) sum += w[i] * poses[i].translations[j];
      worst_translation = std::max(worst_translation, (blended.translations[j] - sum).norm());
    }
  }
  std::cout << "tangent-track blend vs exact exp-map blend: " << worst_tracks
            << " deg, vs spherical mean: " << worst_mean
            << " deg; translations vs exact: " << worst_translation << " m\n";
  ::testing::Test::RecordProperty("blend_error_deg", std::to_string(worst_tracks));
  ::testing::Test::RecordProperty("blend_vs_spherical_mean_deg", std::to_string(worst_mean));
  EXPECT_LT(worst_tracks, 0.5f);
  EXPECT_LT(worst_mean, 2.0f);
  EXPECT_LT(worst_translation, 1e-4f);
  int moving = 0;
  for (const JointRun& r : m.blend_tracks.moving_translations) moving += r.count;
  EXPECT_LE(moving, set.pelvis + 1) << "joints below the pelvis keep one translation";
}

// ---------------------------------------------------------------- Bandai

class BandaiEngine : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    const std::string data = test::shared_data("mocap/bandai-2");
    if (data.empty()) return;
    set_ = std::make_unique<MotionSet>(
        test::bandai_set(data + "/..", test::twelve_locomotion_files(),
                         {{"bandai-1/dataset-1_walk-left_normal_001.bvh", ModuleKind::step_left}}));
    const Module& m = *set_->find(ModuleKind::locomotion);
    for (const Example& e : m.examples)
      if (e.name == "dataset-1_walk_normal_001") test::add_standing(*set_, e);
  }
  static void TearDownTestSuite() { set_.reset(); }
  void SetUp() override {
    if (!set_) GTEST_SKIP() << "shared test data not found: " PENMIME_SHARED_DATA "/mocap";
  }
  const Module& locomotion_module() const { return *set_->find(ModuleKind::locomotion); }
  std::pair<float, float> range(Parameter p) const {
    float lo = INFINITY, hi = -INFINITY;
    for (const Example& e : locomotion_module().examples) {
      const float v = example_parameter(e, locomotion_module(), p);
      lo = std::min(lo, v);
      hi = std::max(hi, v);
    }
    return {lo, hi};
  }
  static std::unique_ptr<MotionSet> set_;
};
std::unique_ptr<MotionSet> BandaiEngine::set_;

MotionEngine walking(const MotionSet& set, const EngineOptions& o = {}) {
  MotionEngine e(set, o);
  e.request(ModuleKind::locomotion);
  e.advance(0);
  return e;
}

TEST_F(BandaiEngine, WeightsReproduceEachExampleAtItsParameters) {
  const Module& m = locomotion_module();
  for (size_t i = 0; i < m.examples.size(); ++i) {
    MotionEngine engine = walking(*set_, unsmoothed());
    const Example& e = m.examples[i];
    engine.set_parameters(locomotion(example_parameter(e, m, Parameter::speed),
                                     example_parameter(e, m, Parameter::angle)));
    engine.advance(0.01f);
    ASSERT_EQ(engine.module(), ModuleKind::locomotion);
    for (size_t j = 0; j < m.examples.size(); ++j)
      EXPECT_NEAR(engine.weights()[j], i == j ? 1.0f : 0.0f, 1e-5f) << e.name;
  }
}

TEST_F(BandaiEngine, ReproducesRequestedSpeedAcrossTheExamples) {
  const auto [lo, hi] = range(Parameter::speed);
  float worst = 0;
  for (int k = 0; k <= 6; ++k) {
    const float speed = lo + (hi - lo) * k / 6;
    MotionEngine engine = walking(*set_);
    const Achieved a = run_cycles(engine, locomotion(speed));
    const float error = std::abs(a.speed - speed) / speed;
    worst = std::max(worst, error);
    std::cout << "speed requested " << speed << " achieved " << a.speed << " (cycle " << a.cycle
              << " s)\n";
    EXPECT_LT(error, 0.05f) << "requested " << speed << " m/s, achieved " << a.speed;
  }
  RecordProperty("worst_speed_error_percent", std::to_string(100 * worst));
}

TEST_F(BandaiEngine, ReproducesRequestedTurningRate) {
  const auto [lo, hi] = range(Parameter::angle);
  float worst = 0;
  for (int k = 0; k <= 4; ++k) {
    const float turn = lo + (hi - lo) * k / 4;
    MotionEngine engine = walking(*set_);
    const Achieved a = run_cycles(engine, locomotion(1.2f, turn));
    // Relative to the examples' span: near 0 °/s a relative error means nothing.
    const float error = std::abs(a.turn - turn) / std::max(std::abs(turn), 0.5f * (hi - lo));
    worst = std::max(worst, error);
    std::cout << "turn requested " << turn << " achieved " << a.turn << " deg/s\n";
    EXPECT_LT(error, 0.05f) << "requested " << turn << " deg/s, achieved " << a.turn;
  }
  RecordProperty("worst_turn_error_percent", std::to_string(100 * worst));
}

// Mean horizontal distance of each foot's contact point from where its
// contact began, over the frames it is in contact.
float mean_foot_drift(const MotionSet& set, bool constraints, float speed, float turn) {
  EngineOptions o;
  o.foot_constraints = constraints;
  MotionEngine engine = walking(set, o);
  engine.set_parameters(locomotion(speed, turn));
  const int joints[2] = {set.legs[0].toe >= 0 ? set.legs[0].toe : set.legs[0].ankle,
                         set.legs[1].toe >= 0 ? set.legs[1].toe : set.legs[1].ankle};
  std::array<bool, 2> was{};
  std::array<Eigen::Vector2f, 2> start;
  double drift = 0;
  int samples = 0;
  for (int k = 0; k < 600; ++k) {
    engine.advance(1.0f / 60);
    if (k < 120) continue;  // settle
    for (int f = 0; f < 2; ++f) {
      const Eigen::Vector3f p = engine.world_transforms()[joints[f]].translation();
      const Eigen::Vector2f ground(p.x(), p.z());
      const bool down = engine.contacts()[f];
      if (down && !was[f]) start[f] = ground;
      if (down) {
        drift += (ground - start[f]).norm();
        ++samples;
      }
      was[f] = down;
    }
  }
  return static_cast<float>(drift / std::max(samples, 1));
}

TEST_F(BandaiEngine, FeetStayPlantedDuringContact) {
  for (auto [speed, turn] : {std::pair{1.0f, 0.0f}, {2.5f, 0.0f}, {1.2f, 25.0f}}) {
    const float on = mean_foot_drift(*set_, true, speed, turn);
    const float off = mean_foot_drift(*set_, false, speed, turn);
    std::cout << "foot drift at " << speed << " m/s, " << turn << " deg/s: " << 100 * on
              << " cm with constraints, " << 100 * off << " cm without\n";
    RecordProperty("foot_drift_cm_on_" + std::to_string(speed), std::to_string(100 * on));
    RecordProperty("foot_drift_cm_off_" + std::to_string(speed), std::to_string(100 * off));
    EXPECT_LE(on, 0.005f);
  }
}

// Largest local joint angular velocity (rad/s) between two poses dt apart.
float angular_speed(const Pose& a, const Pose& b, float dt) {
  float worst = 0;
  for (int j = 0; j < a.joint_count(); ++j)
    worst = std::max(worst, a.rotations[j].angularDistance(b.rotations[j]) / dt);
  return worst;
}

float examples_angular_speed(const Module& m) {
  float worst = 0;
  for (const Example& e : m.examples) {
    Pose a, b;
    a.resize(e.motion.joint_count(), false);
    b.resize(e.motion.joint_count(), false);
    for (int f = 1; f < e.motion.frame_count; ++f) {
      frame_pose(e.motion, f - 1, a);
      frame_pose(e.motion, f, b);
      // The pelvis carries the turning of the path: compare joints below it only.
      a.rotations[0] = b.rotations[0] = a.rotations[1] = b.rotations[1] =
          Eigen::Quaternionf::Identity();
      worst = std::max(worst, angular_speed(a, b, static_cast<float>(e.motion.frame_time)));
    }
  }
  return worst;
}

TEST_F(BandaiEngine, StopFromWalkStartsWithinHalfACycleAndComesToRest) {
  const float speed = 1.3f;
  MotionEngine probe = walking(*set_);
  const float cycle = run_cycles(probe, locomotion(speed)).cycle;
  float worst_latency = 0;
  for (int trial = 0; trial < 8; ++trial) {
    MotionEngine engine = walking(*set_);
    engine.set_parameters(locomotion(speed));
    const float dt = 1.0f / 60;
    for (int k = 0; k < 120 + trial * 5; ++k) engine.advance(dt);  // requests at varied phases
    engine.request(ModuleKind::standing);
    const float asked = engine.time();
    float stopped_at = -1;
    for (int k = 0; k < 300 && stopped_at < 0; ++k) {
      engine.advance(dt);
      for (const MotionEvent& e : engine.events())
        if (e.kind == MotionEvent::Kind::transition && e.to == ModuleKind::standing)
          stopped_at = e.time;
    }
    ASSERT_GE(stopped_at, 0) << "never stopped";
    worst_latency = std::max(worst_latency, stopped_at - asked);
    EXPECT_LE(stopped_at - asked, 0.5f * cycle + dt);
    // At rest once the walk has faded out (over the transition time).
    while (engine.time() < stopped_at + EngineOptions{}.transition_time) engine.advance(dt);
    const Eigen::Vector2f before = engine.character_frame().ground_position;
    for (int k = 0; k < 30; ++k) engine.advance(dt);
    EXPECT_EQ(engine.module(), ModuleKind::standing);
    EXPECT_LT((engine.character_frame().ground_position - before).norm() / (30 * dt), 0.02f);
  }
  std::cout << "stop latency: worst " << worst_latency << " s, half cycle " << 0.5f * cycle
            << " s\n";
  RecordProperty("stop_latency_s", std::to_string(worst_latency));
}

TEST_F(BandaiEngine, TransitionsAreNoFasterThanTheExamples) {
  const float limit = 2 * std::max(examples_angular_speed(locomotion_module()),
                                   examples_angular_speed(*set_->find(ModuleKind::standing)));
  MotionEngine engine = walking(*set_);
  const float dt = 1.0f / 60;
  float worst = 0;
  Pose previous = engine.local_pose();
  const ModuleKind plan[] = {ModuleKind::standing, ModuleKind::locomotion, ModuleKind::step_left,
                             ModuleKind::locomotion, ModuleKind::standing};
  int transitions = 0;
  float transition_until = -1;
  for (int k = 0; k < 60 * 12; ++k) {
    engine.set_parameters(locomotion(k % 240 < 120 ? 1.3f : 2.5f));
    if (k % 120 == 60) engine.request(plan[(k / 120) % 5]);
    engine.advance(dt);
    for (const MotionEvent& e : engine.events())
      if (e.kind == MotionEvent::Kind::transition) {
        ++transitions;
        transition_until = e.time + EngineOptions{}.transition_time;
      }
    Pose now = engine.local_pose();
    now.rotations[0] = previous.rotations[0] = now.rotations[1] = previous.rotations[1] =
        Eigen::Quaternionf::Identity();
    if (engine.time() <= transition_until + dt)
      worst = std::max(worst, angular_speed(previous, now, dt));
    previous = engine.local_pose();
  }
  std::cout << "largest joint angular velocity in transitions " << worst << " rad/s, 2x examples "
            << limit << " rad/s, " << transitions << " transitions\n";
  EXPECT_GE(transitions, 4);
  EXPECT_LE(worst, limit);
}

// Per joint, the largest angle it turns through in `dt` in any example of `m`.
std::vector<float> largest_joint_steps(const Module& m, float dt) {
  std::vector<float> out(m.examples.front().motion.joint_count(), 0);
  for (const Example& e : m.examples) {
    const int frames = static_cast<int>(e.motion.duration() / dt);
    Pose a, b;
    a.resize(e.motion.joint_count(), false);
    b.resize(e.motion.joint_count(), false);
    sample_clip(e.motion, 0, a);
    for (int f = 1; f <= frames; ++f) {
      sample_clip(e.motion, f * dt, b);
      for (size_t j = 0; j < out.size(); ++j)
        out[j] = std::max(out[j], a.rotations[j].angularDistance(b.rotations[j]));
      std::swap(a, b);
    }
  }
  return out;
}

// Walking faster from one frame to the next (1.2 to 1.6 m/s) at mid-cycle:
// the phase goes on and no joint moves further in a frame than it does in
// the examples, but for the legs under IK: the root correction
// (root_correction.h) carries the pelvis at the requested speed and the IK
// turns a hip and bends a knee a little faster to keep its foot planted
// (measured with the gesture branch merged: 1.016x UpperLeg_L,
// 1.12x LowerLeg_L at most).
TEST_F(BandaiEngine, MidCycleSpeedChangeMovesNoJointFasterThanTheMotion) {
  const float walk = 1.2f, run = 1.6f, dt = 1.0f / 60;
  const int joints = set_->skeleton.joint_count();
  const std::vector<float> normal = largest_joint_steps(locomotion_module(), dt);
  float worst = 0;
  for (float at : {0.2f, 0.45f, 0.7f}) {
    MotionEngine engine = walking(*set_);
    engine.set_parameters(locomotion(walk));
    while (engine.time() < 2 || std::abs(engine.phase() - at) > 0.02f) engine.advance(dt);
    engine.set_parameters(locomotion(run));
    Pose previous = engine.local_pose();
    float phase = engine.phase();
    for (int k = 0; k < 30; ++k) {
      engine.advance(dt);
      const bool wrapped = engine.phase() < phase;
      EXPECT_TRUE(!wrapped || (phase > 0.8f && engine.phase() < 0.2f))
          << "phase went back from " << phase << " to " << engine.phase();
      phase = engine.phase();
      for (int j = 2; j < joints; ++j) {
        const float moved = previous.rotations[j].angularDistance(engine.local_pose().rotations[j]);
        worst = std::max(worst, moved / normal[j]);
        const bool knee = j == set_->legs[0].knee || j == set_->legs[1].knee;
        const bool hip = j == set_->legs[0].hip || j == set_->legs[1].hip;
        EXPECT_LE(moved, (knee  ? 1.13f
                          : hip ? 1.03f
                                : 1.0f) *
                                 normal[j] +
                             1e-3f)
            << set_->skeleton.names[j] << " frame " << k << " after a change at phase " << at;
      }
      previous = engine.local_pose();
    }
  }
  std::cout << "largest per-frame joint motion after the change: " << worst
            << " x the joint's normal largest\n";
}

// Captured walks lean sideways only by the way (a few degrees; no tilted
// walks): the posture layer leans the walk the pen asks, the blend staying
// upright, rather than the blend extrapolating its examples' tilt.
TEST_F(BandaiEngine, APenTiltLeansAWalkWhoseExamplesBarelyLean) {
  MotionSet set = *set_;
  Module& m = *const_cast<Module*>(set.find(ModuleKind::locomotion));
  const auto tilt = std::find(m.parameters.begin(), m.parameters.end(), Parameter::tilt);
  ASSERT_NE(tilt, m.parameters.end());
  std::vector<std::vector<float>> points;
  for (size_t i = 0; i < m.examples.size(); ++i) {  // leaning ±3 degrees by the way
    m.examples[i].parameters[tilt - m.parameters.begin()] = i % 2 ? 3.0f : -3.0f;
    points.push_back(m.examples[i].parameters);
  }
  m.basis = fit_blend_basis(points);
  const auto head = std::find(set.skeleton.names.begin(), set.skeleton.names.end(), "Head");
  ASSERT_NE(head, set.skeleton.names.end());
  const int top = static_cast<int>(head - set.skeleton.names.begin());
  struct Walk {
    double lean = 0;  // degrees to the figure's right, pelvis to head, mean
    std::vector<float> weights;
  };
  const auto walk_tilted = [&](float degrees) {
    MotionEngine engine = walking(set);
    ParameterValues p = locomotion(1.2f);
    p[static_cast<int>(Parameter::tilt)] = degrees;
    engine.set_parameters(p);
    Walk w;
    int n = 0;
    for (int k = 0; k < 240; ++k) {
      engine.advance(1.0f / 60);
      if (k < 60) continue;  // a second to settle
      const auto world = engine.world_transforms();
      const Eigen::Vector3f trunk = world[top].translation() - world[set.pelvis].translation();
      const float yaw = engine.character_frame().yaw;
      const Eigen::Vector3f right(-std::cos(yaw), 0, std::sin(yaw));
      w.lean += std::atan2(trunk.dot(right), trunk.y()) * kDegrees;
      ++n;
    }
    w.lean /= n;
    w.weights.assign(engine.weights().begin(), engine.weights().end());
    return w;
  };
  const Walk upright = walk_tilted(0), right = walk_tilted(20), left = walk_tilted(-20);
  EXPECT_GT(right.lean - upright.lean, 6);
  EXPECT_LT(left.lean - upright.lean, -6);
  for (size_t i = 0; i < upright.weights.size(); ++i)
    EXPECT_NEAR(right.weights[i], upright.weights[i], 1e-4f) << m.examples[i].name;
}

TEST_F(BandaiEngine, NoNaNOverRandomParametersCommandsAndSteps) {
  MotionEngine engine(*set_);
  std::mt19937 rng(2024);
  std::uniform_real_distribution<float> dt(0, 0.1f), unit(0, 1);
  std::uniform_int_distribution<int> module(0, kModuleKindCount - 1);
  ParameterValues p{};
  int bad = 0;
  for (int k = 0; k < 100000; ++k) {
    if (k % 7 == 0) {
      p = locomotion(-2 + 12 * unit(rng), -400 + 800 * unit(rng));
      p[static_cast<int>(Parameter::tilt)] = -90 + 180 * unit(rng);
      p[static_cast<int>(Parameter::bend_stretch)] = -90 + 180 * unit(rng);
      p[static_cast<int>(Parameter::duck)] = -0.5f + 2 * unit(rng);
      p[static_cast<int>(Parameter::height)] = -1 + 3 * unit(rng);
      engine.set_parameters(p);
    }
    if (k % 29 == 0) engine.request(static_cast<ModuleKind>(module(rng)));
    engine.advance(dt(rng));
    if (!finite(engine) && ++bad < 5) ADD_FAILURE() << "non-finite state at step " << k;
  }
  EXPECT_EQ(bad, 0);
}

TEST(MotionEngineSynthetic, PostureLayerLeansAndDucksWithFeetOnTheGround) {
  const MotionSet set = four_walkers();
  const Skeleton& s = set.skeleton;
  for (float duck : {0.0f, 0.15f}) {
    MotionEngine plain(set), leaning(set);
    ParameterValues p = locomotion(1.5f);
    plain.set_parameters(p);
    p[static_cast<int>(Parameter::tilt)] = 20;
    p[static_cast<int>(Parameter::bend_stretch)] = 15;
    p[static_cast<int>(Parameter::duck)] = duck;
    leaning.set_parameters(p);
    for (int k = 0; k < 50; ++k) {
      plain.advance(1.0f / 60);
      leaning.advance(1.0f / 60);
    }
    const auto head = [&](const MotionEngine& e) {
      const CharacterFrame f = e.character_frame();
      const Eigen::Affine3f to_frame = f.to_world().inverse();
      return Eigen::Vector3f(to_frame * e.world_transforms()[3].translation() -
                             to_frame * e.world_transforms()[0].translation());
    };
    const Eigen::Vector3f a = head(plain), b = head(leaning);
    EXPECT_LT(b.x(), a.x() - 0.05f) << "tilt leans to the right (-X of the frame)";
    EXPECT_GT(b.z(), a.z() + 0.05f) << "bend leans forward";
    EXPECT_NEAR(leaning.world_transforms()[0].translation().y(),
                plain.world_transforms()[0].translation().y() - duck, 1e-3f);
    for (int ankle : {6, 10})
      EXPECT_NEAR(leaning.world_transforms()[ankle].translation().y(),
                  plain.world_transforms()[ankle].translation().y(), 2e-3f)
          << s.names[ankle];
  }
}

// A standing jump takes the height asked for at its start, ignores changes
// in flight, reports take-off and landing, and lands back in standing.
TEST(MotionEngineSynthetic, JumpFixesItsHeightAtTheStartAndLandsInStanding) {
  MotionSet set = four_walkers();
  test::add_standing(set, set.modules[0].examples[0]);
  test::add_standing_jumps(set, set.modules[0].examples[0]);
  // How high the pelvis rises above its standing height.
  auto highest_pelvis = [&](bool change_in_flight, std::vector<MotionEvent>& events) {
    MotionEngine engine(set);
    ParameterValues p{};
    p[static_cast<int>(Parameter::height)] = 0.3f;
    engine.set_parameters(p);
    engine.advance(1.0f / 60);
    engine.request(ModuleKind::standing_jump);
    const float standing = engine.world_transforms()[0].translation().y();
    float highest = 0;
    for (int k = 0; k < 120; ++k) {
      engine.advance(1.0f / 60);
      for (const MotionEvent& e : engine.events()) events.push_back(e);
      if (change_in_flight && k == 30) {
        p[static_cast<int>(Parameter::height)] = 0.4f;
        engine.set_parameters(p);
      }
      highest = std::max(highest, engine.world_transforms()[0].translation().y() - standing);
    }
    EXPECT_EQ(engine.module(), ModuleKind::standing);
    return highest;
  };
  std::vector<MotionEvent> events, ignored;
  const float steady = highest_pelvis(false, events);
  EXPECT_NEAR(highest_pelvis(true, ignored), steady, 1e-4f);
  EXPECT_NEAR(steady, 0.3f, 0.01f);
  std::vector<MotionEvent::Kind> kinds;
  for (const MotionEvent& e : events) kinds.push_back(e.kind);
  using K = MotionEvent::Kind;
  EXPECT_EQ(kinds, (std::vector<K>{K::transition, K::takeoff, K::landing, K::transition}));
  EXPECT_NEAR(events[1].height, 0.3f, 1e-5f);
  EXPECT_EQ(events.back().to, ModuleKind::standing);
}

}  // namespace
}  // namespace penmime
