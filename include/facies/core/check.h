// FACIES_CHECK(condition): an internal invariant. When it fails the program prints the file,
// line and condition and aborts; it is never used for bad input (that throws facies::Error).
#pragma once

namespace facies::internal {
[[noreturn]] void CheckFailed(const char* file, int line, const char* condition);
}  // namespace facies::internal

#define FACIES_CHECK(condition)       \
  ((condition) ? static_cast<void>(0) \
               : ::facies::internal::CheckFailed(__FILE__, __LINE__, #condition))
