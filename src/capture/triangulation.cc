#include "facies/capture/triangulation.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <random>

#include "facies/core/error.h"

namespace facies {
namespace {

// Each view's two equations: (x p3 - p1) . X = 0 and (y p3 - p2) . X = 0, for X = (x, 1).
Eigen::MatrixXd LinearSystem(const std::vector<Camera>& cameras,
                             const std::vector<Observation>& observations,
                             const std::vector<int>& use) {
  Eigen::MatrixXd a(2 * use.size(), 4);
  for (size_t k = 0; k < use.size(); ++k) {
    const Observation& o = observations[use[k]];
    const Camera& camera = cameras[o.camera];
    // The equations are linear in the undistorted pixel: undo the distortion first (one
    // fixed-point pass suffices for the small k1, k2 of real lenses; exact when zero).
    Eigen::Vector2d pixel = o.pixel;
    if (camera.distortion.k1 != 0.0 || camera.distortion.k2 != 0.0) {
      const Eigen::Matrix3d k_inverse = camera.intrinsics.K().inverse();
      const Eigen::Vector3d distorted = k_inverse * o.pixel.homogeneous();
      Eigen::Vector2d n = distorted.head<2>();
      for (int i = 0; i < 10; ++i) {
        const double r2 = n.squaredNorm();
        n = distorted.head<2>() / (1 + camera.distortion.k1 * r2 + camera.distortion.k2 * r2 * r2);
      }
      pixel = (camera.intrinsics.K() * n.homogeneous()).head<2>();
    }
    const Matrix34d p = camera.Projection();
    // Rows scaled to unit norm so that every view weighs alike.
    Eigen::RowVector4d r0 = pixel.x() * p.row(2) - p.row(0);
    Eigen::RowVector4d r1 = pixel.y() * p.row(2) - p.row(1);
    a.row(2 * k) = r0 / r0.head<3>().norm();
    a.row(2 * k + 1) = r1 / r1.head<3>().norm();
  }
  return a;
}

Eigen::Vector3d SolveLinear(const Eigen::MatrixXd& a, TriangulationMethod method) {
  if (method == TriangulationMethod::kNormalEquations) {
    const Eigen::MatrixXd m = a.leftCols<3>();
    const Eigen::VectorXd b = -a.col(3);
    return (m.transpose() * m).ldlt().solve(m.transpose() * b);
  }
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(a, Eigen::ComputeFullV);
  const Eigen::Vector4d x = svd.matrixV().col(3);
  return x.head<3>() / x(3);
}

struct PointReprojection {
  Camera camera;
  Eigen::Vector2d pixel;
  template <typename T>
  bool operator()(const T* x, T* residual) const {
    const Eigen::Matrix<T, 3, 1> p = camera.rotation.cast<T>() * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(x) +
                                     camera.translation.cast<T>();
    const T u = p.x() / p.z(), v = p.y() / p.z();
    const T r2 = u * u + v * v;
    const T f = T(1) + T(camera.distortion.k1) * r2 + T(camera.distortion.k2) * r2 * r2;
    const Intrinsics& k = camera.intrinsics;
    residual[0] = T(k.fx) * f * u + T(k.skew) * f * v + T(k.cx) - T(pixel.x());
    residual[1] = T(k.fy) * f * v + T(k.cy) - T(pixel.y());
    return true;
  }
};

Eigen::Vector3d Refine(const std::vector<Camera>& cameras, const std::vector<Observation>& obs,
                       const std::vector<int>& use, Eigen::Vector3d x) {
  ceres::Problem problem;
  for (int i : use) {
    problem.AddResidualBlock(new ceres::AutoDiffCostFunction<PointReprojection, 2, 3>(
                                 new PointReprojection{cameras[obs[i].camera], obs[i].pixel}),
                             nullptr, x.data());
  }
  ceres::Solver::Options options;
  options.linear_solver_type = ceres::DENSE_QR;
  options.max_num_iterations = 50;
  ceres::Solver::Summary summary;
  ceres::Solve(options, &problem, &summary);
  return x;
}

}  // namespace

const char* ToString(TriangulationMethod method) {
  return method == TriangulationMethod::kSvd ? "svd" : "normal-equations";
}

void TriangulationOptions::Check() const {
  if (!(min_angle_deg >= 0 && min_angle_deg < 180)) throw Error("min_angle_deg: expected 0..180");
  if (!(inlier_px > 0)) throw Error("inlier_px: must be positive");
  if (ransac_iterations < 1) throw Error("ransac_iterations: must be at least 1");
}

double TriangulatedPoint::RmsResidual() const {
  double sum = 0.0;
  int n = 0;
  for (int i : inliers) sum += residuals[i] * residuals[i], ++n;
  return n > 0 ? std::sqrt(sum / n) : 0.0;
}

TriangulatedPoint Triangulate(const std::vector<Camera>& cameras,
                              const std::vector<Observation>& observations,
                              const TriangulationOptions& options) {
  options.Check();
  if (observations.size() < 2)
    throw Error("triangulation needs the point in at least 2 photos, got " +
                std::to_string(observations.size()));
  for (size_t i = 0; i < observations.size(); ++i) {
    if (observations[i].camera < 0 || observations[i].camera >= static_cast<int>(cameras.size()))
      throw Error("observation " + std::to_string(i) + ": camera " +
                  std::to_string(observations[i].camera) + " does not exist");
    if (!observations[i].pixel.allFinite())
      throw Error("observation " + std::to_string(i) + ": pixel is not finite");
  }
  std::vector<int> all(observations.size());
  for (size_t i = 0; i < all.size(); ++i) all[i] = static_cast<int>(i);
  auto residual = [&](const Eigen::Vector3d& x, int i) {
    return (cameras[observations[i].camera].Project(x) - observations[i].pixel).norm();
  };

  TriangulatedPoint out;
  out.inliers = all;
  if (options.ransac && observations.size() > 2) {
    std::mt19937_64 rng(options.seed);
    std::uniform_int_distribution<size_t> pick(0, observations.size() - 1);
    std::vector<int> best;
    for (int it = 0; it < options.ransac_iterations; ++it) {
      const int a = static_cast<int>(pick(rng));
      int b = static_cast<int>(pick(rng));
      if (a == b) continue;
      const Eigen::Vector3d x = SolveLinear(LinearSystem(cameras, observations, {a, b}), options.method);
      std::vector<int> agree;
      for (int i : all) {
        if (cameras[observations[i].camera].InFront(x) && residual(x, i) < options.inlier_px)
          agree.push_back(i);
      }
      if (agree.size() > best.size()) best = agree;
    }
    if (best.size() >= 2) out.inliers = best;
  }
  Eigen::Vector3d x = SolveLinear(LinearSystem(cameras, observations, out.inliers), options.method);
  if (options.refine) x = Refine(cameras, observations, out.inliers, x);
  out.x_in_world = x;
  for (int i : all) out.residuals.push_back(residual(x, i));
  for (int i : out.inliers) {
    const Camera& camera = cameras[observations[i].camera];
    if (!camera.InFront(x)) out.behind = true;
    for (int j : out.inliers) {
      if (j <= i) continue;
      const Eigen::Vector3d ri = (x - camera.Centre()).normalized();
      const Eigen::Vector3d rj = (x - cameras[observations[j].camera].Centre()).normalized();
      const double angle = std::acos(std::clamp(ri.dot(rj), -1.0, 1.0)) * 180.0 / M_PI;
      out.angle_deg = std::max(out.angle_deg, angle);
    }
  }
  out.small_angle = out.angle_deg < options.min_angle_deg;
  return out;
}

}  // namespace facies
