// Reading and writing marker takes: C3D (the motion-capture standard, all three processor
// formats, integer and float data), TRC (OpenSim / Motion Analysis text) and a plain CSV
// (frame, time, then marker_x, marker_y, marker_z per marker). docs/formats.md, "Marker takes".
#pragma once

#include <filesystem>
#include <string>
#include <string_view>

#include "facies/mocap/marker_take.h"

namespace facies {

// By extension (.c3d, .trc, .csv). Throws facies::Error naming the file and the section,
// parameter, line or field.
MarkerTake ReadMarkerTake(const std::filesystem::path& path);
MarkerTake MarkerTakeFromC3d(std::string_view bytes, std::string_view source);
MarkerTake MarkerTakeFromTrc(std::string_view text, std::string_view source);
MarkerTake MarkerTakeFromCsv(std::string_view text, std::string_view source);

enum class C3dProcessor { kIntel, kDec, kMips };  // little-endian IEEE, VAX floats, big-endian
struct C3dWriteOptions {
  C3dProcessor processor = C3dProcessor::kIntel;
  bool float_data = true;  // false: scaled 16-bit integers (POINT:SCALE > 0)
};
std::string MarkerTakeToC3d(const MarkerTake& take, const C3dWriteOptions& options = {});
std::string MarkerTakeToTrc(const MarkerTake& take);
std::string MarkerTakeToCsv(const MarkerTake& take);
// By extension, atomically.
void WriteMarkerTake(const MarkerTake& take, const std::filesystem::path& path);

}  // namespace facies
