// Synthetic photogrammetry ground truth: cameras around the built-in head, its landmarks and
// random surface points, their projections with Gaussian pixel noise of known sigma.
#pragma once

#include <cstdint>
#include <vector>

#include "facies/capture/bundle_adjustment.h"
#include "facies/core/camera.h"
#include "facies/core/mesh.h"

namespace facies::test {

struct SyntheticCapture {
  std::vector<Camera> cameras;
  std::vector<Eigen::Vector3d> points;         // true positions (cm, the head's frame)
  std::vector<PointObservation> observations;  // noisy pixels of the points in front of cameras
  std::vector<Eigen::Vector2d> true_pixels;    // the same without noise
};

struct SyntheticOptions {
  int num_cameras = 3;
  double spread_deg = 60.0;  // cameras from -spread/2 to +spread/2 around the head
  double distance = 60.0;    // cm from the head's centre
  double focal_px = 1800.0;  // 1280 x 960 photos
  int num_random_points = 60;
  bool landmarks = true;  // the 68 landmarks first
  double noise_px = 0.5;  // sigma of the pixel noise
  uint64_t seed = 1;
};

SyntheticCapture MakeSyntheticCapture(const Mesh& head, const SyntheticOptions& options);

}  // namespace facies::test
