#include "facies/mocap/marker_take.h"

#include <cmath>
#include <unordered_set>

#include "facies/core/error.h"
#include "facies/core/limits.h"

namespace facies {

namespace {

[[noreturn]] void Fail(const std::string& where, const std::string& what) {
  throw Error(where + ": " + what);
}

}  // namespace

bool MarkerTake::Valid(int frame, int marker) const { return At(frame, marker).allFinite(); }

int MarkerTake::FindMarker(const std::string& label) const {
  for (size_t m = 0; m < labels.size(); ++m) {
    if (labels[m] == label) return static_cast<int>(m);
  }
  return -1;
}

void CheckMarkerTakeSize(int64_t markers, int64_t frames, double rate, const std::string& where) {
  if (!(rate >= limits::kMinFps && rate <= limits::kMaxFps)) {
    Fail(where, "rate " + FormatNumber(rate) + " is not within [" + FormatNumber(limits::kMinFps) +
                    ", " + FormatNumber(limits::kMaxFps) + "] frames per second");
  }
  if (markers < 0 || markers > limits::kMaxMarkers) {
    Fail(where, std::to_string(markers) + " markers, more than the " +
                    std::to_string(limits::kMaxMarkers) + " facies reads in one take");
  }
  const double max_frames = std::floor(limits::kMaxDurationSeconds * rate) + 1;
  if (frames < 0 || static_cast<double>(frames) > max_frames) {
    Fail(where, std::to_string(frames) + " frames at " + FormatNumber(rate) +
                    " fps is longer than the " + FormatNumber(limits::kMaxDurationSeconds) +
                    " s facies reads in one take; split the take");
  }
  if (markers * frames > limits::kMaxMarkerSamples) {
    Fail(where, std::to_string(markers) + " markers x " + std::to_string(frames) +
                    " frames is more than the " + std::to_string(limits::kMaxMarkerSamples) +
                    " samples facies reads in one take; split the take");
  }
}

void MarkerTake::Validate(const std::string& where) const {
  if (!(rate >= limits::kMinFps && rate <= limits::kMaxFps)) {
    Fail(where, "rate " + FormatNumber(rate) + " is not within [" + FormatNumber(limits::kMinFps) +
                    ", " + FormatNumber(limits::kMaxFps) + "] frames per second");
  }
  if (!(std::isfinite(meters_per_unit) && meters_per_unit >= 0)) {
    Fail(where, "meters_per_unit " + FormatNumber(meters_per_unit) +
                    " is not a length (>= 0, 0 when unknown)");
  }
  if (labels.empty() ? !positions.empty() : positions.size() % labels.size() != 0) {
    Fail(where, std::to_string(positions.size()) +
                    " positions is not a whole number of frames of " +
                    std::to_string(labels.size()) + " markers");
  }
  if (residuals.size() != positions.size()) {
    Fail(where, std::to_string(residuals.size()) + " residuals, expected one per position (" +
                    std::to_string(positions.size()) + ")");
  }
  CheckMarkerTakeSize(NumMarkers(), NumFrames(), rate, where);
  std::unordered_set<std::string> seen;
  for (size_t m = 0; m < labels.size(); ++m) {
    if (labels[m].empty()) Fail(where, "marker " + std::to_string(m + 1) + " has no label");
    if (!seen.insert(labels[m]).second) {
      Fail(where, "marker label '" + Excerpt(labels[m]) + "' is repeated (markers " +
                      std::to_string(FindMarker(labels[m]) + 1) + " and " + std::to_string(m + 1) +
                      ")");
    }
  }
  const size_t markers = labels.size();
  for (size_t i = 0; i < positions.size(); ++i) {
    const Vec3f& p = positions[i];
    const auto sample = [&] {
      return "frame " + std::to_string(first_frame + static_cast<int64_t>(i / markers)) +
             " marker '" + Excerpt(labels[i % markers]) + "'";
    };
    // Missing is NaN in all three coordinates; anything else must be a finite position.
    const bool missing = std::isnan(p.x()) && std::isnan(p.y()) && std::isnan(p.z());
    if (!missing) {
      for (int c = 0; c < 3; ++c) {
        if (!(std::abs(p[c]) <= limits::kMaxCoordinate)) {
          Fail(where, sample() + ": coordinate " + FormatNumber(p[c]) +
                          " is not a number within +-" + FormatNumber(limits::kMaxCoordinate) +
                          " (a missing sample is NaN in all three)");
        }
      }
    }
    if (!std::isfinite(residuals[i])) {
      Fail(where, sample() + ": residual " + FormatNumber(residuals[i]) + " is not finite");
    }
  }
  for (size_t e = 0; e < events.size(); ++e) {
    if (!std::isfinite(events[e].time) || std::abs(events[e].time) > limits::kMaxDurationSeconds) {
      Fail(where, "event " + std::to_string(e + 1) + " '" + Excerpt(events[e].label) + "': time " +
                      FormatNumber(events[e].time) + " is not within +-" +
                      FormatNumber(limits::kMaxDurationSeconds) + " s");
    }
  }
}

}  // namespace facies
