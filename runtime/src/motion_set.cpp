#include "penmime/motion_set.h"

#include <algorithm>
#include <cstdio>

namespace penmime {
namespace {

constexpr std::string_view kModuleNames[kModuleKindCount] = {
    "locomotion", "standing",  "jump",       "standing_jump", "turn_left",
    "turn_right", "step_left", "step_right", "step_back"};
constexpr std::string_view kParameterNames[kParameterCount] = {"speed",        "angle", "tilt",
                                                               "bend_stretch", "duck",  "height"};
constexpr std::string_view kKeyframeNames[kKeyframeKindCount] = {
    "left_down", "left_up", "right_down", "right_up", "takeoff", "landing"};

template <typename Enum, size_t N>
std::optional<Enum> parse_name(std::string_view name, const std::string_view (&names)[N]) {
  const auto it = std::find(std::begin(names), std::end(names), name);
  if (it == std::end(names)) return std::nullopt;
  return static_cast<Enum>(it - std::begin(names));
}

}  // namespace

std::string_view module_name(ModuleKind kind) {
  return kModuleNames[static_cast<int>(kind)];
}
std::string_view parameter_name(Parameter p) {
  return kParameterNames[static_cast<int>(p)];
}
std::string_view keyframe_name(KeyframeKind kind) {
  return kKeyframeNames[static_cast<int>(kind)];
}

std::optional<ModuleKind> parse_module(std::string_view name) {
  return parse_name<ModuleKind>(name, kModuleNames);
}
std::optional<Parameter> parse_parameter(std::string_view name) {
  return parse_name<Parameter>(name, kParameterNames);
}
std::optional<KeyframeKind> parse_keyframe(std::string_view name) {
  return parse_name<KeyframeKind>(name, kKeyframeNames);
}

const std::vector<Parameter>& module_parameters(ModuleKind kind) {
  using P = Parameter;
  static const std::vector<Parameter> table[kModuleKindCount] = {
      {P::speed, P::angle, P::tilt, P::bend_stretch, P::duck},  // locomotion
      {P::tilt, P::bend_stretch, P::duck},                      // standing
      {P::speed, P::height},                                    // jump
      {P::height},                                              // standing_jump
      {P::angle},
      {P::angle},  // turn_left, turn_right
      {P::angle},
      {P::angle},
      {P::angle}};  // step_left, step_right, step_back
  return table[static_cast<int>(kind)];
}

const Module* MotionSet::find(ModuleKind kind) const {
  for (const Module& m : modules)
    if (m.kind == kind) return &m;
  return nullptr;
}

std::vector<float> transposed(std::span<const float> m, size_t rows, size_t cols) {
  std::vector<float> out(m.size());
  for (size_t r = 0; r < rows; ++r)
    for (size_t c = 0; c < cols; ++c) out[c * rows + r] = m[r * cols + c];
  return out;
}

BlendRowLayout blend_row_layout(int joints, std::span<const JointRun> moving_translations) {
  BlendRowLayout out;
  out.pelvis_tangent = 3 * joints;
  out.pelvis_offset = 3 * ((joints + 4) / 4 * 4);
  out.translations = out.pelvis_offset + 3;
  int moving = 0;
  for (const JointRun& r : moving_translations) moving += r.count;
  out.floats = (out.translations + 3 * moving + 15) / 16 * 16;
  return out;
}

std::string config_range_problem(const InterfaceConfigField& field, double value) {
  const auto number = [](double v) {
    char text[32];
    std::snprintf(text, sizeof text, "%g", v);
    return std::string(text);
  };
  if (field.is_switch)
    return std::string(field.name) + ": " + number(value) + " is neither " + number(field.min) +
           " (off) nor " + number(field.max) + " (on)";
  return std::string(field.name) + ": " + number(value) + " is outside " + number(field.min) +
         " to " + number(field.max);
}

}  // namespace penmime
