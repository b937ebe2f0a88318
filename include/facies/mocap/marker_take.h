// A motion-capture take as the capture systems record it: 3D marker trajectories at a fixed
// rate (C3D, TRC, CSV: marker_io.h), with missing samples where a marker was occluded.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "facies/core/types.h"

namespace facies {

namespace limits {
// Markers, and samples (markers x frames), of one marker take: every reader checks them (and
// frames against kMaxDurationSeconds at the take's rate) before it reserves memory.
inline constexpr int kMaxMarkers = 4096;
inline constexpr int64_t kMaxMarkerSamples = int64_t{1} << 27;  // 2 GiB with the residuals
}  // namespace limits

// A named instant of a take (C3D's EVENT group: "Foot Strike", "Blink", ...).
struct MarkerEvent {
  std::string label;
  std::string context;  // "Left", "Right", "General" or empty
  double time = 0.0;    // seconds from the take's first frame
};

struct MarkerTake {
  double rate = 0.0;                // frames per second (> 0)
  double meters_per_unit = 0.0;     // of the positions: 0.001 for "mm"; 0 when unknown
  int first_frame = 1;              // the file's number of its first frame
  std::vector<std::string> labels;  // one per marker, unique
  // Frame-major: the position of marker m in frame f is positions[f * labels.size() + m]. A
  // missing sample (occluded, invalid) is NaN in all three coordinates, never zeros.
  std::vector<Vec3f> positions;
  // The same layout: each sample's residual as the system gives it (C3D's, in position
  // units; 0 when the file has none); negative where the sample is missing.
  std::vector<float> residuals;
  std::vector<MarkerEvent> events;

  int NumMarkers() const { return static_cast<int>(labels.size()); }
  int NumFrames() const {
    return labels.empty() ? 0 : static_cast<int>(positions.size() / labels.size());
  }
  const Vec3f& At(int frame, int marker) const {
    return positions[static_cast<size_t>(frame) * labels.size() + marker];
  }
  bool Valid(int frame, int marker) const;         // a finite position
  int FindMarker(const std::string& label) const;  // -1 when absent
  // Throws facies::Error naming `where` when sizes disagree, a label is empty or repeated,
  // the rate is not in [limits::kMinFps, kMaxFps], or a valid sample is beyond
  // limits::kMaxCoordinate.
  void Validate(const std::string& where) const;
};

// Throws facies::Error naming `where` when `markers` or `frames` (at `rate` frames per second,
// in [limits::kMinFps, kMaxFps]) exceed the limits above; readers call it before reserving.
void CheckMarkerTakeSize(int64_t markers, int64_t frames, double rate, const std::string& where);

}  // namespace facies
