#include "penmime/pipeline/set_borrow.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include "penmime/input_file.h"
#include "penmime/pipeline/example_parameters.h"
#include "penmime/pipeline/file_write.h"
#include "penmime/pipeline/foot_contacts.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/json_input.h"
#include "penmime/pipeline/keyframes.h"
#include "penmime/pipeline/set_edits.h"
#include "penmime/pipeline/set_history.h"
#include "penmime/pipeline/set_integrity.h"

namespace penmime {
namespace {

std::vector<KeyframeKind> kinds(const std::vector<ClipKeyframe>& keyframes) {
  std::vector<KeyframeKind> out;
  for (const ClipKeyframe& k : keyframes) out.push_back(k.kind);
  return out;
}

std::string map_json(const RetargetProfile& from, const RetargetProfile& to) {
  return "{\"source\": " + roles_json(from.roles, from.skeleton) +
         ", \"target\": " + roles_json(to.roles, to.skeleton) + "}";
}

// A clip of the other set to bring over, with its examples of the module.
struct Planned {
  ClipRecord source;
  std::vector<ExampleRecord> examples;
  std::optional<int64_t> present;  // the borrowed clip already in the set
};

}  // namespace

MapOverride parse_map_override(std::string_view text, const std::string& origin) {
  MapOverride m;
  m.origin = origin;
  const nlohmann::json j = parse_json_input(text, origin);
  if (!j.is_object())
    throw SetEditError(origin + ": expected {\"source\": {...}, \"target\": {...}}");
  for (const auto& [key, value] : j.items()) {
    if (key != "source" && key != "target")
      throw SetEditError(origin + ": unknown key '" + key + "' (known: source, target)");
    if (!value.is_object())
      throw SetEditError(origin + ": " + key + ": expected an object of roles");
    (key == "source" ? m.source : m.target) = value.dump();
  }
  return m;
}

MapOverride read_map_override(const std::string& path) {
  return parse_map_override(without_bom(read_import_file(path)), path);
}

RetargetProfile set_profile(MotionSetDb& set, const std::string& override_json,
                            const std::string& origin) {
  std::optional<int64_t> clip;
  for (const ExampleRecord& e : set.examples())
    if (e.module == ModuleKind::standing && !clip) clip = e.clip_id;
  if (!clip) {
    const std::vector<ClipRecord> clips = set.clips();
    if (clips.empty()) throw SetEditError(set.path() + ": the set has no clips to retarget with");
    clip = clips.front().id;
  }
  try {
    return make_profile(set.load_clip(*clip), override_json, origin);
  } catch (const std::invalid_argument& e) {
    throw SetEditError(set.path() + ": " + e.what());
  }
}

std::vector<BorrowedClip> borrowed_clips(MotionSetDb& set) {
  std::vector<BorrowedClip> out;
  Statement s = set.db().prepare(
      "SELECT clip_id, module, source_set, source_name, source_clip, leg_ratio FROM borrowed "
      "ORDER BY clip_id");
  while (s.step()) {
    const std::optional<ModuleKind> m = parse_module(s.text(1));
    if (!m)
      throw DatabaseError(set.path() + ": borrowed clip " + std::to_string(s.integer(0)) +
                          " has an unknown module");
    out.push_back({s.integer(0), *m, s.text(2), s.text(3), s.text(4), s.real(5)});
  }
  return out;
}

BorrowReport borrow_module(MotionSetDb& set, const std::string& from_path, ModuleKind module,
                           const MapOverride& map, const std::string& recorded_as) {
  const std::string source = recorded_as.empty() ? from_path : recorded_as;
  // The set itself under another name (a hard link) would be opened a second
  // time, SQLite keeping a -wal beside each name: refused before it is opened.
  if (same_file(from_path, set.path()))
    throw SetEditError(from_path + ": is the set " + set.path() +
                       " itself; nothing to borrow (borrow from another set)");
  MotionSetDb other = MotionSetDb::open(from_path, false);
  if (set.skeleton().names.empty())
    throw SetEditError(set.path() + ": the set has no skeleton yet (add a clip of its own first)");
  const std::string origin = map.origin.empty() ? "the map" : map.origin;
  const RetargetProfile from = set_profile(other, map.source, origin + " (source)");
  const RetargetProfile to = set_profile(set, map.target, origin + " (target)");
  BorrowReport report;
  report.leg_ratio = to.leg_length / from.leg_length;
  // What every later open checks: a ratio it would refuse never goes in.
  if (const std::string problem = leg_ratio_problem(report.leg_ratio); !problem.empty())
    throw SetEditError(set.path() + ": the clips cannot be borrowed from " + source + ": the " +
                       problem);

  // Check everything before writing anything.
  std::vector<Planned> planned;
  const std::vector<ExampleRecord> own = set.examples();
  const std::vector<BorrowedClip> borrowed = borrowed_clips(set);
  for (const ExampleRecord& e : other.examples()) {
    if (e.module != module) continue;
    auto p = std::find_if(planned.begin(), planned.end(),
                          [&](const Planned& q) { return q.source.id == e.clip_id; });
    if (p == planned.end()) {
      const std::optional<ClipRecord> c = other.find_clip(std::to_string(e.clip_id));
      if (!c) throw DatabaseError(from_path + ": example '" + e.name + "' has no clip");
      planned.push_back({*c, {}, {}});
      p = planned.end() - 1;
      if (const std::optional<ClipRecord> here = set.find_clip(c->content_hash, c->name)) {
        const bool is_borrowed =
            std::any_of(borrowed.begin(), borrowed.end(),
                        [&](const BorrowedClip& b) { return b.clip_id == here->id; });
        if (!is_borrowed)
          throw SetEditError(set.path() + ": already holds clip '" + c->name +
                             "' of the same source as its own; nothing to borrow");
        p->present = here->id;
      }
    }
    p->examples.push_back(e);
    if (p->present) continue;
    for (const ExampleRecord& o : own)
      if (o.name == e.name)
        throw SetEditError(set.path() + ": an example named '" + e.name +
                           "' already exists; rename it or unborrow first");
  }
  if (planned.empty())
    throw SetEditError(from_path + ": the set has no examples of module " +
                       std::string(module_name(module)));

  struct Made {
    Clip clip;
    std::vector<FootContact> contacts;
    std::vector<std::vector<ClipKeyframe>> keyframes;
    std::vector<std::vector<std::pair<Parameter, double>>> parameters;
  };
  std::vector<Made> made(planned.size());
  for (size_t i = 0; i < planned.size(); ++i) {
    const Planned& p = planned[i];
    if (p.present) {
      for (const ExampleRecord& e : p.examples) report.examples_present.push_back(e.name);
      continue;
    }
    Made& m = made[i];
    m.clip = retarget_clip(other.load_clip(p.source.id), from, to);
    m.contacts = detect_foot_contacts(m.clip, to.legs);
    for (const ExampleRecord& e : p.examples) {
      std::vector<ClipKeyframe> keys =
          propose_keyframes(module, m.contacts, e.first_frame, e.last_frame);
      const std::vector<ClipKeyframe> theirs = other.keyframes(e.id);
      // The timing is the source's, frame for frame: where the contacts on
      // this skeleton tell another story, the source's keyframes stand.
      if (kinds(keys) != kinds(theirs)) {
        report.warnings.push_back(
            e.name +
            ": keyframes found on this skeleton differ from the source's; kept the source's");
        keys = theirs;
      }
      m.keyframes.push_back(keys);
      m.parameters.push_back(compute_parameters(m.clip, module, e.first_frame, e.last_frame));
    }
  }

  // What every later open checks: a joint map it would refuse never goes in.
  const std::string joint_map = map_json(from, to);
  if (const std::string problem = stored_json_problem(joint_map); !problem.empty())
    throw SetEditError(set.path() + ": the joint map to record " + problem);
  HistoryTransaction transaction(set,
                                 "borrow " + std::string(module_name(module)) + " from " + source);
  for (size_t i = 0; i < planned.size(); ++i) {
    const Planned& p = planned[i];
    if (p.present) continue;
    const Made& m = made[i];
    const int64_t clip = set.insert_clip(
        m.clip, "borrowed from " + source, p.source.content_hash,
        nlohmann::json{{"borrowed_from", source}, {"leg_ratio", report.leg_ratio}}.dump());
    set.replace_contacts(clip, m.contacts);
    set.db()
        .prepare(
            "INSERT INTO borrowed(clip_id, module, source_set, source_name, source_clip, "
            "leg_ratio, joint_map) VALUES (?, ?, ?, ?, ?, ?, ?)")
        .bind(1, clip)
        .bind(2, module_name(module))
        .bind(3, source)
        .bind(4, other.name())
        .bind(5, p.source.name)
        .bind(6, double(report.leg_ratio))
        .bind(7, joint_map)
        .run();
    for (size_t k = 0; k < p.examples.size(); ++k) {
      const ExampleRecord& e = p.examples[k];
      const int64_t id = set.insert_example(e.name, module, clip, e.first_frame, e.last_frame);
      set.replace_keyframes(id, m.keyframes[k]);
      for (const auto& [parameter, value] : m.parameters[k])
        set.set_parameter(id, parameter, value, false);
      report.examples_added.push_back(e.name);
    }
  }
  transaction.commit();
  return report;
}

std::vector<std::string> unborrow(MotionSetDb& set, std::optional<ModuleKind> module) {
  std::vector<int64_t> clips;
  for (const BorrowedClip& b : borrowed_clips(set))
    if (!module || b.module == *module) clips.push_back(b.clip_id);
  std::vector<std::string> removed;
  for (const ExampleRecord& e : set.examples())
    if (std::find(clips.begin(), clips.end(), e.clip_id) != clips.end()) removed.push_back(e.name);
  HistoryTransaction transaction(
      set, "unborrow " + (module ? std::string(module_name(*module)) : std::string("all")));
  for (int64_t clip : clips) set.db().prepare("DELETE FROM clip WHERE id = ?").bind(1, clip).run();
  // A module left without examples is gone with them.
  set.db().exec("DELETE FROM module WHERE id NOT IN (SELECT module_id FROM example)");
  transaction.commit();
  return removed;
}

}  // namespace penmime
