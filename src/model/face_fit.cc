#include "facies/model/face_fit.h"

#include <Eigen/Dense>
#include <Eigen/Geometry>
#include <chrono>
#include <cmath>
#include <cstdio>

#include "facies/core/error.h"
#include "facies/core/names.h"

namespace facies {

void FaceFitOptions::Check() const {
  if (!(regularization >= 0)) throw Error("regularization: must not be negative");
  if (iterations < 1) throw Error("iterations: must be at least 1");
}

std::string FaceFitSummary::BriefReport() const {
  char text[200];
  std::snprintf(text, sizeof text,
                "landmark RMS: %.3f after the similarity, %.3f after the identity fit, %.3f "
                "after the correction (measured units); scale %.4f per cm; %.0f ms",
                rms_similarity, rms_model, rms_final, scale, seconds * 1000);
  return text;
}

namespace {

// The points' positions on `positions`.
Eigen::Matrix3Xd SurfacePositions(const std::vector<MeasuredSurfacePoint>& points,
                                  const Positions& positions) {
  Eigen::Matrix3Xd out(3, points.size());
  for (size_t i = 0; i < points.size(); ++i) {
    Eigen::Vector3d p = Eigen::Vector3d::Zero();
    for (size_t k = 0; k < points[i].vertices.size(); ++k)
      p += points[i].weights[k] * positions.row(points[i].vertices[k]).cast<double>().transpose();
    out.col(i) = p;
  }
  return out;
}

void CheckPoints(const std::vector<MeasuredSurfacePoint>& points, int vertices) {
  if (points.size() < 4)
    throw Error("fitting a head needs at least 4 measured points, got " +
                std::to_string(points.size()));
  for (size_t i = 0; i < points.size(); ++i) {
    const MeasuredSurfacePoint& p = points[i];
    const std::string where = "measured point " + std::to_string(i);
    if (p.vertices.empty() || p.vertices.size() != p.weights.size())
      throw Error(where + ": needs as many weights as vertices, and at least one");
    double sum = 0.0;
    for (size_t k = 0; k < p.vertices.size(); ++k) {
      if (p.vertices[k] < 0 || p.vertices[k] >= vertices)
        throw Error(where + ": vertex " + std::to_string(p.vertices[k]) + " is not in 0.." +
                    std::to_string(vertices - 1));
      if (!(p.weights[k] >= 0.0f)) throw Error(where + ": weights must not be negative");
      sum += p.weights[k];
    }
    if (std::abs(sum - 1.0) > 1e-3) throw Error(where + ": weights must sum to 1");
    if (!p.x.allFinite()) throw Error(where + ": not finite");
  }
}

}  // namespace

void WarpThroughPoints(const std::vector<MeasuredSurfacePoint>& points, Mesh* mesh) {
  CheckPoints(points, mesh->NumVertices());
  // d(p) = sum_j c_j |p - p_j| + B p + b, interpolating the points' residuals (the 3D
  // biharmonic spline, smooth and with no radius to choose).
  const int n = static_cast<int>(points.size());
  const Eigen::Matrix3Xd centres = SurfacePositions(points, mesh->positions);
  const int size = n + 4;
  Eigen::MatrixXd system = Eigen::MatrixXd::Zero(size, size);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, 3);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) system(i, j) = (centres.col(i) - centres.col(j)).norm();
    system(i, n) = system(n, i) = 1.0;
    for (int k = 0; k < 3; ++k) system(i, n + 1 + k) = system(n + 1 + k, i) = centres(k, i);
    rhs.row(i) = (points[i].x - centres.col(i)).transpose();
  }
  const Eigen::MatrixXd coefficients = system.fullPivLu().solve(rhs);
  for (int v = 0; v < mesh->NumVertices(); ++v) {
    const Eigen::Vector3d p = mesh->positions.row(v).cast<double>().transpose();
    Eigen::Vector3d d = coefficients.row(n).transpose();
    for (int k = 0; k < 3; ++k) d += coefficients.row(n + 1 + k).transpose() * p(k);
    for (int j = 0; j < n; ++j) d += coefficients.row(j).transpose() * (p - centres.col(j)).norm();
    mesh->positions.row(v) = (p + d).cast<float>().transpose();
  }
}

