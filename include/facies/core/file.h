// Reading input files whole, and writing output files so that a failure never leaves a
// partial file behind.
#pragma once

#include <filesystem>
#include <string_view>

namespace facies {

// Writes `bytes` to a temporary file beside `path`, flushes it and renames it over `path`, so
// that readers see either the old file or the complete new one. Throws facies::Error naming
// the path when its folder does not exist, is not writable, or `path` is a directory; the
// temporary file is removed on every failure.
void WriteFileAtomically(const std::filesystem::path& path, std::string_view bytes);

// Reads a whole file. Throws facies::Error naming the path when it is missing, a directory,
// or unreadable.
std::string ReadFileToString(const std::filesystem::path& path);

}  // namespace facies
