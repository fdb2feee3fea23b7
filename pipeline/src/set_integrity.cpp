#include "penmime/pipeline/set_integrity.h"

#include <algorithm>
#include <cstdio>
#include <map>

#include "penmime/input_limits.h"
#include "penmime/name_rules.h"
#include "penmime/pipeline/import_error.h"
#include "penmime/pipeline/json_input.h"

namespace penmime {
namespace {

[[noreturn]] void damaged(MotionSetDb& set, const std::string& what) {
  throw DatabaseError(set.path() + ": the set is damaged: " + what);
}

// A float's seven digits: 10000.01 m is not shown as the bound, 10000.
std::string number(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.7g", v);
  return text;
}

// The first value of a query that must find nothing, or "".
std::string first_found(MotionSetDb& set, const char* sql) {
  Statement s = set.db().prepare(sql);
  return s.step() ? s.text(0) : std::string();
}

void check_name(MotionSetDb& set, const std::string& what, const std::string& text) {
  if (const std::string problem = name_problem(text); !problem.empty())
    damaged(set, what + " " + problem);
}

// Rows the typed readers cannot see: indices with gaps, rows whose parent row
// is gone (foreign keys can be switched off by whoever wrote the file), and
// enumerations the readers do not look at.
void check_row_links(MotionSetDb& set) {
  Statement joints = set.db().prepare("SELECT COUNT(*), COALESCE(MAX(idx), -1) FROM joint");
  joints.step();
  if (joints.integer(0) != joints.integer(1) + 1)
    damaged(set, "the joints' indices are not 0 to " + std::to_string(joints.integer(0) - 1));
  const struct {
    const char* sql;
    const char* what;
  } orphans[] = {
      {"SELECT e.name FROM example e LEFT JOIN module m ON m.id = e.module_id LEFT JOIN clip c "
       "ON c.id = e.clip_id WHERE m.id IS NULL OR c.id IS NULL",
       "refers to a missing module or clip"},
      {"SELECT e.name FROM example e WHERE e.mirrored NOT IN (0, 1)", "has a bad mirrored flag"},
      {"SELECT CAST(k.example_id AS TEXT) FROM keyframe k LEFT JOIN example e ON e.id = "
       "k.example_id WHERE e.id IS NULL",
       "(an example id) has keyframes but no example row"},
      {"SELECT CAST(example_id AS TEXT) FROM keyframe GROUP BY example_id HAVING MIN(idx) != 0 OR "
       "MAX(idx) != COUNT(*) - 1",
       "(an example id) has keyframe indices with gaps"},
      {"SELECT CAST(p.example_id AS TEXT) FROM parameter p LEFT JOIN example e ON e.id = "
       "p.example_id WHERE e.id IS NULL OR p.source NOT IN ('computed', 'manual')",
       "(an example id) has a parameter without its example or of an unknown source"},
      {"SELECT CAST(t.clip_id AS TEXT) FROM contact t LEFT JOIN clip c ON c.id = t.clip_id WHERE "
       "c.id IS NULL OR t.last_frame >= c.frame_count OR t.first_frame < 0",
       "(a clip id) has a foot contact outside its clip"},
      // A foot is down or not: the runtime's contact intervals of a foot never overlap.
      {"SELECT CAST(a.clip_id AS TEXT) FROM contact a JOIN contact b ON b.clip_id = a.clip_id "
       "AND b.foot = a.foot AND b.first_frame > a.first_frame AND b.first_frame <= a.last_frame",
       "(a clip id) has overlapping contacts of one foot"},
      {"SELECT key FROM config WHERE key GLOB '*[^ -~]*'",
       "is a config key with a control character"},
      {"SELECT CAST(b.clip_id AS TEXT) FROM borrowed b LEFT JOIN clip c ON c.id = b.clip_id "
       "WHERE c.id IS NULL",
       "(a clip id) is recorded as borrowed but has no clip row"},
      // A step records only inside its edit's transaction: one left recording
      // would take the next edit's changes and refuse every undo.
      {"SELECT CAST(id AS TEXT) FROM history WHERE state = 'recording'",
       "(a history step) is still recording, with no edit under way"},
  };
  for (const auto& [sql, what] : orphans)
    if (const std::string found = first_found(set, sql); !found.empty())
      damaged(set, "'" + found + "' " + what);
}

void check_clip(MotionSetDb& set, const ClipRecord& c) {
  const std::string what = "clip " + std::to_string(c.id);
  check_name(set, what + "'s name", c.name);
  Statement s = set.db().prepare("SELECT world_frame FROM clip WHERE id = ?");
  s.bind(1, c.id);
  s.step();
  if (const std::string problem = stored_json_problem(s.text(0)); !problem.empty())
    damaged(set, what + "'s world_frame " + problem);
  set.load_clip(c.id);  // the readers check every value they read
  set.contacts(c.id);
}

// Keyframes lie in their clip, in order (the engine's timewarp walks them).
void check_keyframes(MotionSetDb& set, const ExampleRecord& e, int clip_frames) {
  double previous = 0;
  for (const ClipKeyframe& k : set.keyframes(e.id)) {
    if (k.frame < previous || k.frame > clip_frames - 1)
      damaged(set, "example '" + e.name + "' has a keyframe at frame " + number(k.frame) +
                       ", out of order or outside its clip");
    previous = k.frame;
  }
}

// "at frame F, joint 'NAME'" of sample `k` of `clip`.
std::string sample_place(const Clip& clip, size_t k) {
  const size_t joints = size_t(clip.joint_count());
  return "at frame " + std::to_string(k / joints) + ", joint '" + clip.skeleton.names[k % joints] +
         "'";
}

// An example's parameters are its module's (module_parameters): a row of
// another module's (`height` on a standing example) is no dimension of its blend.
void check_parameters(MotionSetDb& set, const ExampleRecord& e) {
  const std::vector<Parameter>& allowed = module_parameters(e.module);
  for (const ParameterRecord& p : set.parameters(e.id))
    if (std::find(allowed.begin(), allowed.end(), p.name) == allowed.end())
      damaged(set, "example '" + e.name + "' has a parameter '" +
                       std::string(parameter_name(p.name)) + "', which is no parameter of module " +
                       std::string(module_name(e.module)));
}

// A borrowed clip's record: set info shows it, borrow reads its module.
void check_borrowed(MotionSetDb& set) {
  Statement s = set.db().prepare("SELECT clip_id, module, leg_ratio, joint_map FROM borrowed");
  while (s.step()) {
    const std::string what = "borrowed clip " + std::to_string(s.integer(0)) + "'s ";
    if (!parse_module(s.text(1))) damaged(set, what + "module is not one of the schema's");
    if (const std::string problem = leg_ratio_problem(s.real(2)); !problem.empty())
      damaged(set, what + problem);
    if (const std::string problem = stored_json_problem(s.text(3)); !problem.empty())
      damaged(set, what + "joint map " + problem);
  }
}

}  // namespace

std::string leg_ratio_problem(double ratio) {
  if (ratio >= 1e-6 && ratio <= 1e6) return "";  // false for NaN
  return "leg ratio " + number(ratio) + " is outside 1e-06 to 1e+06";
}

std::string clip_values_problem(const Clip& clip) {
  for (size_t k = 0; k < clip.rotations.size(); ++k) {
    const Eigen::Vector3f& t = clip.translations[k];
    if (!(t.array().abs() <= float(kMaxDistance)).all())  // false for NaN too
      return "a translation of " + number(t.cwiseAbs().maxCoeff()) + " m, beyond ±" +
             number(kMaxDistance) + " m, " + sample_place(clip, k);
    // Import stores unit quaternions; anything else is no rotation.
    if (!(std::abs(clip.rotations[k].norm() - 1) < 1e-3f))
      return "a rotation that is not a unit quaternion " + sample_place(clip, k);
  }
  for (size_t k = 0; k < clip.scales.size(); ++k)
    if (!(clip.scales[k].array().abs() <= float(kMaxScale)).all())
      return "a scale beyond ±" + number(kMaxScale) + " " + sample_place(clip, k);
  return "";
}

void check_clip_values(const Clip& clip, const std::string& source) {
  if (const std::string problem = clip_values_problem(clip); !problem.empty())
    throw ImportError(source + ": clip '" + clip.name + "' has " + problem);
}

void check_set_integrity(MotionSetDb& set) {
  if (const std::string name = set.name(); !name.empty()) check_name(set, "the set's name", name);
  const Skeleton skeleton = set.skeleton();
  for (int j = 0; j < skeleton.joint_count(); ++j)
    check_name(set, "joint " + std::to_string(j) + "'s name", skeleton.names[j]);
  const std::vector<ClipRecord> clips = set.clips();  // frame counts first: links use them
  check_row_links(set);
  set.modules();
  std::map<int64_t, int> clip_frames;
  for (const ClipRecord& c : clips) {
    check_clip(set, c);
    clip_frames[c.id] = c.frame_count;
  }
  for (const ExampleRecord& e : set.examples()) {
    check_name(set, "example " + std::to_string(e.id) + "'s name", e.name);
    check_keyframes(set, e, clip_frames[e.clip_id]);
    check_parameters(set, e);
  }
  check_borrowed(set);
  set.config();
  set.mesh();
}

}  // namespace penmime
