// A projective camera (Hartley and Zisserman, "Multiple View Geometry", ch. 6): intrinsics K,
// the pose camera_from_world = [R | t], and an optional radial distortion, with the 3x4
// projection matrix P = K [R | t] and its decomposition. The one camera of facies: capture
// calibrates and triangulates with it, and the renderer draws through it (render/renderer.h,
// FrameCamera), so that a point projected here lands on the pixel that is drawn for it.
#pragma once

#include <Eigen/Core>

namespace facies {

using Matrix34d = Eigen::Matrix<double, 3, 4>;

struct Intrinsics {
  double fx = 1.0, fy = 1.0;  // focal lengths in pixels (positive)
  double cx = 0.0, cy = 0.0;  // principal point in pixels
  double skew = 0.0;
  Eigen::Matrix3d K() const;
};

// Radial distortion of normalised image coordinates: x_d = x (1 + k1 r^2 + k2 r^4).
struct Distortion {
  double k1 = 0.0, k2 = 0.0;
};

struct Camera {
  Intrinsics intrinsics;
  Eigen::Matrix3d rotation = Eigen::Matrix3d::Identity();  // camera_from_world, det +1
  Eigen::Vector3d translation = Eigen::Vector3d::Zero();   // camera_from_world
  Distortion distortion;

  // P = K [R | t] (without the distortion).
  Matrix34d Projection() const;
  // The pixel where a world point appears, distortion included. Pixels follow the image
  // convention: x right, y down; the camera looks along its +z.
  Eigen::Vector2d Project(const Eigen::Vector3d& x_in_world) const;
  // The point in the camera's frame (its z is the depth).
  Eigen::Vector3d ToCamera(const Eigen::Vector3d& x_in_world) const;
  // The centre of projection in the world: -R^T t.
  Eigen::Vector3d Centre() const;
  bool InFront(const Eigen::Vector3d& x_in_world) const { return ToCamera(x_in_world).z() > 0; }

  // Decomposes a projection matrix (any scale or sign) by the RQ decomposition of its left
  // 3x3 block: K upper triangular with positive focal lengths, R a rotation (det +1), t.
  // Throws facies::Error when the block is singular (not a finite camera).
  static Camera FromProjection(const Matrix34d& projection);
  // A camera at `eye` looking at `target` with the world's `up` pointing up in the image.
  static Camera LookAt(const Intrinsics& intrinsics, const Eigen::Vector3d& eye,
                       const Eigen::Vector3d& target, const Eigen::Vector3d& up);
};

namespace internal {
// The camera model written once for doubles and for automatic derivatives (capture's Ceres
// costs): `p` in the camera's frame, k = (fx, fy, cx, cy), d = (k1, k2).
template <typename T>
void PixelOf(const T* p, const T* k, const T& skew, const T* d, T* pixel) {
  const T u = p[0] / p[2], v = p[1] / p[2];
  const T r2 = u * u + v * v;
  const T f = T(1) + d[0] * r2 + d[1] * r2 * r2;
  pixel[0] = k[0] * f * u + skew * f * v + k[2];
  pixel[1] = k[1] * f * v + k[3];
}
}  // namespace internal

}  // namespace facies
