#include "penmime/pipeline/set_edits.h"

#include <algorithm>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <memory>
#include <nlohmann/json.hpp>

#include "penmime/input_limits.h"
#include "penmime/name_rules.h"
#include "penmime/pipeline/example_parameters.h"
#include "penmime/pipeline/foot_contacts.h"
#include "penmime/pipeline/import.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/keyframes.h"
#include "penmime/pipeline/leg_joints.h"
#include "penmime/pipeline/set_history.h"
#include "penmime/pipeline/set_integrity.h"
#include "penmime/pipeline/skinned_mesh.h"

namespace penmime {
namespace {

std::string hex(uint64_t value) {
  char text[17];
  std::snprintf(text, sizeof text, "%016llx", static_cast<unsigned long long>(value));
  return text;
}

std::string world_frame_json(const WorldFrame& frame) {
  return nlohmann::ordered_json{{"units", frame.units},
                                {"metres_per_unit", frame.metres_per_unit},
                                {"units_reason", frame.units_reason},
                                {"up", axis_name(frame.up)},
                                {"forward", axis_name(frame.forward)},
                                {"axes_reason", frame.axes_reason},
                                {"standing_height_m", frame.standing_height_m}}
      .dump();
}

// A clip read from a file, normalised, with what the set needs to store it.
struct ImportedClip {
  Clip clip;
  std::string source_path, content_hash, world_frame;
  std::optional<int64_t> id;                // set when the set already holds it
  std::shared_ptr<const SkinnedMesh> mesh;  // its file's skinned mesh, if any
};

std::vector<ImportedClip> import_clips(const AddRequest& request, const Progress& progress) {
  std::vector<ImportedClip> out;
  for (size_t i = 0; i < request.files.size(); ++i) {
    const std::string& path = request.files[i];
    if (progress) progress(i, request.files.size(), path);
    Asset asset = import_file(path);
    const WorldFrame frame = detect_world_frame(asset, request.world);
    apply_world_frame(asset, frame);
    std::shared_ptr<const SkinnedMesh> mesh;
    if (std::optional<SkinnedMesh> m = skinned_mesh(asset))
      mesh = std::make_shared<const SkinnedMesh>(std::move(*m));
    bool found = false;
    for (Clip& clip : asset.clips) {
      if (request.clip && clip.name != *request.clip) continue;
      found = true;
      out.push_back(
          {std::move(clip), path, hex(asset.content_hash), world_frame_json(frame), {}, mesh});
    }
    if (!found) {
      std::string names;
      for (const Clip& c : asset.clips) names += (names.empty() ? "" : ", ") + c.name;
      throw SetEditError(path + ": no clip named '" + *request.clip + "' (it has: " + names + ")");
    }
  }
  if (progress) progress(request.files.size(), request.files.size(), "");
  return out;
}

// A module whose examples travel: an in-place clip of it needs its travel.
bool travels(std::optional<ModuleKind> m) {
  return m && *m != ModuleKind::standing && *m != ModuleKind::standing_jump &&
         *m != ModuleKind::turn_left && *m != ModuleKind::turn_right;
}

std::string speed_text(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.2f m/s", v);
  return text;
}

// RootMotionMode applied to a newly imported clip; its contacts follow.
void give_travel(const AddRequest& request, ImportedClip& c, const std::array<Leg, 2>& legs,
                 std::vector<FootContact>& contacts, std::vector<std::string>& warnings) {
  if (request.root_motion == RootMotionMode::keep) return;
  // An in-place stance slides back at walking speed: contacts by height alone.
  ContactThresholds by_height;
  by_height.on_speed = by_height.off_speed = INFINITY;
  const std::vector<FootContact> stances = detect_foot_contacts(c.clip, legs, by_height);
  const InPlaceMeasure m = measure_in_place(c.clip, stances, legs);
  const bool automatic = request.root_motion == RootMotionMode::automatic;
  if (automatic && !(travels(request.module) && m.in_place())) return;
  const double added = add_travel_from_feet(c.clip, stances, legs);
  contacts = detect_foot_contacts(c.clip, legs);
  if (automatic)
    warnings.push_back("clip '" + c.clip.name + "' walks in place (root " +
                       speed_text(m.root_speed) + ", planted feet sliding at " +
                       speed_text(m.foot_speed) + "): its travel now comes from the feet (" +
                       speed_text(added) + "); `--root-motion keep` leaves it in place");
}

std::optional<std::array<Leg, 2>> legs_of(const Skeleton& skeleton, std::string* why) {
  try {
    return find_legs(skeleton);
  } catch (const std::runtime_error& e) {
    if (why) *why = e.what();
    return std::nullopt;
  }
}

// Joints whose translation moves during the clip: their rest offset says nothing.
std::vector<bool> animated_translation(const Clip& clip) {
  std::vector<bool> out(clip.joint_count(), false);
  for (int f = 0; f < clip.frame_count; ++f)
    for (int j = 0; j < clip.joint_count(); ++j)
      if ((clip.translation(f, j) - clip.skeleton.rest_offsets[j]).norm() > 1e-4f) out[j] = true;
  return out;
}

bool overlaps(int a_first, int a_last, int b_first, int b_last) {
  return a_first < b_last && b_first < a_last;  // sharing a boundary frame is not overlapping
}

// The ranges of the examples to make from one clip.
std::vector<FrameRange> example_ranges(const AddRequest& request, const ImportedClip& c,
                                       const std::vector<FootContact>& contacts) {
  const int last = c.clip.frame_count - 1;
  if (request.cycles != CycleSplit::none) {
    // Cut at the right foot, as DESIGN §4's sequence starts; any foot when it never cycles.
    std::vector<FrameRange> cycles = segment_cycles(contacts, Foot::right);
    if (cycles.empty()) cycles = segment_cycles(contacts);
    if (cycles.empty())
      throw SetEditError(c.source_path + ": clip '" + c.clip.name +
                         "' has no complete gait cycle (from a foot-down to the same foot's next)");
    if (request.cycles == CycleSplit::every_cycle) return cycles;
    // The middle of a take is its steadiest gait: away from starting and stopping.
    const int middle = last / 2;
    auto distance = [&](const FrameRange& r) { return std::abs((r.first + r.last) / 2 - middle); };
    return {*std::min_element(
        cycles.begin(), cycles.end(),
        [&](const FrameRange& a, const FrameRange& b) { return distance(a) < distance(b); })};
  }
  const FrameRange range = request.range.value_or(FrameRange{0, last});
  if (range.last > last)
    throw SetEditError(c.source_path + ": range " + std::to_string(range.first) + ":" +
                       std::to_string(range.last) + " is past the last frame of clip '" +
                       c.clip.name + "' (" + std::to_string(last) + ")");
  return {range};
}

std::string example_name(const AddRequest& request, const std::string& clip, const FrameRange& r,
                         size_t index, size_t count, bool whole_clip) {
  if (request.name)
    return count == 1 ? *request.name : *request.name + "_" + std::to_string(index + 1);
  if (count > 1) return clip + "_cycle" + std::to_string(index + 1);
  if (whole_clip) return clip;
  return clip + "@" + std::to_string(r.first) + "-" + std::to_string(r.last);
}

void store_computed_parameters(MotionSetDb& set, int64_t example_id, const Clip& clip,
                               ModuleKind module, int first, int last) {
  std::vector<std::pair<Parameter, double>> values;
  try {
    values = compute_parameters(clip, module, first, last);
  } catch (const std::runtime_error& e) {  // a skeleton without legs, say: the input's fault
    throw SetEditError("clip '" + clip.name + "': " + e.what());
  }
  for (const auto& [parameter, value] : values)
    set.set_parameter(example_id, parameter, value, false);
}

std::string number_text(double value) {
  char text[32];
  std::snprintf(text, sizeof text, "%g", value);
  return text;
}

ExampleRecord existing_example(MotionSetDb& set, const std::string& name) {
  const std::optional<ExampleRecord> e = set.find_example(name);
  if (!e) throw SetEditError("no example named '" + name + "' in " + set.path());
  return *e;
}

std::string range_text(int first, int last) {
  return std::to_string(first) + ":" + std::to_string(last);
}

// The range rule of add_to_set, for an example `except` (0: a new one) that
// would cover `first`..`last` of the clip in `module`.
void check_example_range(MotionSetDb& set, int64_t clip_id, ModuleKind module, int first, int last,
                         int64_t except) {
  if (first < 0 || last <= first)
    throw SetEditError("range " + range_text(first, last) + ": the first frame must come first");
  const std::vector<ClipRecord> clips = set.clips();
  const auto clip = std::find_if(clips.begin(), clips.end(),
                                 [&](const ClipRecord& c) { return c.id == clip_id; });
  if (clip == clips.end()) throw SetEditError("no clip with id " + std::to_string(clip_id));
  if (last >= clip->frame_count)
    throw SetEditError("range " + range_text(first, last) + " is past the last frame of clip '" +
                       clip->name + "' (" + std::to_string(clip->frame_count - 1) + ")");
  for (const ExampleRecord& e : set.examples())
    if (e.id != except && e.clip_id == clip_id && e.module == module &&
        overlaps(e.first_frame, e.last_frame, first, last))
      throw SetEditError("range " + range_text(first, last) + " overlaps example '" + e.name +
                         "' of module " + std::string(module_name(e.module)));
}

// "import walk.bvh", "import 3 files": the history's name of an import.
std::string import_step_name(const AddRequest& request) {
  return "import " + (request.files.size() == 1 ? request.files.front()
                                                : std::to_string(request.files.size()) + " files");
}

}  // namespace

void add_example(MotionSetDb& set, const std::string& name, ModuleKind module, int64_t clip_id,
                 const FrameRange& range) {
  if (const std::string problem = name_problem(name); !problem.empty())
    throw SetEditError("an example's name " + problem);
  if (set.find_example(name)) throw SetEditError("an example named '" + name + "' already exists");
  check_example_range(set, clip_id, module, range.first, range.last, 0);
  const Clip clip = set.load_clip(clip_id);
  HistoryTransaction transaction(set, "add example " + name);
  const int64_t id = set.insert_example(name, module, clip_id, range.first, range.last);
  set.replace_keyframes(id,
                        propose_keyframes(module, set.contacts(clip_id), range.first, range.last));
  store_computed_parameters(set, id, clip, module, range.first, range.last);
  transaction.commit();
}

void set_example_range(MotionSetDb& set, const std::string& example, const FrameRange& range) {
  ExampleRecord e = existing_example(set, example);
  check_example_range(set, e.clip_id, e.module, range.first, range.last, e.id);
  const Clip clip = set.load_clip(e.clip_id);
  // Keyframes the author placed stay where they are, unless the range no longer holds them.
  std::vector<ClipKeyframe> keyframes = set.keyframes(e.id);
  std::erase_if(keyframes, [&](const ClipKeyframe& k) {
    return k.frame < range.first || k.frame > range.last;
  });
  e.first_frame = range.first, e.last_frame = range.last;
  HistoryTransaction transaction(set, "range of " + example);
  set.update_example(e);
  set.replace_keyframes(e.id, keyframes);
  store_computed_parameters(set, e.id, clip, e.module, e.first_frame, e.last_frame);
  transaction.commit();
}

void set_example_module(MotionSetDb& set, const std::string& example, ModuleKind module) {
  ExampleRecord e = existing_example(set, example);
  check_example_range(set, e.clip_id, module, e.first_frame, e.last_frame, e.id);
  const Clip clip = set.load_clip(e.clip_id);
  e.module = module;
  const std::vector<Parameter>& kept = module_parameters(module);
  HistoryTransaction transaction(set, "module of " + example);
  set.update_example(e);
  // Another module has other parameters and another keyframe sequence.
  for (const ParameterRecord& p : set.parameters(e.id))
    if (std::find(kept.begin(), kept.end(), p.name) == kept.end())
      set.delete_parameter(e.id, p.name);
  set.replace_keyframes(
      e.id, propose_keyframes(module, set.contacts(e.clip_id), e.first_frame, e.last_frame));
  store_computed_parameters(set, e.id, clip, module, e.first_frame, e.last_frame);
  transaction.commit();
}

void delete_example(MotionSetDb& set, const std::string& example) {
  const ExampleRecord e = existing_example(set, example);
  HistoryTransaction transaction(set, "delete " + example);
  set.delete_example(e.id);
  transaction.commit();
}

FrameRange parse_frame_range(const std::string& text) {
  FrameRange r;
  const size_t colon = text.find(':');
  auto number = [](std::string_view s, int& out) {
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), out);
    return ec == std::errc() && end == s.data() + s.size() && out >= 0;
  };
  if (colon == std::string::npos || !number(std::string_view(text).substr(0, colon), r.first) ||
      !number(std::string_view(text).substr(colon + 1), r.last) || r.last <= r.first)
    throw SetEditError("range '" + text + "': expected FIRST:LAST frames with FIRST < LAST");
  return r;
}

