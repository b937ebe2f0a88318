// The two kinds of error in facies (DESIGN.md): bad input throws facies::Error, whose message
// says where (file:line, field, accessor) and what was expected; a broken internal invariant
// is a FACIES_CHECK (check.h) that aborts.
#pragma once

#include <stdexcept>
#include <string>

namespace facies {

class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace facies
