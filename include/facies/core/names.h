// Helpers for names that users type: suggestions when a name is not known.
#pragma once

#include <string>
#include <string_view>
#include <vector>

namespace facies {

// Levenshtein edit distance, case-insensitive.
int EditDistance(std::string_view a, std::string_view b);

// Up to `count` candidates closest to `name` (by edit distance, or containing it), nearest
// first; none that are too far to be a plausible typo.
std::vector<std::string> CloseMatches(std::string_view name,
                                      const std::vector<std::string>& candidates, int count = 3);

// "unknown <what> 'name'" plus "; did you mean 'a', 'b'?" when there are close matches.
std::string UnknownNameMessage(std::string_view what, std::string_view name,
                               const std::vector<std::string>& candidates);

}  // namespace facies
