#pragma once
// What a runtime package holds (DESIGN §5): the skeleton, the modules with
// their examples, the blending coefficients and the interface configuration.
// Immutable after loading; many figures share one MotionSet.

#include <Eigen/Geometry>
#include <array>
#include <cstdint>
#include <optional>
#include <span>
#include <string>
#include <string_view>
#include <vector>

#include "penmime/character_frame.h"
#include "penmime/clip.h"
#include "penmime/skeleton.h"

namespace penmime {

// The nine modules of DESIGN §4 (the paper's Table 2).
enum class ModuleKind : uint8_t {
  locomotion,
  standing,
  jump,
  standing_jump,
  turn_left,
  turn_right,
  step_left,
  step_right,
  step_back,
};
inline constexpr int kModuleKindCount = 9;

// Example parameters (DESIGN §4). `angle` is the turning rate for locomotion
// (degrees per second) and the turn / step direction angle (degrees) otherwise.
enum class Parameter : uint8_t { speed, angle, tilt, bend_stretch, duck, height };
inline constexpr int kParameterCount = 6;

// Parameter values indexed by Parameter (DESIGN §4 units: m/s, degrees or
// degrees per second, degrees, degrees, metres, metres). A module reads the
// ones it blends over and the posture layer the rest of tilt/bend_stretch/duck.
using ParameterValues = std::array<float, kParameterCount>;

enum class KeyframeKind : uint8_t { left_down, left_up, right_down, right_up, takeoff, landing };
inline constexpr int kKeyframeKindCount = 6;

enum class Foot : uint8_t { left, right };

std::string_view module_name(ModuleKind kind);
std::string_view parameter_name(Parameter p);
std::string_view keyframe_name(KeyframeKind kind);
std::optional<ModuleKind> parse_module(std::string_view name);
std::optional<Parameter> parse_parameter(std::string_view name);
std::optional<KeyframeKind> parse_keyframe(std::string_view name);
// jump and standing_jump: one flight, steered by nothing after take-off.
inline bool is_jump(ModuleKind kind) {
  return kind == ModuleKind::jump || kind == ModuleKind::standing_jump;
}
// The parameters a module's examples are blended over (DESIGN §4 table).
const std::vector<Parameter>& module_parameters(ModuleKind kind);

// A foot is on the ground from `start` to `end` (seconds from the example's first frame).
struct ContactInterval {
  Foot foot = Foot::left;
  float start = 0, end = 0;
};

struct Keyframe {
  KeyframeKind kind = KeyframeKind::left_down;
  float time = 0;  // seconds from the example's first frame
};

struct Example {
  std::string name;
  Clip motion;  // the example's frames only, DESIGN §2 world frame
  std::vector<Keyframe> keyframes;
  std::vector<ContactInterval> contacts;
  std::vector<float> parameters;  // one value per module parameter, in module_parameters() order
};

// Cardinal radial basis (DESIGN §6): for a normalised parameter vector q,
// w_i(q) = sum_k linear(i,k) * [q;1]_k + sum_j radial(i,j) * B(|q - point_j| / radius_j),
// with B the cubic B-spline of support 2. Fitted offline (pipeline), evaluated at run time.
struct BlendBasis {
  int dims = 0;
  int examples = 0;
  std::vector<float> offset, scale;  // q_k = (p_k - offset_k) * scale_k
  std::vector<float> radius;         // examples
  // Example-minor, so that a term is computed for all examples at once (a
  // package stores these three the other way round, example-major):
  std::vector<float> points;  // points[k * examples + j]: example j's normalised q_k
  std::vector<float> linear;  // linear[k * examples + i]: w_i's term in q_k; k = dims the constant
  std::vector<float> radial;  // radial[j * examples + i]: w_i's term in example j's radial function
};
// The rows x cols row-major matrix m, transposed (cols x rows).
std::vector<float> transposed(std::span<const float> m, size_t rows, size_t cols);

// A module's examples as the blend reads them (pose_blend.h), derived from
// them by make_blend_tracks() (a package carries them): per joint a reference orientation and each
// example's rotations as log maps about it (half-angle times axis), and each
// example's root per frame. Most joints' translations never change (a BVH
// animates the root's only): the blend sums only the others.
struct JointRun {
  int first = 0, count = 0;  // joints first .. first + count - 1
};

// An example's root over one segment of its cycle (timewarp.h: knot s to
// knot s + 1) at its own pace: its steps summed in its character frame over
// the segment's duration (x, z m/s), its yaw change over it (rad/s), and the
// duration (seconds). root_correction.h finds the blend's from these.
struct SegmentRoot {
  Eigen::Vector2f velocity = Eigen::Vector2f::Zero();
  float yaw_rate = 0, duration = 0;
};

// One frame of an example as an update reads it, besides its blend row:
// derived from the root samples and the contacts (derive_example_frames).
struct ExampleFrame {
  // The root's path: its ground position (world x, z), its facing (sin, cos
  // of the yaw) and its yaw, counted on from the first frame's without
  // wrapping, so that the yaw between two times is a difference.
  Eigen::Vector2f ground_position = Eigen::Vector2f::Zero();
  Eigen::Vector2f facing = Eigen::Vector2f::UnitY();
  float yaw = 0;
  // Per foot: in contact at the frame's time, give or take half a frame.
  std::array<bool, 2> down{};
};

// Where an example frame's blend inputs sit in its row of floats
// (BlendTracks::rows), so that an update adds a frame to the blend in one
// loop: the joints' tangents (three floats each, joint-major), the pelvis's,
// zeros to a multiple of four tangents (finish_blend takes four at a time),
// the pelvis offset, the moving joints' translations in the order of their
// runs, zeros to a multiple of 16 floats.
struct BlendRowLayout {
  int pelvis_tangent = 0, pelvis_offset = 0, translations = 0, floats = 0;
  bool operator==(const BlendRowLayout&) const = default;
};
BlendRowLayout blend_row_layout(int joints, std::span<const JointRun> moving_translations);

struct BlendTracks {
  std::vector<Eigen::Quaternionf> reference;       // per joint
  std::vector<JointRun> moving_translations;       // the joints whose translation changes
  std::vector<Eigen::Vector3f> fixed_translation;  // per joint; zero for the moving ones
  std::vector<std::vector<RootSample>> roots;      // per example: frame_count
  BlendRowLayout layout;
  // Per example: frame_count rows. Their joint tangents (log maps about
  // `reference`) come with the tracks; the rest, like everything below, is
  // derived from `roots`, the contacts and the clips by derive_example_frames
  // (a package does not carry them).
  std::vector<std::vector<float>> rows;
  Eigen::Quaternionf pelvis_reference = Eigen::Quaternionf::Identity();  // in the character frame
  std::vector<std::vector<ExampleFrame>> frames;                         // per example: frame_count
  std::vector<std::vector<SegmentRoot>> segment_root;                    // per example, per segment
  float fastest_speed = 0;  // m/s: the fastest example's own mean speed over its cycle
};

struct Module {
  ModuleKind kind = ModuleKind::locomotion;
  std::vector<Parameter> parameters;
  std::vector<KeyframeKind> keyframe_sequence;  // shared by every example
  std::vector<int> exit_keyframes;  // indices into the sequence where a transition may start
  std::vector<Example> examples;
  BlendBasis basis;
  BlendTracks blend_tracks;
};

// Pen interface configuration (DESIGN §7): gains, thresholds and filters.
struct InterfaceConfig {
  float filter_alpha = 0.1f;      // Eq. 1 of the paper
  float responsive_alpha = 0.5f;  // the responsive pressure filter
  float speed_gain = 0.02f;       // figure m/s per pen mm/s
  float move_threshold = 10.0f;   // pen mm/s below which the figure stands
  float jump_threshold = 0.05f;   // high-passed pressure (its peak over a press) that makes a jump
  float jump_gain = 0.4f;         // metres of jump height per unit of the press's peak pressure
  float jump_max_press = 0.5f;    // s: a press held longer is a duck, never a jump
  float duck_gain = 0.4f;         // metres of pelvis drop at full pressure
  float tilt_gain = 1.0f;         // lean degrees per pen tilt degree
  float turn_angle_threshold = 120.0f;  // degrees between facing and pen that turn a walk around
  float turn_gain = 2.0f;  // locomotion turning rate, deg/s per degree between facing and pen
  // Turn in place: a forward motion of at most this many mm (at any speed)
  // followed within turn_flick_window seconds by a sideways one.
  float turn_flick_distance = 15.0f;
  float turn_flick_window = 0.6f;
  // 1: ignore the small tilt and light pressure new users make unawares
  // (intent_filter.h); 0: off, as the paper.
  float intent_filter = 0;
};

struct InterfaceConfigField {
  std::string_view name;
  float InterfaceConfig::*member;
  // The values it may take: beyond them the filters diverge or the figure's
  // parameters leave any range the examples could cover.
  float min, max;
  bool is_switch = false;  // only min (off) or max (on)
  // Compared as the float the field holds: 0.001 is the documented minimum
  // of a field whose min is 0.001f (a little above the double 0.001).
  bool allows(double v) const {
    const float f = static_cast<float>(v);
    if (is_switch) return f == min || f == max;
    return f >= min && f <= max;  // false for NaN
  }
};
// Every InterfaceConfig field by name: the database's config table, recipes
// and the package's config section all use these names and ranges.
inline constexpr InterfaceConfigField kInterfaceConfigFields[] = {
    {"filter_alpha", &InterfaceConfig::filter_alpha, 0.001f, 1},
    {"responsive_alpha", &InterfaceConfig::responsive_alpha, 0.001f, 1},
    {"speed_gain", &InterfaceConfig::speed_gain, 0, 1},
    {"move_threshold", &InterfaceConfig::move_threshold, 0, 1000},
    {"jump_threshold", &InterfaceConfig::jump_threshold, 0, 1},
    {"jump_gain", &InterfaceConfig::jump_gain, 0, 100},
    {"duck_gain", &InterfaceConfig::duck_gain, 0, 10},
    {"tilt_gain", &InterfaceConfig::tilt_gain, 0, 10},
    {"turn_angle_threshold", &InterfaceConfig::turn_angle_threshold, 0, 180},
    {"turn_gain", &InterfaceConfig::turn_gain, 0, 100},
    {"jump_max_press", &InterfaceConfig::jump_max_press, 0.05f, 5},
    {"turn_flick_distance", &InterfaceConfig::turn_flick_distance, 0, 100},
    {"turn_flick_window", &InterfaceConfig::turn_flick_window, 0, 5},
    {"intent_filter", &InterfaceConfig::intent_filter, 0, 1, true},
};
// "name: v is outside min to max", for a value a field does not allow.
std::string config_range_problem(const InterfaceConfigField& field, double value);

struct Provenance {
  uint64_t source_hash = 0;  // content hash of the motion-set database's data
  int64_t build_time = 0;    // seconds since 1970 (SOURCE_DATE_EPOCH when set)
  std::string tool_version;
  std::string set_name;
};

// The feet, for contacts and IK: each leg's hip, knee, ankle and toe joints.
struct Leg {
  int hip = -1, knee = -1, ankle = -1, toe = -1;
};

struct MotionSet {
  Skeleton skeleton;
  int pelvis = 0;
  Eigen::Vector3f facing_in_pelvis = Eigen::Vector3f::UnitZ();
  std::array<Leg, 2> legs;  // indexed by Foot
  std::vector<Module> modules;
  InterfaceConfig config;
  Provenance provenance;

  const Module* find(ModuleKind kind) const;
};

}  // namespace penmime
