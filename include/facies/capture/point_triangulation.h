// Triangulation: a point seen in n calibrated photos from its 2n linear equations
// (Hartley and Zisserman, "Multiple View Geometry", 12.2), then optionally the nonlinear
// minimum of its reprojection error; RANSAC over the views for outliers.
#pragma once

#include <Eigen/Core>
#include <cstdint>
#include <vector>

#include "facies/core/camera.h"

namespace facies {

struct Observation {
  int camera = 0;         // index into the cameras
  Eigen::Vector2d pixel;  // where the point is seen
};

enum class TriangulationMethod {
  // The inhomogeneous system A x = b solved through the normal equations A^T A x = A^T b:
  // the textbook method, kept for teaching and comparison (it squares the condition number).
  kNormalEquations,
  // The homogeneous system A X = 0 solved by SVD (the default: better conditioned).
  kSvd,
};
const char* ToString(TriangulationMethod method);

struct TriangulationOptions {
  TriangulationMethod method = TriangulationMethod::kSvd;
  bool refine = true;          // minimise the reprojection error from the linear solution
  double min_angle_deg = 2.0;  // below this widest angle between rays, flag the point
  // RANSAC over the views (each sample two views), for observations with outliers.
  bool ransac = false;
  double inlier_px = 4.0;  // a view agrees when its reprojection error is below this
  int ransac_iterations = 100;
  uint64_t seed = 1;
  void Check() const;  // throws facies::Error naming the field
};

struct TriangulatedPoint {
  Eigen::Vector3d x_in_world = Eigen::Vector3d::Zero();
  std::vector<double> residuals;  // per observation, pixels
  double angle_deg = 0.0;         // the widest angle between two of its rays
  bool behind = false;            // behind one of the cameras that see it
  bool small_angle = false;       // angle_deg < min_angle_deg: depth is poorly determined
  std::vector<int> inliers;       // the observations used (all but RANSAC's outliers)
  double RmsResidual() const;
};

// Throws facies::Error for fewer than two observations or a camera index out of range.
TriangulatedPoint TriangulatePoint(const std::vector<Camera>& cameras,
                                   const std::vector<Observation>& observations,
                                   const TriangulationOptions& options = {});

// The fast path for many points seen in the same views (dense reconstruction): linear
// triangulation only, no refinement, flags or RANSAC. `pixels` holds, for each point, its
// pixel in each view: x0, y0, x1, y1, ... (2 x #views doubles per point); `points` gets
// #points results. Both methods accumulate the 4x4 A^T A of the unit-scaled rows (allocating
// nothing): kNormalEquations solves its 3x3 inhomogeneous part, kSvd takes its least
// eigenvector (A's least right singular vector) with a symmetric eigen solver.
void TriangulateLinear(const std::vector<Matrix34d>& projections, const double* pixels,
                       size_t num_points, TriangulationMethod method, Eigen::Vector3d* points);

}  // namespace facies
