// The limits on what facies reads and makes. Every reader and every long job checks its counts,
// sizes and durations against these before it reserves memory or starts a loop, so that a
// hostile or mistaken input gets a clear facies::Error instead of exhausting memory or time.
// The same numbers are listed in docs/formats.md and docs/cli.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>
#include <string_view>

namespace facies::limits {

// Bytes of one input file read whole (meshes, JSON, CSV, images, audio).
inline constexpr uint64_t kMaxInputFileBytes = uint64_t{1} << 30;  // 1 GiB
// Vertices and faces of one mesh, read or made (2^24: a vertex id is exact as a float).
inline constexpr int64_t kMaxMeshVertices = int64_t{1} << 24;  // 16,777,216
inline constexpr int64_t kMaxMeshFaces = int64_t{1} << 25;     // 33,554,432
// Seconds of animation, speech or audio in one timeline, take or recording.
inline constexpr double kMaxDurationSeconds = 3600.0;  // one hour
// Frames of one recording, whatever its rate (an hour at 48 kHz; 691 MB as mono floats).
inline constexpr int64_t kMaxAudioSamples = int64_t{3600} * 48000;
// Frames per second of a timeline, a take or a video.
inline constexpr double kMinFps = 1.0;
inline constexpr double kMaxFps = 1000.0;
// Rows of an ARKit / Live Link CSV take (one hour at 60 fps).
inline constexpr int64_t kMaxTakeRows = 216000;
// Bytes of text spoken in one call or one dialogue line (about 40 minutes of speech).
inline constexpr size_t kMaxSpeechTextBytes = 20000;
// Nesting depth of arrays and objects in a JSON file (rigs, scenes, timelines, projects,
// surfaces, landmarks, glTF).
inline constexpr int kMaxJsonDepth = 256;
// Nesting depth, and shapes in all, of an implicit surface's CSG tree (each shape is a call
// per sample).
inline constexpr int kMaxCsgDepth = 64;
inline constexpr int kMaxCsgShapes = 1000;
// Samples of one voxel grid or implicit polygonisation: 512^3 (0.5 GiB as floats).
inline constexpr int64_t kMaxGridSamples = int64_t{512} * 512 * 512;
// Pixels on a side of an image or video frame.
inline constexpr int kMaxImageSide = 16384;
// Worker threads a user can ask for (-j).
inline constexpr int kMaxThreads = 256;
// Absolute value of a coordinate in any input (mesh units): beyond it, float arithmetic on a
// face loses all precision.
inline constexpr double kMaxCoordinate = 1e6;
// Characters of an id that becomes a file name (batch lines).
inline constexpr size_t kMaxIdLength = 100;
// Characters of a user's value echoed in an error message.
inline constexpr size_t kMaxEchoedChars = 60;

}  // namespace facies::limits

namespace facies {

// `text` as it may appear in a message: cut to limits::kMaxEchoedChars with "..." and the
// full length added when it is longer, and control characters shown as '?'.
std::string Excerpt(std::string_view text, size_t max_chars = limits::kMaxEchoedChars);

// The shortest text that reads back as `value` ("3600", "1e+300", "0.1", "nan"), for messages.
std::string FormatNumber(double value);

}  // namespace facies
