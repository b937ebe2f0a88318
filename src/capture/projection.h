// The capture module's one camera model (camera.h), written once for doubles and for Ceres'
// automatic derivatives: a point to its pixel through the radial distortion and K.
#pragma once

#include <ceres/rotation.h>

namespace facies::internal {

// `p` in the camera's frame; k = (fx, fy, cx, cy); d = (k1, k2).
template <typename T>
void PixelOf(const T* p, const T* k, const T& skew, const T* d, T* pixel) {
  const T u = p[0] / p[2], v = p[1] / p[2];
  const T r2 = u * u + v * v;
  const T f = T(1) + d[0] * r2 + d[1] * r2 * r2;
  pixel[0] = k[0] * f * u + skew * f * v + k[2];
  pixel[1] = k[1] * f * v + k[3];
}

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
