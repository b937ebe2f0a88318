// Reading input files whole, and writing output files so that a failure never leaves a
// partial file behind.
#pragma once

#include <cstdint>
#include <filesystem>
#include <string>
#include <string_view>

#include "facies/core/limits.h"

namespace facies {

// Writes `bytes` to a temporary file beside `path`, flushes it and renames it over `path`, so
// that readers see either the old file or the complete new one. Throws facies::Error naming
// the path when its folder does not exist, is not writable, or `path` is a directory; the
// temporary file is removed on every failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// Checks that `path` names a regular file that may be read (not a directory, FIFO, socket or
// device, which could block or never end) of at most `max_bytes`; returns its size. Throws
// facies::Error naming the path and what it is otherwise. Opens nothing.
uint64_t CheckInputFile(const std::filesystem::path& path,
                        uint64_t max_bytes = limits::kMaxInputFileBytes);

// Reads a whole regular file (CheckInputFile's rules). Throws facies::Error naming the path
// when it is missing, not a regular file, too large or unreadable.
std::string ReadFileToString(const std::filesystem::path& path,
                             uint64_t max_bytes = limits::kMaxInputFileBytes);

}  // namespace facies
