// A check of JSON text before it is parsed: JSON libraries and the readers built on them copy,
// print and convert nested values recursively, so a hostile file nested 100,000 deep would
// overflow the stack. Every JSON reader in facies calls this first.
#pragma once

#include <string_view>

#include "facies/core/limits.h"

namespace facies {

// Throws facies::Error ("<source>:<line>: JSON nested more than N deep") when arrays and
// objects nest deeper than `max_depth` (brackets inside strings do not count). Linear time.
void CheckJsonNesting(std::string_view text, std::string_view source,
                      int max_depth = limits::kMaxJsonDepth);

}  // namespace facies
