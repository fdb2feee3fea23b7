#include "penmime/pipeline/example_checks.h"

#include <cmath>
#include <cstdio>
#include <map>
#include <numbers>

#include "penmime/blend_weights.h"
#include "penmime/pipeline/root_motion.h"

namespace penmime {
namespace {

constexpr double kDegrees = 180.0 / std::numbers::pi;

std::string number(const char* format, double value) {
  char text[32];
  std::snprintf(text, sizeof text, format, value);
  return text;
}

std::string frames(const ExampleRecord& e) {
  return "frames " + std::to_string(e.first_frame) + "-" + std::to_string(e.last_frame);
}

// How the example's root moves over its frames.
struct Travel {
  double speed = 0;      // m/s, chord over duration
  double turn = 0;       // degrees, summed frame by frame
  double turn_rate = 0;  // deg/s
};

Travel travel_of(const RootMotion& root, const ExampleRecord& e, double frame_time) {
  Travel t;
  const double duration = std::max(e.last_frame - e.first_frame, 1) * frame_time;
  const auto& a = root.frames[e.first_frame].frame;
  const auto& b = root.frames[e.last_frame].frame;
  t.speed = (b.ground_position - a.ground_position).norm() / duration;
  for (int f = e.first_frame; f < e.last_frame; ++f)
    t.turn += std::remainder(root.frames[f + 1].frame.yaw - root.frames[f].frame.yaw,
                             2 * std::numbers::pi) *
              kDegrees;
  t.turn_rate = t.turn / duration;
  return t;
}

std::optional<double> stored(MotionSetDb& set, const ExampleRecord& e, Parameter p) {
  for (const ParameterRecord& r : set.parameters(e.id))
    if (r.name == p) return r.value;
  return std::nullopt;
}

// The direction a step module's examples step in, degrees from the facing.
double step_direction(ModuleKind m) {
  return m == ModuleKind::step_left ? 90 : m == ModuleKind::step_right ? -90 : 180;
}

bool is_step(ModuleKind m) {
  return m == ModuleKind::step_left || m == ModuleKind::step_right || m == ModuleKind::step_back;
}

void check_motion(MotionSetDb& set, const ExampleRecord& e, const Travel& t,
                  std::vector<SetProblem>& out) {
  const std::string where = std::string(module_name(e.module)) + " example, " + frames(e) + ": ";
  const auto problem = [&](const std::string& text) {
    out.push_back({e.name, double(e.first_frame), where + text});
  };
  switch (e.module) {
    case ModuleKind::standing:
      if (t.speed > kStandingMaxSpeed)
        problem("moves at " + number("%.2f", t.speed) + " m/s (a standing example moves at most " +
                number("%.2f", kStandingMaxSpeed) +
                "); take frames where the figure stands still, such as an in-place clip "
                "(`penmime set add FILE --module standing`), or a --range without steps");
      if (std::abs(t.turn_rate) > kStandingMaxTurnRate)
        problem("turns at " + number("%.1f", t.turn_rate) +
                " deg/s (a standing example turns at most " + number("%.0f", kStandingMaxTurnRate) +
                "); take frames where the figure keeps its facing");
      break;
    case ModuleKind::locomotion:
      if (t.speed < kLocomotionMinSpeed)
        problem("travels at " + number("%.2f", t.speed) + " m/s (locomotion needs at least " +
                number("%.1f", kLocomotionMinSpeed) +
                "); an in-place clip gets its travel from its feet with "
                "`penmime set add FILE --root-motion from-feet`, a standing clip belongs to "
                "--module standing");
      break;
    case ModuleKind::turn_left:
    case ModuleKind::turn_right:
      if (std::abs(t.turn) < kTurnMinAngle)
        problem("turns by " + number("%.1f", t.turn) + " deg (a turn turns by at least " +
                number("%.0f", kTurnMinAngle) +
                "); give the frames of the whole turn with --range, or a clip that turns");
      break;
    default:
      if (is_step(e.module))
        if (const std::optional<double> angle = stored(set, e, Parameter::angle)) {
          const double off = std::abs(std::remainder(*angle - step_direction(e.module), 360.0));
          if (off > kStepMaxAngleOff)
            problem("steps at " + number("%.1f", *angle) + " deg from the facing, " +
                    number("%.0f", off) + " deg off the module's " +
                    number("%.0f", step_direction(e.module)) + " (at most " +
                    number("%.0f", kStepMaxAngleOff) +
                    " off); use a clip that steps that way, or put it in the module it steps "
                    "toward");
        }
  }
}

// A jump leaves the ground: some frame of it has neither foot in contact.
void check_flight(MotionSetDb& set, const ExampleRecord& e, std::vector<SetProblem>& out) {
  if (!is_jump(e.module)) return;
  const std::vector<FootContact> contacts = set.contacts(e.clip_id);
  for (int f = e.first_frame; f <= e.last_frame; ++f) {
    bool down = false;
    for (const FootContact& c : contacts) down = down || (f >= c.first_frame && f <= c.last_frame);
    if (!down) return;
  }
  out.push_back({e.name, double(e.first_frame),
                 std::string(module_name(e.module)) + " example, " + frames(e) +
                     ": a foot is on the ground in every frame (no flight phase); give frames "
                     "that include the take-off and the landing, or a clip that jumps"});
}

}  // namespace

std::vector<SetProblem> check_example_count(ModuleKind module, size_t count) {
  if (count <= static_cast<size_t>(kMaxBlendExamples)) return {};
  return {{"", -1,
           "module " + std::string(module_name(module)) + " has " + std::to_string(count) +
               " examples, the blend basis takes at most " + std::to_string(kMaxBlendExamples) +
               ": remove " + std::to_string(count - kMaxBlendExamples) +
               " of them, or add each clip's middle gait cycle only (`penmime set add FILE "
               "--cycles middle`, recipe \"segment\": \"cycle\") instead of every cycle"}};
}

std::vector<SetProblem> check_example_motion(MotionSetDb& set) {
  std::vector<SetProblem> out;
  const std::vector<ExampleRecord> examples = set.examples();
  std::map<int64_t, RootMotion> roots;
  std::map<int64_t, double> frame_times;
  std::map<ModuleKind, size_t> counts;
  for (const ExampleRecord& e : examples) {
    ++counts[e.module];
    if (!roots.count(e.clip_id)) {
      const Clip clip = set.load_clip(e.clip_id);
      roots.emplace(e.clip_id, decompose_clip_root(clip));
      frame_times[e.clip_id] = clip.frame_time;
    }
    const RootMotion& root = roots.at(e.clip_id);
    if (e.last_frame >= static_cast<int>(root.frames.size()) || e.first_frame < 0) continue;
    check_motion(set, e, travel_of(root, e, frame_times[e.clip_id]), out);
    check_flight(set, e, out);
  }
  for (size_t i = 0; i < examples.size(); ++i)
    for (size_t k = i + 1; k < examples.size(); ++k) {
      const ExampleRecord &a = examples[i], &b = examples[k];
      if (a.clip_id == b.clip_id && a.first_frame == b.first_frame && a.last_frame == b.last_frame)
        out.push_back({b.name, double(b.first_frame),
                       frames(b) + " of its clip are also example '" + a.name + "' (" +
                           std::string(module_name(a.module)) +
                           "): the same motion twice; build the set again without one of them"});
    }
  for (const auto& [module, count] : counts)
    for (SetProblem& p : check_example_count(module, count)) out.push_back(std::move(p));
  return out;
}

}  // namespace penmime
