// The timeline's own file format (JSON, lossless) and Live Link Face's ARKit CSV.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/anim/timeline.h"

namespace facies {

inline constexpr int kTimelineVersion = 1;

// facies timeline JSON (docs/formats.md): exact, every float and key setting kept.
std::string TimelineToJson(const Timeline& timeline);
// Throws facies::Error naming the file and the layer / track / key field that is wrong.
Timeline TimelineFromJson(std::string_view text, std::string_view source);
void WriteTimeline(const Timeline& timeline, const std::filesystem::path& path);
Timeline ReadTimeline(const std::filesystem::path& path);

// Live Link Face CSV (the iPhone app's take files): Timecode, BlendShapeCount, then the 52
// ARKit shapes in the app's column order and 9 head and eye rotations, one row per frame.
// Reading gives one layer of "arkit:<name>" tracks (linear keys, one per row); rows with a
// weight outside [0, 1] or missing columns are errors naming the file and line. The head and
// eye rotation columns are read and checked but facies has no head rotation yet, so they are
// not kept.
Timeline ReadArkitCsv(const std::filesystem::path& path);
Timeline ArkitCsvFromString(std::string_view text, std::string_view source);
// A glTF file's morph-weight animation (the first) as a timeline: one track per morph target,
// named "arkit:<name>" when the target has an ARKit name and by the target's own name
// otherwise (a rig parameter, as facies writes them; "<name>_min" targets become negative
// keys of <name>). STEP, LINEAR and CUBICSPLINE keys map to step, linear and cubic (the
// glTF tangents are Hermite slopes, kept exactly). Throws facies::Error when the file has no
// weight animation.
Timeline TimelineFromGltf(const std::filesystem::path& path);

// The header line (without "\n").
const std::string& ArkitCsvHeader();
// Frames of the 52 ARKit weights, in ARKit's order (ArkitBlendshapeNames()), as a Live Link
// Face CSV at `fps` (timecodes in the app's 60 fps frames with a fractional part; head and
// eye rotations 0). Floats are written so that they read back exactly.
std::string ArkitCsvToString(const std::vector<std::array<float, 52>>& frames, double fps);

}  // namespace facies
