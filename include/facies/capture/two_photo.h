// The basic two-photo method (Parke 1974): a front and a side photo taken from orthogonal
// directions, without calibration. x and y are read off the front photo, z and y off the
// side photo, and the side photo's y is scaled and shifted to agree with the front's.
//
// Its limits: it assumes orthographic views (a long lens, far away); perspective makes near
// parts look larger, an error of about depth / distance (5% for a 10 cm deep face at 2 m);
// the two photos must be exactly front and side; and every point must be visible in both.
#pragma once

#include <Eigen/Core>
#include <string>
#include <string_view>
#include <vector>

#include "facies/capture/capture_project.h"

namespace facies {

struct TwoPhotoPoint {
  std::string name;
  Eigen::Vector2d front;  // pixel in the front photo (x right, y down)
  Eigen::Vector2d side;   // pixel in the side photo, the subject facing the photo's right
                          // (x right = forward, y down)
};

struct TwoPhotoResult {
  // In front-photo pixels: x to the subject's left, y up, z forward; origin at the points'
  // centroid. Multiply by a known distance's ratio for real units.
  std::vector<Eigen::Vector3d> points;
  double side_scale = 1.0;  // side-photo pixels to front-photo pixels
  double y_rms = 0.0;       // how well the two photos' heights agree, front pixels
};

// Throws facies::Error for fewer than two points or points with no spread in height.
TwoPhotoResult TwoPhotoReconstruct(const std::vector<TwoPhotoPoint>& points);

// The named points that both of a project's photos `front` and `side` show (in name order).
// Throws facies::Error for a name that is not one of its photos (listing them).
std::vector<TwoPhotoPoint> TwoPhotoPoints(const CaptureProject& project, std::string_view front,
                                          std::string_view side);

}  // namespace facies
