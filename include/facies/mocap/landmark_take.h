// 2D facial landmarks per video frame, as a face tracker finds them (OpenFace 2.0's CSV, or a
// plain 68-point CSV/JSON): the input of the monocular solve.
#pragma once

#include <filesystem>
#include <string>
#include <string_view>
#include <vector>

#include "facies/core/types.h"

namespace facies {

inline constexpr int kTrackedLandmarks = 68;  // Multi-PIE order, as the rig's landmarks

struct LandmarkTake {
  double rate = 0.0;          // frames per second (from the timestamps when the file has them)
  std::vector<double> times;  // per frame, seconds from the first frame
  // Frame-major, kTrackedLandmarks per frame, pixels (x right, y down). NaN where the
  // tracker lost the face (success 0) or the point is missing.
  std::vector<Vec2f> points;
  std::vector<float> confidence;  // per frame, 0..1 (1 when the file has none)
  // OpenFace's X_0..Z_67 (mm, the camera's frame) where the file has them, frame-major;
  // empty otherwise.
  std::vector<Vec3f> points_3d;
  // OpenFace's gaze_angle_x, gaze_angle_y (radians; x positive to the camera's right... as
  // OpenFace defines them) where the file has them, per frame; empty otherwise.
  std::vector<Vec2f> gaze;

  int NumFrames() const { return static_cast<int>(times.size()); }
  const Vec2f& At(int frame, int point) const {
    return points[static_cast<size_t>(frame) * kTrackedLandmarks + point];
  }
  // Throws facies::Error naming `where` when sizes disagree or a time is not increasing.
  void Validate(const std::string& where) const;
};

// By extension: .csv (OpenFace 2.0, recognised by its header, or the plain CSV) or .json.
// Throws facies::Error naming the file, line or field.
LandmarkTake ReadLandmarkTake(const std::filesystem::path& path);
LandmarkTake LandmarkTakeFromCsv(std::string_view text, std::string_view source);
LandmarkTake LandmarkTakeFromJson(std::string_view text, std::string_view source);

}  // namespace facies
