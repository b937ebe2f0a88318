// Calibrating a camera from reference points: the direct linear transform (Sutherland 1974;
// Hartley and Zisserman, "Multiple View Geometry", 7.1) with Hartley's normalisation, then
// the reprojection error minimised with Ceres (Levenberg-Marquardt), optionally with radial
// distortion.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facies/core/camera.h"

namespace facies {

// A reference point: its known position and where it was measured in the photo.
struct Correspondence {
  Eigen::Vector3d x_in_world;
  Eigen::Vector2d pixel;
  std::string name;  // for reports (may be empty)
};

struct CalibrationOptions {
  bool refine = true;       // minimise reprojection error after the DLT
  bool distortion = false;  // also estimate k1, k2 (needs refine)
  bool zero_skew = true;    // refine with skew fixed at 0 (true of every modern sensor)
  int max_iterations = 100;
  void Check() const;  // throws facies::Error naming the field
};

struct CalibrationSummary {
  double dlt_rms = 0.0;           // pixels, after the DLT
  double final_rms = 0.0;         // pixels, after refinement
  std::vector<double> residuals;  // per point, pixels (final)
  int iterations = 0;
  double seconds = 0.0;
  std::string BriefReport() const;  // one line
};

// Throws facies::Error for degenerate input: fewer than six points, duplicated points, all
// points on one line or on one plane (the plain DLT cannot tell such a camera), non-finite
// values.
Camera Calibrate(const std::vector<Correspondence>& points, const CalibrationOptions& options = {},
                 CalibrationSummary* summary = nullptr);

// The DLT alone: P from the 2n x 12 system, normalised (points to mean distance sqrt(3),
// pixels to sqrt(2)), solved by SVD. Same checks as Calibrate.
Matrix34d DirectLinearTransform(const std::vector<Correspondence>& points);

}  // namespace facies