AddReport add_to_set(MotionSetDb& set, const AddRequest& request, const Progress& progress) {
  if (request.range && request.cycles != CycleSplit::none)
    throw SetEditError("give either a frame range or cycles, not both");
  if ((request.range || request.cycles != CycleSplit::none || request.name) && !request.module)
    throw SetEditError("a range, cycles or an example name need --module");
  std::vector<ImportedClip> imported = import_clips(request, progress);

  // Check everything before writing anything.
  Skeleton reference = set.skeleton();
  if (reference.names.empty() && !imported.empty()) reference = imported.front().clip.skeleton;
  std::string no_legs;
  const std::optional<std::array<Leg, 2>> legs = legs_of(reference, &no_legs);
  AddReport report;
  if (!legs) report.warnings.push_back("no foot contacts: " + no_legs);
  std::vector<ExampleRecord> examples = set.examples();
  struct PlannedExample {
    size_t clip;
    std::string name;
    FrameRange range;
  };
  std::vector<PlannedExample> planned;
  std::vector<std::vector<FootContact>> contacts(imported.size());
  for (size_t i = 0; i < imported.size(); ++i) {
    ImportedClip& c = imported[i];
    const std::string difference =
        skeleton_difference(reference, c.clip.skeleton, animated_translation(c.clip));
    if (!difference.empty())
      throw SetEditError(c.source_path + ": clip '" + c.clip.name +
                         "' has another skeleton than the set: " + difference);
    if (const std::string problem = name_problem(c.clip.name); !problem.empty())
      throw ImportError(c.source_path + ": the clip's name " + problem);
    if (const std::optional<ClipRecord> r = set.find_clip(c.content_hash, c.clip.name))
      c.id = r->id;
    if (legs) contacts[i] = c.id ? set.contacts(*c.id) : detect_foot_contacts(c.clip, *legs);
    if (legs && !c.id) give_travel(request, c, *legs, contacts[i], report.warnings);
    if (!request.module) continue;
    const std::vector<FrameRange> ranges = example_ranges(request, c, contacts[i]);
    for (size_t k = 0; k < ranges.size(); ++k) {
      const FrameRange& r = ranges[k];
      // The schema's CHECK would refuse it later, in SQLite's words.
      if (r.last <= r.first)
        throw SetEditError(c.source_path + ": clip '" + c.clip.name + "' has " +
                           std::to_string(c.clip.frame_count) +
                           " frame(s); an example needs at least 2");
      const bool whole = r.first == 0 && r.last == c.clip.frame_count - 1;
      const std::string name = example_name(request, c.clip.name, r, k, ranges.size(), whole);
      if (const std::string problem = name_problem(name); !problem.empty())
        throw SetEditError("an example's name " + problem);
      for (const ExampleRecord& e : examples) {
        if (e.name == name) throw SetEditError("an example named '" + name + "' already exists");
        if (c.id && e.clip_id == *c.id && e.module == *request.module &&
            overlaps(e.first_frame, e.last_frame, r.first, r.last))
          throw SetEditError("frames " + std::to_string(r.first) + ":" + std::to_string(r.last) +
                             " of clip '" + c.clip.name + "' overlap example '" + e.name +
                             "' of module " + std::string(module_name(e.module)));
      }
      for (const PlannedExample& p : planned)
        if (p.name == name) throw SetEditError("two new examples would be named '" + name + "'");
      planned.push_back({i, name, r});
    }
  }

  HistoryTransaction transaction(set, import_step_name(request));
  for (size_t i = 0; i < imported.size(); ++i) {
    ImportedClip& c = imported[i];
    if (c.id) {
      report.clips_present.push_back(c.clip.name);
      continue;
    }
    c.id = set.insert_clip(c.clip, c.source_path, c.content_hash, c.world_frame);
    set.replace_contacts(*c.id, contacts[i]);
    report.clips_added.push_back(c.clip.name);
  }
  // The first file with a skin gives the set its mesh (every clip here has the set's skeleton).
  if (set.mesh_source_hash().empty()) {
    const auto skinned = std::find_if(imported.begin(), imported.end(),
                                      [](const ImportedClip& c) { return c.mesh != nullptr; });
    if (skinned != imported.end()) {
      set.insert_mesh(*skinned->mesh, skinned->source_path, skinned->content_hash);
      report.mesh_added = skinned->source_path;
    }
  }
  for (const PlannedExample& p : planned) {
    const ImportedClip& c = imported[p.clip];
    const int64_t id =
        set.insert_example(p.name, *request.module, *c.id, p.range.first, p.range.last);
    set.replace_keyframes(
        id, propose_keyframes(*request.module, contacts[p.clip], p.range.first, p.range.last));
    store_computed_parameters(set, id, c.clip, *request.module, p.range.first, p.range.last);
    report.examples_added.push_back(p.name);
  }
  transaction.commit();
  return report;
}

