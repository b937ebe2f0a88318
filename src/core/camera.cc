#include "facies/core/camera.h"

#include <Eigen/Dense>
#include <cmath>

#include "facies/core/error.h"

namespace facies {

Eigen::Matrix3d Intrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx, skew, cx, 0, fy, cy, 0, 0, 1;
  return k;
}

Matrix34d Camera::Projection() const {
  Matrix34d rt;
  rt << rotation, translation;
  return intrinsics.K() * rt;
}

Eigen::Vector3d Camera::ToCamera(const Eigen::Vector3d& x_in_world) const {
  return rotation * x_in_world + translation;
}

Eigen::Vector2d Camera::Project(const Eigen::Vector3d& x_in_world) const {
  const Eigen::Vector3d p = ToCamera(x_in_world);
  const double k[4] = {intrinsics.fx, intrinsics.fy, intrinsics.cx, intrinsics.cy};
  const double d[2] = {distortion.k1, distortion.k2};
  Eigen::Vector2d pixel;
  internal::PixelOf(p.data(), k, intrinsics.skew, d, pixel.data());
  return pixel;
}

Eigen::Vector3d Camera::Centre() const { return -rotation.transpose() * translation; }

Camera Camera::FromProjection(const Matrix34d& projection) {
  Matrix34d p = projection;
  const Eigen::Matrix3d m = p.leftCols<3>();
  const double det = m.determinant();
  if (!std::isfinite(det) || !(std::abs(det) > 1e-12 * std::pow(m.norm(), 3)))
    throw Error("the projection's left 3x3 block is singular: not a finite camera");
  // P and -P are the same camera; choose the sign that makes det(R) = +1 (det K > 0).
  if (det < 0) p = -p;
  // RQ decomposition of M = K R through the QR decomposition of the flipped transpose:
  // with J the exchange matrix, (J M)^T = Q' R' gives M = (J R'^T J) (J Q'^T).
  Eigen::Matrix3d j = Eigen::Matrix3d::Zero();
  j(0, 2) = j(1, 1) = j(2, 0) = 1.0;
  const Eigen::Matrix3d flipped = (j * p.leftCols<3>()).transpose();
  const Eigen::HouseholderQR<Eigen::Matrix3d> qr(flipped);
  const Eigen::Matrix3d q_prime = qr.householderQ();
  const Eigen::Matrix3d r_prime = qr.matrixQR().triangularView<Eigen::Upper>();
  Eigen::Matrix3d k = j * r_prime.transpose() * j;
  Eigen::Matrix3d r = j * q_prime.transpose();
  // Make K's diagonal positive: K D and D R with D = diag(sign(K_ii)).
  for (int i = 0; i < 3; ++i) {
    if (k(i, i) < 0) {
      k.col(i) = -k.col(i);
      r.row(i) = -r.row(i);
    }
  }
  const Eigen::Vector3d t = k.triangularView<Eigen::Upper>().solve(p.col(3));
  const double scale = k(2, 2);
  k /= scale;
  Camera camera;
  camera.intrinsics = {k(0, 0), k(1, 1), k(0, 2), k(1, 2), k(0, 1)};
  camera.rotation = r;
  camera.translation = t;
  return camera;
}

Camera Camera::LookAt(const Intrinsics& intrinsics, const Eigen::Vector3d& eye,
                      const Eigen::Vector3d& target, const Eigen::Vector3d& up) {
  const Eigen::Vector3d z = (target - eye).normalized();  // forward
  const Eigen::Vector3d x = z.cross(up).normalized();     // right in the image
  const Eigen::Vector3d y = z.cross(x);                   // down in the image
  Camera camera;
  camera.intrinsics = intrinsics;
  camera.rotation.row(0) = x.transpose();
  camera.rotation.row(1) = y.transpose();
  camera.rotation.row(2) = z.transpose();
  camera.translation = -camera.rotation * eye;
  return camera;
}

}  // namespace facies
