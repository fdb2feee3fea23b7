#include "penmime/pipeline/set_assembly.h"

#include <algorithm>
#include <map>
#include <sstream>

#include "penmime/pipeline/asset.h"
#include "penmime/pipeline/blend_basis_fit.h"
#include "penmime/pipeline/example_checks.h"
#include "penmime/pipeline/keyframes.h"
#include "penmime/pipeline/leg_joints.h"
#include "penmime/pipeline/root_motion.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pose_blend.h"

namespace penmime {
namespace {

// Frames [first, last] of `clip` as a clip of their own.
Clip cut_clip(const Clip& clip, const std::string& name, int first, int last) {
  Clip out;
  out.name = name;
  out.skeleton = clip.skeleton;
  out.frame_time = clip.frame_time;
  out.root_parent = clip.root_parent;
  out.allocate(last - first + 1, clip.has_scales());
  const size_t joints = clip.joint_count(), begin = first * joints, end = (last + 1) * joints;
  std::copy(clip.rotations.begin() + begin, clip.rotations.begin() + end, out.rotations.begin());
  std::copy(clip.translations.begin() + begin, clip.translations.begin() + end,
            out.translations.begin());
  if (clip.has_scales())
    std::copy(clip.scales.begin() + begin, clip.scales.begin() + end, out.scales.begin());
  return out;
}

std::vector<ContactInterval> example_contacts(const std::vector<FootContact>& contacts,
                                              const ExampleRecord& e, double frame_time) {
  std::vector<ContactInterval> out;
  for (const FootContact& c : contacts) {
    const int first = std::max(c.first_frame, e.first_frame),
              last = std::min(c.last_frame, e.last_frame);
    if (first > last) continue;
    out.push_back({c.foot, float((first - e.first_frame) * frame_time),
                   float((last - e.first_frame) * frame_time)});
  }
  return out;
}

std::vector<float> parameter_vector(MotionSetDb& set, const ExampleRecord& e) {
  const std::vector<ParameterRecord> stored = set.parameters(e.id);
  std::vector<float> out;
  for (Parameter p : module_parameters(e.module)) {
    const auto it = std::find_if(stored.begin(), stored.end(),
                                 [&](const ParameterRecord& r) { return r.name == p; });
    if (it == stored.end())
      throw SetEditError("example '" + e.name + "' has no value for " +
                         std::string(parameter_name(p)) + "; run `penmime set analyze`");
    out.push_back(static_cast<float>(it->value));
  }
  return out;
}

}  // namespace

std::vector<int> exit_keyframes(const std::vector<KeyframeKind>& sequence) {
  std::vector<int> out;
  for (size_t k = 0; k < sequence.size(); ++k)
    if (sequence[k] == KeyframeKind::left_down || sequence[k] == KeyframeKind::right_down ||
        sequence[k] == KeyframeKind::landing)
      out.push_back(static_cast<int>(k));
  return out;
}

uint64_t set_content_hash(MotionSetDb& set) {
  std::ostringstream text;
  text.precision(9);
  text << set.name() << '\n';
  for (const ClipRecord& c : set.clips())
    text << "clip " << c.content_hash << ' ' << c.name << '\n';
  for (const ExampleRecord& e : set.examples()) {
    text << "example " << e.name << ' ' << module_name(e.module) << ' ' << e.clip_id << ' '
         << e.first_frame << ' ' << e.last_frame << '\n';
    for (const ClipKeyframe& k : set.keyframes(e.id))
      text << " key " << keyframe_name(k.kind) << ' ' << k.frame << '\n';
    for (const ParameterRecord& p : set.parameters(e.id))
      text << " param " << parameter_name(p.name) << ' ' << p.value << ' ' << p.manual << '\n';
  }
  const InterfaceConfig config = set.config();
  for (const InterfaceConfigField& f : kInterfaceConfigFields)
    text << "config " << f.name << ' ' << config.*f.member << '\n';
  const std::string s = text.str();
  return content_hash(s.data(), s.size());
}

MotionSet assemble_motion_set(MotionSetDb& set, int64_t build_time) {
  const std::vector<ExampleRecord> examples = set.examples();
  if (examples.empty())
    throw SetEditError(set.path() +
                       ": the set has no examples; add some with `penmime set add --module`");
  MotionSet out;
  out.skeleton = set.skeleton();
  try {
    out.legs = find_legs(out.skeleton);
  } catch (const std::runtime_error& e) {
    throw SetEditError(set.path() + ": " + e.what());
  }
  std::map<int64_t, Clip> clips;
  auto clip_of = [&](int64_t id) -> const Clip& {
    auto it = clips.find(id);
    if (it == clips.end()) it = clips.emplace(id, set.load_clip(id)).first;
    return it->second;
  };
  const RootMotion root = decompose_clip_root(clip_of(examples.front().clip_id));
  out.pelvis = root.pelvis;
  out.facing_in_pelvis = root.facing_in_pelvis;

  for (int kind = 0; kind < kModuleKindCount; ++kind) {
    Module module;
    module.kind = static_cast<ModuleKind>(kind);
    module.parameters = module_parameters(module.kind);
    std::vector<ExampleKeyframes> sequences;
    std::vector<std::vector<float>> points;
    for (const ExampleRecord& e : examples) {
      if (e.module != module.kind) continue;
      const Clip& clip = clip_of(e.clip_id);
      Example example;
      example.name = e.name;
      example.motion = cut_clip(clip, e.name, e.first_frame, e.last_frame);
      const std::vector<ClipKeyframe> keys = set.keyframes(e.id);
      for (const ClipKeyframe& k : keys)
        example.keyframes.push_back({k.kind, float((k.frame - e.first_frame) * clip.frame_time)});
      example.contacts = example_contacts(set.contacts(e.clip_id), e, clip.frame_time);
      example.parameters = parameter_vector(set, e);
      points.push_back(example.parameters);
      sequences.push_back({e.name, keys});
      module.examples.push_back(std::move(example));
    }
    if (module.examples.empty()) continue;
    if (const std::vector<SequenceProblem> problems = check_sequences(sequences); !problems.empty())
      throw SetEditError("example '" + problems.front().example + "' of module " +
                         std::string(module_name(module.kind)) + ": " + problems.front().message +
                         " (see `penmime set validate`)");
    module.keyframe_sequence = module_sequence(sequences);
    module.exit_keyframes = exit_keyframes(module.keyframe_sequence);
    if (const std::vector<SetProblem> many = check_example_count(module.kind, points.size());
        !many.empty())
      throw SetEditError(many.front().message);
    try {
      module.basis = fit_module_basis(module.kind, points);
    } catch (const std::invalid_argument& e) {
      throw SetEditError("module " + std::string(module_name(module.kind)) + ": " + e.what());
    }
    out.modules.push_back(std::move(module));
  }
  out.config = set.config();
  out.provenance.source_hash = set_content_hash(set);
  out.provenance.build_time = build_time;
  out.provenance.tool_version = "penmime " PENMIME_VERSION;
  out.provenance.set_name = set.name();
  prepare_blending(out);
  return out;
}

}  // namespace penmime