std::vector<std::string> mark_keyframes_from_contacts(MotionSetDb& set,
                                                      const std::optional<std::string>& example) {
  std::vector<ExampleRecord> targets =
      example ? std::vector<ExampleRecord>{existing_example(set, *example)} : set.examples();
  HistoryTransaction transaction(set, "auto-mark " + example.value_or("all examples"));
  std::vector<std::string> marked;
  for (const ExampleRecord& e : targets) {
    set.replace_keyframes(
        e.id, propose_keyframes(e.module, set.contacts(e.clip_id), e.first_frame, e.last_frame));
    marked.push_back(e.name);
  }
  transaction.commit();
  return marked;
}

void set_keyframes(MotionSetDb& set, const std::string& example,
                   const std::vector<ClipKeyframe>& keyframes) {
  const ExampleRecord e = existing_example(set, example);
  for (size_t k = 0; k < keyframes.size(); ++k) {
    const double f = keyframes[k].frame;
    if (f < e.first_frame || f > e.last_frame)
      throw SetEditError("keyframe at frame " + std::to_string(f) + " is outside example '" +
                         example + "' (frames " + std::to_string(e.first_frame) + ":" +
                         std::to_string(e.last_frame) + ")");
    if (k > 0 && f <= keyframes[k - 1].frame)
      throw SetEditError("keyframes of '" + example + "' must be in increasing frame order");
  }
  HistoryTransaction transaction(set, "keyframes of " + example);
  set.replace_keyframes(e.id, keyframes);
  transaction.commit();
}

