#pragma once
// Borrowing a module from another set (DESIGN §4): its examples' clips
// retargeted onto this set's skeleton (retarget.h), with contacts, keyframes
// and parameters computed on the retargeted clips, added in one transaction
// and recorded in the `borrowed` table (migration_3_borrowed.sql). Borrowing
// again changes nothing; unborrowing deletes the borrowed clips and all they
// brought.

#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "penmime/pipeline/motion_set_db.h"
#include "penmime/pipeline/retarget.h"

namespace penmime {

// A joint-map override for both skeletons: {"source": {roles}, "target": {roles}}
// (override_roles' form); either may be left out.
struct MapOverride {
  std::string source, target;  // JSON objects, or ""
  std::string origin;          // names the map in messages
};
// Throws ImportError or SetEditError naming `origin` when the text is not such an object.
MapOverride parse_map_override(std::string_view text, const std::string& origin);
// The map file's text is read like every input (import_error.h: a regular
// file, at most 1 GiB, not a Git LFS pointer).
MapOverride read_map_override(const std::string& path);

// The profile of a set's skeleton, from its first standing example's clip
// (else its first clip). Throws SetEditError for a set without clips.
RetargetProfile set_profile(MotionSetDb& set, const std::string& override_json,
                            const std::string& origin);

struct BorrowReport {
  std::vector<std::string> examples_added, examples_present;
  float leg_ratio = 1;
  std::vector<std::string> warnings;
};

// `recorded_as` names the source in the set's records (default: from_path).
BorrowReport borrow_module(MotionSetDb& set, const std::string& from_path, ModuleKind module,
                           const MapOverride& map = {}, const std::string& recorded_as = "");

// Deletes the borrowed clips of `module` (every borrowed clip when empty) with
// their examples; returns the examples removed.
std::vector<std::string> unborrow(MotionSetDb& set, std::optional<ModuleKind> module);

struct BorrowedClip {
  int64_t clip_id = 0;
  ModuleKind module = ModuleKind::jump;
  std::string source_set, source_name, source_clip;
  double leg_ratio = 1;
};
std::vector<BorrowedClip> borrowed_clips(MotionSetDb& set);

}  // namespace penmime
