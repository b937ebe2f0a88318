#include "facies/capture/calibration.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "facies/core/error.h"
#include "projection.h"

namespace facies {
namespace {

std::string PointName(const std::vector<Correspondence>& points, size_t i) {
  return "point " + std::to_string(i) +
         (points[i].name.empty() ? "" : " ('" + points[i].name + "')");
}

void CheckPoints(const std::vector<Correspondence>& points) {
  if (points.size() < 6) {
    throw Error(
        "calibration needs at least 6 reference points (each gives 2 of the 11 "
        "unknowns' equations), got " +
        std::to_string(points.size()));
  }
  Eigen::Vector3d centroid = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].x_in_world.allFinite() || !points[i].pixel.allFinite())
      throw Error(PointName(points, i) + ": not a finite number");
    centroid += points[i].x_in_world;
  }
  centroid /= static_cast<double>(points.size());
  double scale = 0.0;
  for (const Correspondence& c : points) scale = std::max(scale, (c.x_in_world - centroid).norm());
  for (size_t i = 0; i < points.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      if ((points[i].x_in_world - points[j].x_in_world).norm() <= 1e-9 * std::max(scale, 1e-300)) {
        throw Error(PointName(points, i) + " duplicates " + PointName(points, j) +
                    ": the same 3D position twice");
      }
    }
  }
  Eigen::MatrixXd centred(points.size(), 3);
  for (size_t i = 0; i < points.size(); ++i)
    centred.row(i) = (points[i].x_in_world - centroid).transpose();
  const Eigen::Vector3d s = Eigen::JacobiSVD<Eigen::MatrixXd>(centred).singularValues();
  if (s(1) <= 1e-6 * s(0))
    throw Error("the reference points lie on one line: calibration needs points spread in 3D");
  if (s(2) <= 1e-6 * s(0)) {
    throw Error(
        "the reference points lie on one plane: the DLT needs points off that plane "
        "(add points at other depths)");
  }
}

// Hartley's normalisation: centroid to the origin, mean distance to sqrt(dimension).
template <int N>
Eigen::Matrix<double, N + 1, N + 1> Normaliser(const std::vector<Eigen::Matrix<double, N, 1>>& x) {
  Eigen::Matrix<double, N, 1> mean = Eigen::Matrix<double, N, 1>::Zero();
  for (const auto& p : x) mean += p;
  mean /= static_cast<double>(x.size());
  double distance = 0.0;
  for (const auto& p : x) distance += (p - mean).norm();
  distance /= static_cast<double>(x.size());
  const double s = std::sqrt(static_cast<double>(N)) / distance;
  Eigen::Matrix<double, N + 1, N + 1> t = Eigen::Matrix<double, N + 1, N + 1>::Identity();
  t.template topLeftCorner<N, N>() *= s;
  t.template topRightCorner<N, 1>() = -s * mean;
  return t;
}

double Rms(const Camera& camera, const std::vector<Correspondence>& points,
           std::vector<double>* residuals) {
  double sum = 0.0;
  if (residuals != nullptr) residuals->clear();
  for (const Correspondence& c : points) {
    const double e = (camera.Project(c.x_in_world) - c.pixel).norm();
    sum += e * e;
    if (residuals != nullptr) residuals->push_back(e);
  }
  return std::sqrt(sum / points.size());
}

// Reprojection error of one reference point; parameters: intrinsics (fx, fy, cx, cy, skew),
// pose (angle-axis, translation), distortion (k1, k2).
struct ReferenceReprojection {
  Eigen::Vector3d x;
  Eigen::Vector2d pixel;
  template <typename T>
  bool operator()(const T* k, const T* pose, const T* d, T* residual) const {
    const T point[3] = {T(x.x()), T(x.y()), T(x.z())};
    internal::PixelOfPose(k, k[4], pose, d, point, residual);
    residual[0] -= T(pixel.x());
    residual[1] -= T(pixel.y());
    return true;
  }
};

}  // namespace

void CalibrationOptions::Check() const {
  if (distortion && !refine) throw Error("distortion: needs refine (the DLT has no distortion)");
  if (max_iterations < 1) throw Error("max_iterations: must be at least 1");
}

