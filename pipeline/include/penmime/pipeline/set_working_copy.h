#pragma once
// Editing a set through a private working copy (the editor's way, DESIGN §9):
// edits go to the copy, each a step of the set's history, and saving writes
// the copy's rows into the set in one transaction, so the set only ever holds
// saved states.

#include <string>

#include "penmime/pipeline/motion_set_db.h"

namespace penmime {

// Makes `working` (a new file) a consistent copy of the set at `original`
// (VACUUM INTO, even while another process has the set open) and opens it for
// writing, migrated to the current schema and committed; the original is not
// written (an older one is migrated at its first save).
MotionSetDb make_working_copy(const std::string& original, const std::string& working);

// Writes every row of `working` into the set at `original` in one
// transaction: a crash leaves the set at its last save, never half-written.
void save_working_copy(MotionSetDb& working, const std::string& original);

}  // namespace penmime
