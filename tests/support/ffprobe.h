// What ffprobe says of a media file, for the tests of what facies encodes.
#pragma once

#include <filesystem>

namespace facies::test {

// ffprobe's duration of the stream ("v:0", "a:0") in seconds; -1 without the stream or ffprobe.
double StreamDuration(const std::filesystem::path& path, const char* stream);

}  // namespace facies::test
