// The camera model (core/camera.h, internal::PixelOf) through a pose, for Ceres' automatic
// derivatives: a world point to its pixel through the radial distortion and K.
#pragma once

#include <ceres/rotation.h>

#include "facies/core/camera.h"

namespace facies::internal {

// A world point through a pose (angle-axis rotation, then translation: camera_from_world).
template <typename T>
void PixelOfPose(const T* k, const T& skew, const T* pose, const T* d, const T* x, T* pixel) {
  T p[3];
  ceres::AngleAxisRotatePoint(pose, x, p);
  p[0] += pose[3];
  p[1] += pose[4];
  p[2] += pose[5];
  PixelOf(p, k, skew, d, pixel);
}

}  // namespace facies::internal
