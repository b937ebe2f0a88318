// Bundle adjustment (Triggs et al. 2000): every camera's pose (and optionally intrinsics and
// distortion) and every point refined together to minimise the total reprojection error,
// with Ceres' Schur-complement solver.
#pragma once

#include <Eigen/Core>
#include <string>
#include <vector>

#include "facies/core/camera.h"

namespace facies {

struct PointObservation {
  int camera = 0;
  int point = 0;
  Eigen::Vector2d pixel;
};

struct BundleOptions {
  bool refine_intrinsics = false;  // focal lengths and principal point per camera
  bool refine_distortion = false;  // k1, k2 per camera
  // Points whose positions are known (reference points): kept fixed. When none are fixed
  // the gauge (7 degrees of freedom: where the world is, how it turns, its scale) is fixed
  // by holding the first camera's pose and the second camera's distance from it.
  std::vector<int> fixed_points;
  int max_iterations = 200;
  void Check() const;  // throws facies::Error naming the field
};

struct BundleSummary {
  double initial_rms = 0.0, final_rms = 0.0;  // pixels
  int iterations = 0;
  double seconds = 0.0;
  int observations = 0;
  std::string BriefReport() const;
};

// Refines `cameras` and `points` in place. Throws facies::Error for an observation naming a
// camera or point that does not exist, or for fewer than two cameras without fixed points.
BundleSummary BundleAdjust(const std::vector<PointObservation>& observations,
                           std::vector<Camera>* cameras, std::vector<Eigen::Vector3d>* points,
                           const BundleOptions& options = {});

}  // namespace facies
