#include "facies/capture/point_triangulation.h"

#include <ceres/ceres.h>
#include <ceres/rotation.h>

#include <Eigen/Dense>
#include <algorithm>
#include <array>
#include <cmath>
#include <random>

#include "facies/core/check.h"
#include "facies/core/error.h"
#include "projection.h"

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
    const Eigen::Matrix<T, 3, 1> p =
        camera.rotation.cast<T>() * Eigen::Map<const Eigen::Matrix<T, 3, 1>>(x) +
        camera.translation.cast<T>();
    const Intrinsics& i = camera.intrinsics;
    const T k[4] = {T(i.fx), T(i.fy), T(i.cx), T(i.cy)};
    const T d[2] = {T(camera.distortion.k1), T(camera.distortion.k2)};
    internal::PixelOf(p.data(), k, T(i.skew), d, residual);
    residual[0] -= T(pixel.x());
    residual[1] -= T(pixel.y());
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

TriangulatedPoint TriangulatePoint(const std::vector<Camera>& cameras,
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
      const Eigen::Vector3d x =
          SolveLinear(LinearSystem(cameras, observations, {a, b}), options.method);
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

namespace {

// The solve for four points from their A^T A entries, one per lane: the inhomogeneous least
// squares M x = -(s03, s13, s23) by Cramer's rule, and for kSvd the homogeneous solution, A's
// least right singular vector = A^T A's least eigenvector, by two steps of inverse iteration
// from the inhomogeneous one through A^T A = L D L^T.
void SolveNormal4(const Eigen::Array4d& s00, const Eigen::Array4d& s01, const Eigen::Array4d& s02,
                  const Eigen::Array4d& s03, const Eigen::Array4d& s11, const Eigen::Array4d& s12,
                  const Eigen::Array4d& s13, const Eigen::Array4d& s22, const Eigen::Array4d& s23,
                  const Eigen::Array4d& s33, TriangulationMethod method, Eigen::Vector3d* out) {
  using A = Eigen::Array4d;
  const A c00 = s11 * s22 - s12 * s12, c01 = s02 * s12 - s01 * s22, c02 = s01 * s12 - s02 * s11,
          c11 = s00 * s22 - s02 * s02, c12 = s01 * s02 - s00 * s12, c22 = s00 * s11 - s01 * s01;
  const A inverse_det = (s00 * c00 + s01 * c01 + s02 * c02).inverse();
  A x = -(c00 * s03 + c01 * s13 + c02 * s23) * inverse_det;
  A y = -(c01 * s03 + c11 * s13 + c12 * s23) * inverse_det;
  A z = -(c02 * s03 + c12 * s13 + c22 * s23) * inverse_det;
  if (method == TriangulationMethod::kSvd) {
    const A& d0 = s00;
    const A l10 = s01 / d0, l20 = s02 / d0, l30 = s03 / d0;
    const A d1 = s11 - l10 * l10 * d0;
    const A l21 = (s12 - l20 * l10 * d0) / d1, l31 = (s13 - l30 * l10 * d0) / d1;
    const A d2 = s22 - l20 * l20 * d0 - l21 * l21 * d1;
    const A l32 = (s23 - l30 * l20 * d0 - l31 * l21 * d1) / d2;
    const A d3 = s33 - l30 * l30 * d0 - l31 * l31 * d1 - l32 * l32 * d2;
    A h0 = x, h1 = y, h2 = z, h3 = A::Ones();
    for (int it = 0; it < 2; ++it) {
      const A scale = (h0 * h0 + h1 * h1 + h2 * h2 + h3 * h3).rsqrt();
      const A y0 = h0 * scale, y1 = h1 * scale - l10 * y0, y2 = h2 * scale - l20 * y0 - l21 * y1,
              y3 = h3 * scale - l30 * y0 - l31 * y1 - l32 * y2;
      h3 = y3 / d3;
      h2 = y2 / d2 - l32 * h3;
      h1 = y1 / d1 - l21 * h2 - l31 * h3;
      h0 = y0 / d0 - l10 * h1 - l20 * h2 - l30 * h3;
    }
    // Lanes whose A^T A is singular to rounding keep the (then exact) inhomogeneous solution.
    const auto regular = d3 > 1e-15 * (s00 + s11 + s22 + s33);
    const A w = h3.inverse();
    x = regular.select(h0 * w, x);
    y = regular.select(h1 * w, y);
    z = regular.select(h2 * w, z);
  }
  for (int k = 0; k < 4; ++k) out[k] = Eigen::Vector3d(x[k], y[k], z[k]);
}

}  // namespace

// Built twice, for AVX2 with FMA and for the baseline x86-64, picked at load time (GCC
// function multiversioning): the accumulation is multiply-adds.
__attribute__((target_clones("arch=x86-64-v3", "default"))) void TriangulateLinear(
    const std::vector<Matrix34d>& projections, const double* pixels, size_t num_points,
    TriangulationMethod method, Eigen::Vector3d* points) {
  const size_t views = projections.size();
  FACIES_CHECK(views >= 2);
  // The projections' rows as plain arrays (the inner loop is scalar code the compiler keeps
  // in registers).
  std::vector<std::array<double, 12>> p(views);
  for (size_t v = 0; v < views; ++v) {
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 4; ++c) p[v][4 * r + c] = projections[v](r, c);
    }
  }
  // Four points at a time, one per SIMD lane (Eigen's fixed-size arrays): the four rows of
  // pixels from `xy` on.
  using Lanes = Eigen::Array<double, 4, 1>;
  const size_t stride = 2 * views;
  auto four = [&](const double* xy, Eigen::Vector3d* out) {
    Lanes t00 = Lanes::Zero(), t01 = t00, t02 = t00, t03 = t00, t11 = t00, t12 = t00, t13 = t00,
          t22 = t00, t23 = t00, t33 = t00;
    for (size_t v = 0; v < views; ++v) {
      const double* m = p[v].data();
      const Lanes x0(xy[2 * v], xy[stride + 2 * v], xy[2 * stride + 2 * v], xy[3 * stride + 2 * v]);
      const Lanes y0(xy[2 * v + 1], xy[stride + 2 * v + 1], xy[2 * stride + 2 * v + 1],
                     xy[3 * stride + 2 * v + 1]);
      const Lanes a0 = x0 * m[8] - m[0], a1 = x0 * m[9] - m[1], a2 = x0 * m[10] - m[2],
                  a3 = x0 * m[11] - m[3];
      const Lanes b0 = y0 * m[8] - m[4], b1 = y0 * m[9] - m[5], b2 = y0 * m[10] - m[6],
                  b3 = y0 * m[11] - m[7];
      // Both rows of the view scaled to unit length in their first three entries, with one
      // division for the two.
      const Lanes na = a0 * a0 + a1 * a1 + a2 * a2, nb = b0 * b0 + b1 * b1 + b2 * b2;
      const Lanes inverse = (na * nb).inverse();
      const Lanes wa = nb * inverse, wb = na * inverse;
      const Lanes ua0 = wa * a0, ua1 = wa * a1, ua2 = wa * a2, ua3 = wa * a3;
      const Lanes ub0 = wb * b0, ub1 = wb * b1, ub2 = wb * b2, ub3 = wb * b3;
      t00 += ua0 * a0 + ub0 * b0, t01 += ua0 * a1 + ub0 * b1, t02 += ua0 * a2 + ub0 * b2;
      t03 += ua0 * a3 + ub0 * b3, t11 += ua1 * a1 + ub1 * b1, t12 += ua1 * a2 + ub1 * b2;
      t13 += ua1 * a3 + ub1 * b3, t22 += ua2 * a2 + ub2 * b2, t23 += ua2 * a3 + ub2 * b3;
      t33 += ua3 * a3 + ub3 * b3;
    }
    SolveNormal4(t00, t01, t02, t03, t11, t12, t13, t22, t23, t33, method, out);
  };
  size_t i = 0;
  for (; i + 4 <= num_points; i += 4) four(pixels + stride * i, points + i);
  if (i < num_points) {
    // The last one to three points, copied with the last repeated into the spare lanes.
    std::vector<double> rows(4 * stride);
    for (size_t k = 0; k < 4; ++k) {
      const double* from = pixels + stride * std::min(i + k, num_points - 1);
      std::copy(from, from + stride, rows.begin() + stride * k);
    }
    Eigen::Vector3d out[4];
    four(rows.data(), out);
    std::copy(out, out + (num_points - i), points + i);
  }
}

}  // namespace facies
