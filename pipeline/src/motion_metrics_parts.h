#pragma once
// The pieces motion_metrics.cpp puts together: the recorder that watches a
// run, and the stages of the built-in sweep.

#include <Eigen/Geometry>
#include <optional>
#include <span>
#include <vector>

#include "penmime/motion_engine.h"
#include "penmime/pipeline/motion_metrics.h"

namespace penmime::metrics {

// What the recorder reads of the figure as shown, after a frame.
struct ShownFrame {
  double time = 0;
  std::span<const Eigen::Affine3f> world;
  const Pose* pose = nullptr;
  CharacterFrame frame;
  ModuleKind module = ModuleKind::standing;
  std::span<const float> weights;
  std::array<bool, 2> contacts{};
  std::span<const MotionEvent> events;
  float requested_speed = 0;
};

// Watches one run frame by frame. Three engines get the same inputs: the
// figure as shown, the same without foot constraints (`loose`), and the
// latter without the transitions' fade (`unfaded`), which shows what the new
// motion alone looks like.
class RunRecorder {
 public:
  RunRecorder(const MotionSet& set, float transition_time);

  // After a frame: `wanted` is the module the driver asked for, `before` the
  // module and `request_time` the time before the frame.
  void frame(ModuleKind wanted, ModuleKind before, double request_time, const ShownFrame& shown,
             const MotionEngine& loose, const MotionEngine& unfaded);

  RunMeasures finish();

 private:
  struct ContactPath {
    bool on = false;
    Eigen::Vector2f last = Eigen::Vector2f::Zero();
    double path = 0;
  };
  struct Pending {
    ModuleKind module;
    double time;
  };
  struct Appearance {  // a started transition whose new motion is not yet visible
    double request_time;
    std::vector<Eigen::Vector3f> held;  // the loose figure's last posture before it, own frame
  };

  void track_contacts(std::span<const Eigen::Affine3f> world, std::array<bool, 2> contacts,
                      std::array<ContactPath, 2>& paths, std::vector<double>& slides);
  static void close_contacts(std::array<ContactPath, 2>& paths, std::vector<double>& slides);
  void track_requests(ModuleKind wanted, ModuleKind before, double request_time,
                      const ShownFrame& shown, const MotionEngine& unfaded);
  void track_appearance(double time);
  void track_smoothness(const ShownFrame& shown);
  void track_integrity(const ShownFrame& shown);
  void record_timeline(const ShownFrame& shown);

  const MotionSet& set_;
  float transition_time_;
  std::array<int, 2> contact_joint_{-1, -1};
  std::vector<int> checked_bones_;          // joints whose bone to the parent keeps its length
  std::vector<int> bone_start_;             // by joint: where its bone starts (mostly its parent)
  std::vector<float> bone_min_, bone_max_;  // by joint, over the examples' frames
  double example_angular_velocity_ = 0;
  int example_flips_ = 0;
  double transition_angular_velocity_ = 0;
  int frames_ = 0, nan_frames_ = 0, bone_changes_ = 0, requested_transitions_ = 0;
  std::array<ContactPath, 2> shown_paths_, loose_paths_;
  std::vector<double> shown_slides_, loose_slides_;
  std::optional<Pending> pending_;
  std::optional<Appearance> appearance_;
  std::vector<double> latencies_, visible_latencies_;
  double window_end_ = -1;  // end of the latest transition's fade window
  std::vector<Eigen::Quaternionf> previous_rotations_;
  std::vector<Eigen::Vector3f> loose_now_, loose_before_, unfaded_now_;
  Eigen::Vector2f previous_ground_ = Eigen::Vector2f::Zero();
  double previous_time_ = 0;
  std::vector<TimelineFrame> timeline_;
  std::vector<TimelineTransition> transition_log_;
};

// One stage of the sweep: the module wanted and the parameters held until at
// least `seconds` have passed and the module has run `cycles` cycles (a jump:
// until it has handed over), or a stage timeout.
struct SweepStage {
  ModuleKind module = ModuleKind::standing;
  ParameterValues parameters{};
  float seconds = 0;
  int cycles = 0;
};

std::vector<SweepStage> sweep_stages(const MotionSet& set);

// Statistics of one module parameter over the module's examples.
struct ParameterRange {
  float min = 0, max = 0, median = 0, largest_magnitude = 0;  // largest_magnitude keeps its sign
};
std::optional<ParameterRange> parameter_range(const Module& module, Parameter p);

// Joint positions relative to a character frame.
void positions_in_frame(std::span<const Eigen::Affine3f> world, const CharacterFrame& frame,
                        std::vector<Eigen::Vector3f>& out);

}  // namespace penmime::metrics
