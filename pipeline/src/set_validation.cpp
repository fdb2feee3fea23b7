#include "penmime/pipeline/set_validation.h"

#include <cmath>

#include "penmime/pipeline/keyframes.h"
#include "penmime/pipeline/leave_one_out.h"
#include "penmime/pipeline/set_assembly.h"
#include "penmime/pipeline/set_edits.h"

namespace penmime {
namespace {

void check_examples(MotionSetDb& set, Validation& v) {
  for (const ExampleRecord& e : set.examples()) {
    const std::vector<ClipKeyframe> keys = set.keyframes(e.id);
    // Standing has nothing to align: its examples may have no keyframes.
    if (keys.empty() && e.module != ModuleKind::standing)
      v.problems.push_back({e.name, double(e.first_frame),
                            "no keyframes; run `penmime set mark --auto` or mark them by hand"});
    for (const ClipKeyframe& k : keys)
      if (k.frame < e.first_frame || k.frame > e.last_frame)
        v.problems.push_back(
            {e.name, k.frame,
             std::string(keyframe_name(k.kind)) + " lies outside the example's frames"});
    const std::vector<ParameterRecord> stored = set.parameters(e.id);
    for (const ParameterRecord& p : stored)
      if (!std::isfinite(p.value))
        v.problems.push_back(
            {e.name, -1, std::string(parameter_name(p.name)) + " is not a number"});
  }
}

void check_sequences_of_modules(MotionSetDb& set, Validation& v) {
  const std::vector<ExampleRecord> examples = set.examples();
  for (ModuleKind kind : set.modules()) {
    std::vector<ExampleKeyframes> sequences;
    for (const ExampleRecord& e : examples)
      if (e.module == kind) sequences.push_back({e.name, set.keyframes(e.id)});
    if (sequences.empty()) continue;
    ModuleCheck check;
    check.module = kind;
    check.sequence = module_sequence(sequences);
    for (const SequenceProblem& p : check_sequences(sequences))
      v.problems.push_back(
          {p.example, p.frame, std::string(module_name(kind)) + " sequence: " + p.message});
    v.modules.push_back(check);
  }
}

// Blending needs an exportable set; its failures are problems too.
void check_blending(MotionSetDb& set, Validation& v) {
  MotionSet assembled;
  try {
    assembled = assemble_motion_set(set, 0);
  } catch (const SetEditError& e) {
    v.problems.push_back({"", -1, e.what()});
    return;
  }
  for (const Module& module : assembled.modules) {
    const std::vector<double> errors = leave_one_out_errors(
        module, assembled.skeleton, assembled.pelvis, assembled.facing_in_pelvis);
    for (ModuleCheck& check : v.modules)
      if (check.module == module.kind)
        for (size_t i = 0; i < errors.size(); ++i)
          check.leave_one_out.push_back({module.examples[i].name, errors[i]});
  }
}

}  // namespace

Validation validate_set(MotionSetDb& set) {
  Validation v;
  if (set.examples().empty()) v.problems.push_back({"", -1, "the set has no examples"});
  check_examples(set, v);
  check_sequences_of_modules(set, v);
  if (v.problems.empty()) check_blending(set, v);
  return v;
}

}  // namespace penmime
