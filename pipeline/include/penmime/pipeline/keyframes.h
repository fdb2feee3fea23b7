#pragma once
// Keyframes proposed from foot contacts, and the check that every example of
// a module follows the module's keyframe sequence (DESIGN §4).

#include <string>
#include <vector>

#include "penmime/pipeline/clip_annotations.h"

namespace penmime {

// Keyframes of the example covering clip frames [first_frame, last_frame],
// sorted by frame (at one frame, downs before ups). A foot-down is the first frame of a
// contact, a foot-up the first frame after it: each marks the first frame of
// the new state, so a double support shorter than a frame still orders
// "right_down, left_up". Only events seen inside the range count:
// a contact already under way at first_frame gives no down (nor one starting
// at clip frame 0, where the landing was not recorded), and an up at
// last_frame belongs to the next example: a cycle cut at a foot-down closes
// with that down, and the other foot's up at the same frame opens the next.
// jump / standing_jump: the longest flight in the range (no foot down) gives
// `takeoff` at the last frame with a foot down before it and `landing` at the
// first frame with a foot down after it, and no foot keyframes at all: which
// foot leaves or lands first varies between takes and would break the shared
// sequence; the contacts still hold that detail for the foot constraints.
// locomotion / step_*: foot-downs only. A walk lifts one foot after the other
// lands (right_down, left_up, ...), a run before it (right_down, right_up, ...),
// so only the downs come in the same order in every example of a module that
// blends walks with runs; the ups stay in the contacts.
std::vector<ClipKeyframe> propose_keyframes(ModuleKind module,
                                            const std::vector<FootContact>& contacts,
                                            int first_frame, int last_frame);

struct ExampleKeyframes {
  std::string example;
  std::vector<ClipKeyframe> keyframes;  // sorted by frame
};

struct SequenceProblem {
  std::string example;
  double frame = 0;  // clip frame where the example departs from the sequence
  std::string message;
};

// The module's keyframe sequence: the most common kind sequence among the
// examples (ties go to the one seen first); empty without examples.
std::vector<KeyframeKind> module_sequence(const std::vector<ExampleKeyframes>& examples);

// One problem per example whose kinds differ from module_sequence(), at the
// first divergence: "expected right_up, found left_down at frame 57",
// "missing right_down after frame 80", "unexpected left_up at frame 91".
std::vector<SequenceProblem> check_sequences(const std::vector<ExampleKeyframes>& examples);

}  // namespace penmime
