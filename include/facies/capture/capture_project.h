// The capture project: photos, reference points with known 3D positions, and what was
// measured in each photo (docs/formats.md, "Capture projects"), and the whole pipeline
// that turns it into calibrated cameras, 3D points and a personal head.
#pragma once

#include <Eigen/Core>
#include <filesystem>
#include <map>
#include <string>
#include <string_view>
#include <vector>

#include "facies/capture/bundle_adjustment.h"
#include "facies/capture/calibration.h"
#include "facies/capture/point_triangulation.h"

namespace facies {

inline constexpr int kCaptureProjectVersion = 1;

struct CapturePhoto {
  std::string name;
  std::string image;  // the photo file (optional), relative to the project
  std::map<std::string, Eigen::Vector2d> pixels;  // measured pixel of each named point
};

struct CaptureProject {
  std::filesystem::path folder;                             // where relative paths start
  std::map<std::string, Eigen::Vector3d> reference_points;  // known 3D positions
  std::vector<CapturePhoto> photos;
  CalibrationOptions calibration;
  TriangulationOptions triangulation;  // "ransac": true drops views that disagree
  bool bundle_adjust = true;
};

// Throws facies::Error naming the file and field.
CaptureProject ParseCaptureProject(std::string_view json_text, std::string_view source,
                                   const std::filesystem::path& folder = {});
CaptureProject ReadCaptureProject(const std::filesystem::path& path);

struct CaptureSolution {
  std::vector<Camera> cameras;  // one per photo
  std::vector<CalibrationSummary> calibrations;
  // Every named point that is not a reference point and is seen in two photos or more.
  std::map<std::string, TriangulatedPoint> points;
  BundleSummary bundle;  // when bundle adjustment ran
  bool bundle_adjusted = false;
  // Points measured in only one photo (skipped), for the caller to report.
  std::vector<std::string> warnings;
};

// Calibrates every photo from the reference points it shows, triangulates the other named
// points, and (with bundle_adjust) refines cameras and points together with the reference
// points held fixed. Throws facies::Error naming the photo when it cannot be calibrated.
CaptureSolution SolveCapture(const CaptureProject& project);

}  // namespace facies
