// The "key_states" object of a timeline or scene file, read into timeline->key_states (shared by
// both readers; private to anim).
#pragma once

#include "facies/anim/timeline.h"
#include "facies_internal/json_fields.h"

namespace facies::internal {

// Absent: nothing. Errors name the file and field ("s.json: key_states.keys[2].t: ...").
void ReadKeyStates(const Field& root, Timeline* timeline);

}  // namespace facies::internal
