#include "facies/capture/face_fit.h"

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

Mesh FitPersonalHead(const MorphableHead& model, const std::vector<MeasuredLandmark>& landmarks,
                     const FaceFitOptions& options, FaceFitSummary* summary) {
  options.Check();
  const auto started = std::chrono::steady_clock::now();
  const Mesh& neutral = model.neutral();
  if (landmarks.size() < 4)
    throw Error("fitting a head needs at least 4 measured landmarks, got " +
                std::to_string(landmarks.size()));
  std::vector<std::string> known;
  for (const Landmark& l : neutral.landmarks) known.push_back(l.name);
  const int n = static_cast<int>(landmarks.size());
  std::vector<int> vertex(n);
  Eigen::Matrix3Xd measured(3, n);
  for (int i = 0; i < n; ++i) {
    const Landmark* l = neutral.FindLandmark(landmarks[i].name);
    if (l == nullptr) throw Error(UnknownNameMessage("landmark", landmarks[i].name, known));
    for (int j = 0; j < i; ++j) {
      if (landmarks[j].name == landmarks[i].name)
        throw Error("landmark '" + landmarks[i].name + "' is measured twice");
    }
    if (!landmarks[i].x.allFinite())
      throw Error("landmark '" + landmarks[i].name + "': not finite");
    vertex[i] = l->vertex;
    measured.col(i) = landmarks[i].x;
  }
  // The model at the landmarks: neutral N (3n) and modes M (3n x K).
  const int modes = model.NumModes();
  Eigen::VectorXd base(3 * n);
  Eigen::MatrixXd m(3 * n, modes);
  for (int i = 0; i < n; ++i) {
    base.segment<3>(3 * i) = neutral.positions.row(vertex[i]).cast<double>().transpose();
    m.middleRows(3 * i, 3) = model.modes().middleRows(3 * vertex[i], 3).cast<double>();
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
  if (options.correct) {
    // d(p) = sum_j c_j |p - p_j| + B p + b, interpolating the landmark residuals (the 3D
    // biharmonic spline, smooth and with no radius to choose).
    Eigen::Matrix3Xd centres(3, n), residual(3, n);
    for (int i = 0; i < n; ++i) {
      centres.col(i) = out.positions.row(vertex[i]).cast<double>().transpose();
      residual.col(i) = measured.col(i) - centres.col(i);
    }
    const int size = n + 4;
    Eigen::MatrixXd system = Eigen::MatrixXd::Zero(size, size);
    for (int i = 0; i < n; ++i) {
      for (int j = 0; j < n; ++j) system(i, j) = (centres.col(i) - centres.col(j)).norm();
      system(i, n) = system(n, i) = 1.0;
      for (int k = 0; k < 3; ++k) system(i, n + 1 + k) = system(n + 1 + k, i) = centres(k, i);
    }
    Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(size, 3);
    rhs.topRows(n) = residual.transpose();
    const Eigen::MatrixXd coefficients = system.fullPivLu().solve(rhs);
    for (int v = 0; v < out.NumVertices(); ++v) {
      const Eigen::Vector3d p = out.positions.row(v).cast<double>().transpose();
      Eigen::Vector3d d = coefficients.row(n).transpose();
      for (int k = 0; k < 3; ++k) d += coefficients.row(n + 1 + k).transpose() * p(k);
      for (int j = 0; j < n; ++j)
        d += coefficients.row(j).transpose() * (p - centres.col(j)).norm();
      out.positions.row(v) = (p + d).cast<float>().transpose();
    }
  }
  if (neutral.meters_per_unit > 0) out.meters_per_unit = neutral.meters_per_unit / scale;
  if (summary != nullptr) {
    summary->rms_similarity = rms_similarity;
    summary->rms_model = rms_model;
    double sum = 0.0;
    for (int i = 0; i < n; ++i)
      sum +=
          (out.positions.row(vertex[i]).cast<double>().transpose() - measured.col(i)).squaredNorm();
    summary->rms_final = std::sqrt(sum / n);
    summary->scale = scale;
    summary->weights = w.cast<float>();
    summary->seconds =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  }
  return out;
}

}  // namespace facies