AnalyzeReport analyze_set(MotionSetDb& set, const Progress& progress) {
  AnalyzeReport report;
  std::string no_legs;
  const std::optional<std::array<Leg, 2>> legs = legs_of(set.skeleton(), &no_legs);
  if (!legs) report.warnings.push_back("no foot contacts: " + no_legs);
  const std::vector<ClipRecord> clips = set.clips();
  const std::vector<ExampleRecord> examples = set.examples();
  // Computed before the transaction so that the write lock is held only briefly.
  std::vector<std::vector<FootContact>> contacts(clips.size());
  std::vector<std::vector<std::pair<Parameter, double>>> parameters(examples.size());
  for (size_t i = 0; i < clips.size(); ++i) {
    if (progress) progress(i, clips.size(), clips[i].name);
    const Clip clip = set.load_clip(clips[i].id);
    if (legs) contacts[i] = detect_foot_contacts(clip, *legs);
    for (size_t k = 0; k < examples.size(); ++k)
      if (examples[k].clip_id == clips[i].id)
        parameters[k] = compute_parameters(clip, examples[k].module, examples[k].first_frame,
                                           examples[k].last_frame);
  }
  if (progress) progress(clips.size(), clips.size(), "");
  HistoryTransaction transaction(set, "analyze");
  for (size_t i = 0; i < clips.size(); ++i) set.replace_contacts(clips[i].id, contacts[i]);
  for (size_t k = 0; k < examples.size(); ++k) {
    const ExampleRecord& e = examples[k];
    for (const auto& [parameter, value] : parameters[k])
      set.set_parameter(e.id, parameter, value, false);
    if (set.keyframes(e.id).empty()) {
      const size_t clip = std::find_if(clips.begin(), clips.end(),
                                       [&](const ClipRecord& c) { return c.id == e.clip_id; }) -
                          clips.begin();
      set.replace_keyframes(
          e.id, propose_keyframes(e.module, contacts[clip], e.first_frame, e.last_frame));
      ++report.examples_marked;
    }
  }
  transaction.commit();
  report.clips = static_cast<int>(clips.size());
  report.examples = static_cast<int>(examples.size());
  return report;
}

