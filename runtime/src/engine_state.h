#pragma once
// The state of one MotionEngine (motion_engine.h), private to the runtime:
// motion_engine.cpp runs the update, transitions.cpp starts the next module
// and foot_constraints.cpp plants the feet on it.

#include <Eigen/Geometry>
#include <array>
#include <optional>
#include <vector>

#include "penmime/character_frame.h"
#include "penmime/foot_constraints.h"
#include "penmime/leg_ik.h"
#include "penmime/motion_engine.h"
#include "penmime/motion_set.h"
#include "penmime/pose.h"
#include "penmime/pose_blend.h"
#include "penmime/timewarp.h"
#include "transitions.h"

namespace penmime {

struct MotionEngine::State {
  // The blended motion in the character frame, before the posture layer and the
  // IK: what the engine draws, and what a transition holds as its extra example.
  // Its local transforms are in State::pose until the posture layer applies
  // (State::held_pose for the held one); the pelvis's entry there is replaced
  // by the two below.
  struct Blend {
    Eigen::Quaternionf pelvis_rotation = Eigen::Quaternionf::Identity();
    Eigen::Vector3f pelvis_offset = Eigen::Vector3f::Zero();
    Eigen::Vector2f velocity = Eigen::Vector2f::Zero();  // (x, z) m/s in the character frame
    float yaw_rate = 0;                                  // rad/s
    std::array<float, 2> contact{};                      // weighted contact votes per foot
    std::array<float, 3> layer{};                        // posture layer share per kPosture
  };
  static constexpr int kMaxEvents = 16;

  const MotionSet* set = nullptr;
  EngineOptions options;

  // Set-up, fixed for the engine's life.
  std::vector<int> root_chain;  // root .. pelvis
  // Local transforms of the joints above the pelvis, from the set's first
  // example: not blended (examples may disagree on them, e.g. a static root
  // turned differently), the pelvis's local transform absorbs them.
  std::vector<Eigen::Quaternionf> above_pelvis_rotation;
  std::vector<Eigen::Vector3f> above_pelvis_translation;
  // They make the pelvis's parent fixed: its world transform's inverse (rigid).
  Eigen::Affine3f pelvis_parent_inverse = Eigen::Affine3f::Identity();
  Eigen::Quaternionf pelvis_parent_inverse_rotation = Eigen::Quaternionf::Identity();
  std::vector<int> spine;                       // the joints the posture layer leans
  std::array<std::optional<LegChain>, 2> legs;  // nothing: the IK cannot move that foot
  std::array<int, 2> contact_joint{};
  Eigen::Affine3f root_parent = Eigen::Affine3f::Identity();
  float pelvis_height = 1;

  // The current module and where in its cycle.
  const Module* module = nullptr;
  double g = 0;                                 // generic time, knots 0..segment_count
  ModuleKind return_to = ModuleKind::standing;  // a jump hands over to it, no module asked
  TransitionRequests requests;
  ParameterValues params{};      // as set
  ParameterValues smoothed{};    // what the posture layer uses
  ParameterValues frozen{};      // a jump's or a turn's parameters, from its start
  float turn_target = 0;         // a turn's: the yaw it ends at, radians
  std::vector<float> target;     // the basis's weights at the parameters
  std::vector<float> weights;    // filtered toward target: what the module blends with
  bool weights_settled = false;  // false: jump straight to the target (a module's start)
  // The examples blended this frame, their weights normalised. Their `at`
  // is where their clips are at g while samples_at_g (the last root step
  // took them there), for blend_pose.
  std::vector<ActiveExample> active;
  bool samples_at_g = false;
  // The last blend_pose's: its examples, their weights with the held
  // posture's share taken out, and that share.
  struct LastBlend {
    const Module* module = nullptr;
    std::vector<ActiveExample> examples;
    float held_share = 0;
  } last_blend;
  bool posture_held = false;  // held_pose is the last blend's (a transition started since)
  KnotTable knots;            // the current module's

  BlendBuffer buffer;  // about the module's references (pose_blend.h)
  Blend current, held;
  Pose held_pose;
  TransitionFade fade;  // of `held` and held_pose

  CharacterFrame frame;
  Pose pose;
  std::vector<Eigen::Affine3f> world;
  std::array<bool, 2> contacts{};
  std::array<FootLock, 2> locks{};
  std::array<MotionEvent, kMaxEvents> events{};
  int event_count = 0;
  float time = 0;

  State(const MotionSet& s, const EngineOptions& o);
  void set_up_figure();
  void enter(const Module& m, double at);
  float smoothing_step(float dt) const;
  const ParameterValues& blend_parameters() const;
  void update_weights(float dt);
  float select_active(float drop, float full);
  void step_time(float dt);
  void integrate_root(double g0, double g1, float seconds, float scale, float at);
  float time_scale() const;
  // transitions.cpp
  void reach_knot(int knot, float at);
  void start(ModuleKind next, int exit_keyframe, float at);
  ModuleKind next_module();
  int entry_knot(const Module& to, int exit_keyframe) const;
  double takeoff_lead_in() const;
  bool turn_done() const;
  ModuleKind after_turn() const;
  void hold_last_posture();

  void emit(const MotionEvent& e);
  void blend_pose();
  PelvisBlend blend_last_examples(Pose& out);
  void compose_output(float dt);
  void place_pelvis(float duck);
  bool within_reach(const LegChain& leg, const Eigen::Vector3f& ankle) const;
  void plant_feet(float duck, float dt);
  float ground(float x, float z) const {
    return options.ground ? options.ground(options.ground_user, x, z) : 0.0f;
  }
};

}  // namespace penmime