Mesh FitPersonalHead(const MorphableHead& model, const std::vector<MeasuredLandmark>& landmarks,
                     const FaceFitOptions& options, FaceFitSummary* summary) {
  const Mesh& neutral = model.neutral();
  if (landmarks.size() < 4)
    throw Error("fitting a head needs at least 4 measured landmarks, got " +
                std::to_string(landmarks.size()));
  std::vector<std::string> known;
  for (const Landmark& l : neutral.landmarks) known.push_back(l.name);
  std::vector<MeasuredSurfacePoint> points;
  for (size_t i = 0; i < landmarks.size(); ++i) {
    const Landmark* l = neutral.FindLandmark(landmarks[i].name);
    if (l == nullptr) throw Error(UnknownNameMessage("landmark", landmarks[i].name, known));
    for (size_t j = 0; j < i; ++j) {
      if (landmarks[j].name == landmarks[i].name)
        throw Error("landmark '" + landmarks[i].name + "' is measured twice");
    }
    if (!landmarks[i].x.allFinite())
      throw Error("landmark '" + landmarks[i].name + "': not finite");
    points.push_back({{l->vertex}, {1.0f}, landmarks[i].x});
  }
  return FitPersonalHead(model, points, options, summary);
}

Mesh FitPersonalHead(const MorphableHead& model, const std::vector<MeasuredSurfacePoint>& points,
                     const FaceFitOptions& options, FaceFitSummary* summary) {
  options.Check();
  const auto started = std::chrono::steady_clock::now();
  const Mesh& neutral = model.neutral();
  CheckPoints(points, neutral.NumVertices());
  const int n = static_cast<int>(points.size());
  Eigen::Matrix3Xd measured(3, n);
  for (int i = 0; i < n; ++i) measured.col(i) = points[i].x;
  // The model at the points: neutral N (3n) and modes M (3n x K).
  const int modes = model.NumModes();
  Eigen::VectorXd base(3 * n);
  Eigen::MatrixXd m = Eigen::MatrixXd::Zero(3 * n, modes);
  const Eigen::Matrix3Xd rest = SurfacePositions(points, neutral.positions);
  for (int i = 0; i < n; ++i) {
    base.segment<3>(3 * i) = rest.col(i);
    for (size_t k = 0; k < points[i].vertices.size(); ++k)
      m.middleRows(3 * i, 3) +=
          points[i].weights[k] *
          model.modes().middleRows(3 * points[i].vertices[k], 3).cast<double>();
  }
  const Eigen::MatrixXd normal =
      m.transpose() * m + options.regularization * Eigen::MatrixXd::Identity(modes, modes);
  const Eigen::LDLT<Eigen::MatrixXd> solver(normal);
  Eigen::VectorXd w = Eigen::VectorXd::Zero(modes);
  Eigen::Matrix4d world_from_model = Eigen::Matrix4d::Identity();
  auto model_points = [&] {
    const Eigen::VectorXd p = base + m * w;
    return Eigen::Map<const Eigen::Matrix3Xd>(p.data(), 3, n).eval();
  };
  auto rms = [&](const Eigen::Matrix3Xd& p) {
    const Eigen::Matrix3Xd world = (world_from_model.topLeftCorner<3, 3>() * p).colwise() +
                                   world_from_model.topRightCorner<3, 1>();
    return std::sqrt((world - measured).squaredNorm() / n);
  };
  double rms_similarity = 0.0;
  for (int it = 0; it < options.iterations; ++it) {
    world_from_model = Eigen::umeyama(model_points(), measured, /*with_scaling=*/true);
    if (it == 0) rms_similarity = rms(model_points());
    // The measured points in the model's frame, then the identity that reaches them.
    const Eigen::Matrix3d a = world_from_model.topLeftCorner<3, 3>();
    const Eigen::Matrix3Xd in_model =
        a.inverse() * (measured.colwise() - world_from_model.topRightCorner<3, 1>());
    const Eigen::VectorXd target = Eigen::Map<const Eigen::VectorXd>(in_model.data(), 3 * n);
    w = solver.solve(m.transpose() * (target - base));
  }
  world_from_model = Eigen::umeyama(model_points(), measured, true);
  const double rms_model = rms(model_points());

  Mesh out = model.Apply(w.cast<float>());
  const Eigen::Matrix3d a = world_from_model.topLeftCorner<3, 3>();
  const Eigen::Vector3d t = world_from_model.topRightCorner<3, 1>();
  const double scale = std::cbrt(a.determinant());
  // Into the measured frame.
  for (int v = 0; v < out.NumVertices(); ++v) {
    const Eigen::Vector3d p = a * out.positions.row(v).cast<double>().transpose() + t;
    out.positions.row(v) = p.cast<float>().transpose();
  }
  if (options.correct) WarpThroughPoints(points, &out);
  if (neutral.meters_per_unit > 0) out.meters_per_unit = neutral.meters_per_unit / scale;
  if (summary != nullptr) {
    summary->rms_similarity = rms_similarity;
    summary->rms_model = rms_model;
    summary->rms_final =
        std::sqrt((SurfacePositions(points, out.positions) - measured).squaredNorm() / n);
    summary->scale = scale;
    summary->weights = w.cast<float>();
    summary->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  return out;
}

}  // namespace facies
