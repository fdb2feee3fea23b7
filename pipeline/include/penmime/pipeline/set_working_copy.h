#pragma once
// Editing a set through a private working copy (the editor's way, DESIGN §9):
// edits go to the copy, each a step of the set's history, and saving writes
// the copy's rows into the set in one transaction, so the set only ever holds
// saved states. Nothing lost: a set another program changed since the copy
// was made or last saved (`penmime set param` while the editor has it open)
// is never overwritten by the save.

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "penmime/pipeline/motion_set_db.h"

namespace penmime {

// The set on disk is no longer the one the working copy was made from or
// last saved to: the save wrote nothing.
class SetChangedOnDisk : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Makes `working` (a new file) a consistent copy of the set at `original`
// (VACUUM INTO, even while another process has the set open) and opens it for
// writing, migrated to the current schema and committed; the original is not
// written (an older one is migrated at its first save). Until the first edit,
// the copy's tables_fingerprint() is the set's state a save expects.
MotionSetDb make_working_copy(const std::string& original, const std::string& working);

// Writes every row of `working` into the set at `original` in one
// transaction: a crash leaves the set at its last save, never half-written.
// `state` is the set's tables_fingerprint() when the copy was made or last
// saved: when, inside that transaction, the set's rows are no longer those,
// another program edited it, and SetChangedOnDisk is thrown, nothing written.
// Returns the set's new state.
uint64_t save_working_copy(MotionSetDb& working, const std::string& original, uint64_t state);

// Writes the copy as a new set at `output`, made whole under a temporary name
// and moved there; never over an existing file nor one of `inputs`
// (check_output_path). Returns the new set's state.
uint64_t save_working_copy_as(MotionSetDb& working, const std::string& output,
                              const std::vector<std::string>& inputs);

}  // namespace penmime