namespace {

Parameter module_parameter(const ExampleRecord& e, const std::string& name) {
  const std::optional<Parameter> p = parse_parameter(name);
  const std::vector<Parameter>& allowed = module_parameters(e.module);
  if (!p || std::find(allowed.begin(), allowed.end(), *p) == allowed.end()) {
    std::string names;
    for (Parameter a : allowed)
      names += (names.empty() ? "" : ", ") + std::string(parameter_name(a));
    throw SetEditError("'" + name + "' is no parameter of module " +
                       std::string(module_name(e.module)) + " (its parameters: " + names + ")");
  }
  return *p;
}

}  // namespace

void set_manual_parameter(MotionSetDb& set, const std::string& example, const std::string& name,
                          double value) {
  const ExampleRecord e = existing_example(set, example);
  const Parameter p = module_parameter(e, name);
  if (const std::string problem = parameter_value_problem(value); !problem.empty())
    throw SetEditError("parameter " + name + " of " + example + ": " + problem + ", found " +
                       number_text(value));
  HistoryTransaction transaction(set, name + " of " + example);
  set.set_parameter(e.id, p, value, true);
  transaction.commit();
}

void clear_manual_parameter(MotionSetDb& set, const std::string& example, const std::string& name) {
  const ExampleRecord e = existing_example(set, example);
  const Parameter p = module_parameter(e, name);
  const Clip clip = set.load_clip(e.clip_id);
  HistoryTransaction transaction(set, "computed " + name + " of " + example);
  set.db()
      .prepare("UPDATE parameter SET source = 'computed' WHERE example_id = ? AND name = ?")
      .bind(1, e.id)
      .bind(2, parameter_name(p))
      .run();
  for (const auto& [parameter, value] :
       compute_parameters(clip, e.module, e.first_frame, e.last_frame))
    if (parameter == p) set.set_parameter(e.id, parameter, value, false);
  transaction.commit();
}

void set_config_value(MotionSetDb& set, const std::string& key, double value) {
  const bool known =
      std::any_of(std::begin(kInterfaceConfigFields), std::end(kInterfaceConfigFields),
                  [&](const InterfaceConfigField& f) { return f.name == key; });
  if (!known) {
    std::string names;
    for (const InterfaceConfigField& f : kInterfaceConfigFields)
      names += (names.empty() ? "" : ", ") + std::string(f.name);
    throw SetEditError("'" + key + "' is no config key (keys: " + names + ")");
  }
  if (const std::string problem = config_value_problem(key, value); !problem.empty())
    throw SetEditError("config " + problem);
  HistoryTransaction transaction(set, "config " + key);
  set.set_config(key, value);
  transaction.commit();
}

}  // namespace penmime