std::string CalibrationSummary::BriefReport() const {
  char text[200];
  std::snprintf(text, sizeof text, "reprojection RMS %.3f px (DLT %.3f px), %d iterations, %.1f ms",
                final_rms, dlt_rms, iterations, seconds * 1000);
  return text;
}

Matrix34d DirectLinearTransform(const std::vector<Correspondence>& points) {
  CheckPoints(points);
  std::vector<Eigen::Vector3d> world;
  std::vector<Eigen::Vector2d> image;
  for (const Correspondence& c : points) {
    world.push_back(c.x_in_world);
    image.push_back(c.pixel);
  }
  const Eigen::Matrix4d tw = Normaliser<3>(world);
  const Eigen::Matrix3d ti = Normaliser<2>(image);
  const int n = static_cast<int>(points.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(2 * n, 12);
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector4d x = tw * world[i].homogeneous();
    const Eigen::Vector3d u = ti * image[i].homogeneous();
    // u x (P X) = 0: two independent rows per point.
    a.block<1, 4>(2 * i, 4) = -u.z() * x.transpose();
    a.block<1, 4>(2 * i, 8) = u.y() * x.transpose();
    a.block<1, 4>(2 * i + 1, 0) = u.z() * x.transpose();
    a.block<1, 4>(2 * i + 1, 8) = -u.x() * x.transpose();
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::VectorXd v = svd.matrixV().col(11);
  Matrix34d normalised;
  normalised << v.segment<4>(0).transpose(), v.segment<4>(4).transpose(),
      v.segment<4>(8).transpose();
  return ti.inverse() * normalised * tw;
}

Camera Calibrate(const std::vector<Correspondence>& points, const CalibrationOptions& options,
                 CalibrationSummary* summary) {
  options.Check();
  const auto started = std::chrono::steady_clock::now();
  Camera camera = Camera::FromProjection(DirectLinearTransform(points));
  const double dlt_rms = Rms(camera, points, nullptr);
  int iterations = 0;
  if (options.refine) {
    double k[5] = {camera.intrinsics.fx, camera.intrinsics.fy, camera.intrinsics.cx,
                   camera.intrinsics.cy, options.zero_skew ? 0.0 : camera.intrinsics.skew};
    double pose[6];
    ceres::RotationMatrixToAngleAxis(
        ceres::ColumnMajorAdapter3x3(static_cast<const double*>(camera.rotation.data())), pose);
    for (int i = 0; i < 3; ++i) pose[3 + i] = camera.translation(i);
    double d[2] = {0.0, 0.0};
    ceres::Problem problem;
    for (const Correspondence& c : points) {
      problem.AddResidualBlock(new ceres::AutoDiffCostFunction<ReferenceReprojection, 2, 5, 6, 2>(
                                   new ReferenceReprojection{c.x_in_world, c.pixel}),
                               nullptr, k, pose, d);
    }
    if (options.zero_skew) problem.SetManifold(k, new ceres::SubsetManifold(5, {4}));
    if (!options.distortion) problem.SetParameterBlockConstant(d);
    ceres::Solver::Options solver;
    solver.linear_solver_type = ceres::DENSE_QR;
    solver.max_num_iterations = options.max_iterations;
    solver.function_tolerance = 1e-12;
    solver.parameter_tolerance = 1e-12;
    ceres::Solver::Summary result;
    ceres::Solve(solver, &problem, &result);
    iterations = static_cast<int>(result.iterations.size());
    Camera refined = camera;
    refined.intrinsics = {k[0], k[1], k[2], k[3], k[4]};
    ceres::AngleAxisToRotationMatrix(pose, ceres::ColumnMajorAdapter3x3(refined.rotation.data()));
    refined.translation = Eigen::Vector3d(pose[3], pose[4], pose[5]);
    refined.distortion = {d[0], d[1]};
    camera = refined;
  }
  if (summary != nullptr) {
    summary->dlt_rms = dlt_rms;
    summary->final_rms = Rms(camera, points, &summary->residuals);
    summary->iterations = iterations;
    summary->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  return camera;
}

}  // namespace facies
