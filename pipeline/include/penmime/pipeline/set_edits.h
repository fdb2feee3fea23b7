#pragma once
// The edits of a motion set that `penmime set ...`, `penmime build` and the
// editor share. Each one reads and checks all of its input first, then
// writes in a single transaction: it is applied whole or not at all.

#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "penmime/pipeline/in_place_travel.h"
#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/segmentation.h"
#include "penmime/pipeline/world_frame.h"

namespace penmime {

// A request the set cannot take (unknown example, overlapping range, a clip
// with another skeleton): one line for the user; nothing was changed.
class SetEditError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Called as work advances: `done` of `total` items, the current item's name.
using Progress = std::function<void(size_t done, size_t total, const std::string& item)>;

// How a clip becomes examples: one over the range, or gait cycles (segment_cycles).
enum class CycleSplit { none, every_cycle, middle_cycle };

struct AddRequest {
  std::vector<std::string> files;
  WorldFrameOptions world;               // --units / --up / --forward
  std::optional<std::string> clip;       // only this clip of each file
  std::optional<ModuleKind> module;      // also make examples of the module
  std::optional<FrameRange> range;       // the example's frames (default: the whole clip)
  CycleSplit cycles = CycleSplit::none;  // every cycle, or the one nearest the clip's middle
  std::optional<std::string> name;       // the example's name (one example only)
  RootMotionMode root_motion = RootMotionMode::automatic;  // in_place_travel.h
};

struct AddReport {
  std::vector<std::string> clips_added, clips_present;  // clip names
  std::vector<std::string> examples_added;              // example names
  std::string mesh_added;  // the file that gave the set its skinned mesh, or ""
  std::vector<std::string> warnings;
};

AddReport add_to_set(MotionSetDb& set, const AddRequest& request, const Progress& progress = {});

// An example of `module` over frames `range` of the clip `clip_id`, with its
// keyframes proposed from the clip's contacts and its parameters computed.
// Ranges of one clip within one module may share a boundary frame, not overlap.
void add_example(MotionSetDb& set, const std::string& name, ModuleKind module, int64_t clip_id,
                 const FrameRange& range);
// A new range for `example`: its keyframes inside it stay, its computed parameters follow.
void set_example_range(MotionSetDb& set, const std::string& example, const FrameRange& range);
// Another module for `example`: the module's parameters and keyframe sequence, proposed anew.
void set_example_module(MotionSetDb& set, const std::string& example, ModuleKind module);
void delete_example(MotionSetDb& set, const std::string& example);

// Replaces the keyframes of `example` (all examples when empty) with those
// proposed from its clip's contacts. Returns the examples marked.
std::vector<std::string> mark_keyframes_from_contacts(MotionSetDb& set,
                                                      const std::optional<std::string>& example);

// Sets the keyframes of one example by hand; they must be in order and inside its range.
void set_keyframes(MotionSetDb& set, const std::string& example,
                   const std::vector<ClipKeyframe>& keyframes);

struct AnalyzeReport {
  int clips = 0, examples = 0, examples_marked = 0;
  std::vector<std::string> warnings;
};

// Recomputes the contacts of every clip and the computed parameters of every
// example (manual values stay); proposes keyframes for examples without any.
AnalyzeReport analyze_set(MotionSetDb& set, const Progress& progress = {});

// A value the author types in: it wins over the computed one from now on.
void set_manual_parameter(MotionSetDb& set, const std::string& example, const std::string& name,
                          double value);
// Forgets the manual value; the next analysis computes it again.
void clear_manual_parameter(MotionSetDb& set, const std::string& example, const std::string& name);

void set_config_value(MotionSetDb& set, const std::string& key, double value);

// "a:b" (inclusive, a < b) as a FrameRange; throws SetEditError otherwise.
FrameRange parse_frame_range(const std::string& text);

}  // namespace penmime
