#pragma once
// A motion-set database is untrusted input like any file (DESIGN §3,
// SECURITY.md): before any command reads or edits a set, every row is checked
// against the schema's rules and the limits the package loader enforces, so
// that a damaged or hand-edited set is refused at once, naming its first bad
// row, instead of being edited further or exported into a package the runtime
// refuses.

#include <string>

#include "penmime/pipeline/motion_set_db.h"

namespace penmime {

// Throws DatabaseError "SET: the set is damaged: ..." at the first row that
// breaks a rule.
void check_set_integrity(MotionSetDb& set);

// Why a set cannot hold `clip`'s samples ("a translation of 1e+05 m, beyond
// ±10000 m, at frame 3, joint 'Hips'"), or "": unit rotations, translations
// and scales within what a package may hold (input_limits.h).
std::string clip_values_problem(const Clip& clip);
// Throws ImportError("source: clip 'NAME' has PROBLEM") for such a clip: an
// import (set add, inspect, fk) keeps to what a set may hold.
void check_clip_values(const Clip& clip, const std::string& source);

// Why `ratio` is no leg ratio a borrowed clip may record (finite, 1e-06 to
// 1e+06: legs of 1 mm and 1 km), or "".
std::string leg_ratio_problem(double ratio);

}  // namespace penmime
