#include "facies/capture/bundle_adjustment.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "facies/core/error.h"
#include "projection.h"

namespace facies {
namespace {

// Parameters per camera: intrinsics (fx, fy, cx, cy), pose (angle-axis, translation),
// distortion (k1, k2); the skew stays as it was.
struct Reprojection {
  Eigen::Vector2d pixel;
  double skew;
  template <typename T>
  bool operator()(const T* k, const T* pose, const T* d, const T* x, T* residual) const {
    internal::PixelOfPose(k, T(skew), pose, d, x, residual);
    residual[0] -= T(pixel.x());
    residual[1] -= T(pixel.y());
    return true;
  }
};

double Rms(const std::vector<PointObservation>& observations, const std::vector<Camera>& cameras,
           const std::vector<Eigen::Vector3d>& points) {
  double sum = 0.0;
  for (const PointObservation& o : observations)
    sum += (cameras[o.camera].Project(points[o.point]) - o.pixel).squaredNorm();
  return observations.empty() ? 0.0 : std::sqrt(sum / observations.size());
}

}  // namespace

void BundleOptions::Check() const {
  if (max_iterations < 1) throw Error("max_iterations: must be at least 1");
}

std::string BundleSummary::BriefReport() const {
  char text[200];
  std::snprintf(text, sizeof text,
                "bundle adjustment: RMS %.3f px -> %.3f px over %d observations, %d iterations, "
                "%.1f ms",
                initial_rms, final_rms, observations, iterations, seconds * 1000);
  return text;
}

BundleSummary BundleAdjust(const std::vector<PointObservation>& observations,
                           std::vector<Camera>* cameras, std::vector<Eigen::Vector3d>* points,
                           const BundleOptions& options) {
  options.Check();
  const auto started = std::chrono::steady_clock::now();
  for (size_t i = 0; i < observations.size(); ++i) {
    const PointObservation& o = observations[i];
    if (o.camera < 0 || o.camera >= static_cast<int>(cameras->size()) || o.point < 0 ||
        o.point >= static_cast<int>(points->size())) {
      throw Error("observation " + std::to_string(i) + ": camera " + std::to_string(o.camera) +
                  " or point " + std::to_string(o.point) + " does not exist");
    }
  }
  for (int p : options.fixed_points) {
    if (p < 0 || p >= static_cast<int>(points->size()))
      throw Error("fixed_points: point " + std::to_string(p) + " does not exist");
  }
  if (options.fixed_points.size() < 3 && cameras->size() < 2)
    throw Error("bundle adjustment needs two cameras, or three fixed points, to fix the gauge");
  BundleSummary summary;
  summary.observations = static_cast<int>(observations.size());
  summary.initial_rms = Rms(observations, *cameras, *points);

  const size_t n = cameras->size();
  std::vector<std::array<double, 4>> k(n);
  std::vector<std::array<double, 6>> pose(n);
  std::vector<std::array<double, 2>> d(n);
  for (size_t c = 0; c < n; ++c) {
    const Camera& camera = (*cameras)[c];
    k[c] = {camera.intrinsics.fx, camera.intrinsics.fy, camera.intrinsics.cx, camera.intrinsics.cy};
    ceres::RotationMatrixToAngleAxis(
        ceres::ColumnMajorAdapter3x3(static_cast<const double*>(camera.rotation.data())),
        pose[c].data());
    for (int i = 0; i < 3; ++i) pose[c][3 + i] = camera.translation(i);
    d[c] = {camera.distortion.k1, camera.distortion.k2};
  }
  ceres::Problem problem;
  for (const PointObservation& o : observations) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<Reprojection, 2, 4, 6, 2, 3>(
                                 new Reprojection{o.pixel, (*cameras)[o.camera].intrinsics.skew}),
                             nullptr, k[o.camera].data(), pose[o.camera].data(), d[o.camera].data(),
                             (*points)[o.point].data());
  }
  for (size_t c = 0; c < n; ++c) {
    if (!problem.HasParameterBlock(pose[c].data())) continue;
    if (!options.refine_intrinsics) problem.SetParameterBlockConstant(k[c].data());
    if (!options.refine_distortion) problem.SetParameterBlockConstant(d[c].data());
  }
  for (int p : options.fixed_points) {
    if (problem.HasParameterBlock((*points)[p].data()))
      problem.SetParameterBlockConstant((*points)[p].data());
  }
  if (options.fixed_points.size() < 3) {
    // The gauge: the first camera's pose, and the second camera's translation along the
    // coordinate where it is largest (its distance, in effect) stay as given.
    if (problem.HasParameterBlock(pose[0].data()))
      problem.SetParameterBlockConstant(pose[0].data());
    if (n > 1 && problem.HasParameterBlock(pose[1].data())) {
      int largest = 3;
      for (int i = 4; i < 6; ++i) {
        if (std::abs(pose[1][i]) > std::abs(pose[1][largest])) largest = i;
      }
      problem.SetManifold(pose[1].data(), new ceres::SubsetManifold(6, {largest}));
    }
  }
  ceres::Solver::Options solver;
  solver.linear_solver_type = ceres::DENSE_SCHUR;
  solver.max_num_iterations = options.max_iterations;
  solver.function_tolerance = 1e-10;
  ceres::Solver::Summary result;
  ceres::Solve(solver, &problem, &result);
  for (size_t c = 0; c < n; ++c) {
    Camera& camera = (*cameras)[c];
    camera.intrinsics.fx = k[c][0];
    camera.intrinsics.fy = k[c][1];
    camera.intrinsics.cx = k[c][2];
    camera.intrinsics.cy = k[c][3];
    ceres::AngleAxisToRotationMatrix(pose[c].data(),
                                     ceres::ColumnMajorAdapter3x3(camera.rotation.data()));
    camera.translation = Eigen::Vector3d(pose[c][3], pose[c][4], pose[c][5]);
    camera.distortion = {d[c][0], d[c][1]};
  }
  summary.final_rms = Rms(observations, *cameras, *points);
  summary.iterations = static_cast<int>(result.iterations.size());
  summary.seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return summary;
}

}  // namespace facies
