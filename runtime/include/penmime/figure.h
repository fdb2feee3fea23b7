#pragma once
// A puppet (DESIGN §5, §7): the pen interface driving the motion engine over
// a shared, immutable motion set. What an application creates per character.
//
//   penmime::Figure figure(*package.set);
//   figure.update(dt, new_pen_samples);
//   draw(figure.world_transforms());

#include <optional>
#include <span>

#include "penmime/motion_engine.h"
#include "penmime/pen_interface.h"

namespace penmime {

struct FigureOptions {
  EngineOptions engine;
  std::optional<InterfaceConfig> config;  // overrides the set's interface configuration
  AbsoluteModeConfig absolute;            // the pen mode it starts in, the floor's mapping
};

class Figure {
 public:
  // `set` must outlive the figure.
  explicit Figure(const MotionSet& set, const FigureOptions& options = {});

  // Advances the figure by `dt` seconds, taking the pen samples that arrived
  // since the last call. Samples carry their device's clock; the figure's
  // clock is aligned to it at the first sample.
  void update(double dt, std::span<const PenSample> samples = {});
  // Advances the figure by `dt` seconds in `module` at `parameters` instead
  // of the pen's (a blend-space editor's preview point drives it); the pen's
  // samples meanwhile are dropped, so the pen takes over from where it is next.
  void drive(double dt, ModuleKind module, const ParameterValues& parameters);
  // MotionEngine::place.
  void place(const CharacterFrame& frame) { engine_.place(frame); }
  // Relative or absolute pen mode (DESIGN §7); the barrel button toggles it.
  void set_pen_mode(PenMode mode) { pen_.set_mode(mode); }
  // The tablet point (mm) over the floor point `floor` in absolute mode (an
  // editor's mouse pen aims with it): floor_point's inverse about the
  // figure's start, or where it stands before its first pen sample.
  Eigen::Vector2f tablet_point_over(const Eigen::Vector2f& floor) const {
    const auto start = pen_.floor_start();
    return tablet_point(pen_.absolute_config(), start ? *start : character_frame().ground_position,
                        floor);
  }
  // Ignore the small tilt and light pressure new users make unawares
  // (intent_filter.h), or not; the set's config intent_filter by default.
  void set_intent_filter(bool on) { pen_.set_intent_filter(on); }

  const Pose& pose() const { return engine_.local_pose(); }
  std::span<const Eigen::Affine3f> world_transforms() const { return engine_.world_transforms(); }
  // World position of the body root, the pelvis (DESIGN §3), not of joint 0.
  Eigen::Vector3f root_position() const { return world_transforms()[set_.pelvis].translation(); }
  CharacterFrame character_frame() const { return engine_.character_frame(); }
  ModuleKind module() const { return engine_.module(); }
  float phase() const { return engine_.phase(); }
  const ParameterValues& parameters() const { return engine_.parameters(); }
  std::array<bool, 2> contacts() const { return engine_.contacts(); }
  std::span<const float> weights() const { return engine_.weights(); }
  std::span<const MotionEvent> events() const { return engine_.events(); }
  const PenIntent& pen() const { return pen_.intent(); }
  const PenInputCounts& input_counts() const { return pen_.counts(); }
  double time() const { return time_; }
  const MotionSet& motion_set() const { return set_; }

 private:
  ExitTiming exit_timing() const;

  const MotionSet& set_;
  MotionEngine engine_;
  PenInterface pen_;
  double time_ = 0;
  std::optional<double> clock_offset_;  // sample clock minus figure clock
};

}  // namespace penmime
