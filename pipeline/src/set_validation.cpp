#include "penmime/pipeline/set_validation.h"

#include <cmath>
#include <cstdio>

#include "penmime/pipeline/example_checks.h"
#include "penmime/pipeline/keyframes.h"
#include "penmime/pipeline/leave_one_out.h"
#include "penmime/pipeline/set_assembly.h"
#include "penmime/pipeline/set_edits.h"

namespace penmime {
namespace {

// Whether any foot contact of the example's clip overlaps its frames.
bool has_contacts(MotionSetDb& set, const ExampleRecord& e) {
  for (const FootContact& c : set.contacts(e.clip_id))
    if (c.last_frame >= e.first_frame && c.first_frame <= e.last_frame) return true;
  return false;
}

// What to do about an example without keyframes: `set mark --auto` only
// helps when the clip has foot contacts to mark them from.
std::string no_keyframes(MotionSetDb& set, const ExampleRecord& e) {
  const std::string frames =
      "frames " + std::to_string(e.first_frame) + "-" + std::to_string(e.last_frame);
  if (has_contacts(set, e))
    return "no keyframes in " + frames + "; run `penmime set mark SET --auto --example " + e.name +
           "`";
  return "no keyframes, and no foot contact was detected in " + frames +
         ", so `set mark --auto` has nothing to mark them from: check the units and up axis "
         "(`penmime inspect FILE`; --units / --up on `set add`), or mark them by hand "
         "(`penmime set mark SET --example " +
         e.name + " --keyframes right_down:FRAME,...`)";
}

void check_examples(MotionSetDb& set, Validation& v) {
  for (const ExampleRecord& e : set.examples()) {
    const std::vector<ClipKeyframe> keys = set.keyframes(e.id);
    // Standing has nothing to align: its examples may have no keyframes.
    if (keys.empty() && e.module != ModuleKind::standing)
      v.problems.push_back({e.name, double(e.first_frame), no_keyframes(set, e)});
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

std::string problem_text(const SetProblem& p) {
  std::string s = p.example.empty() ? "" : p.example + ": ";
  if (p.frame >= 0) {
    char frame[32];
    std::snprintf(frame, sizeof frame, "frame %g: ", p.frame);
    s += frame;
  }
  return s + p.message;
}

Validation validate_set(MotionSetDb& set) {
  Validation v;
  if (set.examples().empty()) v.problems.push_back({"", -1, "the set has no examples"});
  check_examples(set, v);
  for (SetProblem& p : check_example_motion(set)) v.problems.push_back(std::move(p));
  check_sequences_of_modules(set, v);
  if (v.problems.empty()) check_blending(set, v);
  return v;
}

}  // namespace penmime
