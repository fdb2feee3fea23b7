#pragma once
// The runtime's view of a motion set (DESIGN §5), gathered from the database:
// what `penmime export` writes and what validation's leave-one-out check blends.

#include <cstdint>

#include "penmime/motion_set.h"
#include "penmime/pipeline/motion_set_db.h"

namespace penmime {

// Every example cut from its clip, keyframe and contact times in seconds from
// the example's first frame, parameters in module_parameters() order, the
// module's keyframe sequence and exit keyframes (its foot-downs and landing:
// DESIGN §6 lets transitions start there), and each module's fitted blend basis.
// Throws SetEditError naming the example or module when the set cannot be
// exported (no examples, a missing parameter, two examples with the same parameters).
MotionSet assemble_motion_set(MotionSetDb& set, int64_t build_time);

// Which keyframes of a sequence a transition may start at.
std::vector<int> exit_keyframes(const std::vector<KeyframeKind>& sequence);

// FNV-1a 64 of the set's content (clips by content hash, examples, keyframes,
// parameters, config): the same content gives the same hash, whatever the file.
uint64_t set_content_hash(MotionSetDb& set);

}  // namespace penmime
