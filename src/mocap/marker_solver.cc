#include "facies/mocap/marker_solver.h"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <functional>

#include "facies/core/check.h"
#include "facies/core/error.h"
#include "facies/rig/shape_metrics.h"

namespace facies {

void MarkerSolveOptions::Check() const {
  if (!(noise_mm > 0) || !std::isfinite(noise_mm)) throw Error("noise_mm: must be positive");
  if (!(noise_px > 0) || !std::isfinite(noise_px)) throw Error("noise_px: must be positive");
  if (!(smoothness >= 0) || !std::isfinite(smoothness))
    throw Error("smoothness: must not be negative");
  if (!(sparsity >= 0) || !std::isfinite(sparsity)) throw Error("sparsity: must not be negative");
  if (iterations < 1 || iterations > 100) throw Error("iterations: must be in 1..100");
}

namespace {

bool Matches(const std::string& name, const std::string& pattern) {
  if (!pattern.empty() && pattern.back() == '*')
    return name.compare(0, pattern.size() - 1, pattern, 0, pattern.size() - 1) == 0;
  return name == pattern;
}

// R <- exp(w) R: a small rotation applied on the left.
Eigen::Matrix3d Turned(const Eigen::Matrix3d& rotation, const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle == 0.0) return rotation;
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix() * rotation;
}

}  // namespace

// One frame's least-squares problem: the residuals of the points (already divided by their
// noise and weighted) for a pose of the points; `pose` says whether the head's pose is solved.
struct PointSolver::Problem {
  int residuals = 0;
  bool pose = false;
  // The residuals' units per mm of skin motion (1 / noise in 3D; pixels per mm / noise in
  // 2D), in which the priors weigh a parameter's face motion.
  double units_per_mm = 1.0;
  std::function<void(const Eigen::Matrix3Xd&, const RigidPose&, double*)> eval;
};

PointSolver::PointSolver(const Rig& rig, std::vector<SolvePoint> points,
                         const MarkerSolveOptions& options)
    : rig_(rig), restricted_(rig), points_(std::move(points)), options_(options) {
  options_.Check();
  std::vector<int32_t> vertices;
  for (size_t i = 0; i < points_.size(); ++i) {
    const SolvePoint& p = points_[i];
    if (p.vertices.empty() || p.vertices.size() != p.weights.size())
      throw Error("point " + std::to_string(i) + ": needs as many weights as vertices");
    for (int32_t v : p.vertices) {
      if (v < 0 || v >= rig.rest().NumVertices())
        throw Error("point " + std::to_string(i) + ": vertex " + std::to_string(v) +
                    " is not on the rig's head (" + std::to_string(rig.rest().NumVertices()) +
                    " vertices)");
      vertices.push_back(v);
    }
  }
  std::sort(vertices.begin(), vertices.end());
  vertices.erase(std::unique(vertices.begin(), vertices.end()), vertices.end());
  restricted_ = rig.Restrict(vertices);
  for (SolvePoint& p : points_) {
    for (int32_t& v : p.vertices)
      v = static_cast<int32_t>(std::lower_bound(vertices.begin(), vertices.end(), v) -
                               vertices.begin());
  }
  mm_per_unit_ = 1000.0 * rig.rest().MetersPerUnitOrCm();

  // The parameters the points see. The head's turn is the pose's business.
  const RigParams neutral = rig.Neutral();
  const Eigen::Matrix3Xd rest = Points(neutral);
  const std::vector<RigParam>& params = rig.params();
  for (size_t i = 0; i < params.size(); ++i) {
    if (params[i].name.rfind("head_", 0) == 0) continue;
    // Passive tissue follows the muscles that push it; it is not a control to solve.
    if (i < rig.spec().muscles.size() && !rig.spec().muscles[i].driven_by.empty()) continue;
    bool fixed = false;
    for (const std::string& pattern : options_.fixed)
      fixed = fixed || Matches(params[i].name, pattern);
    if (fixed) continue;
    double moved = 0.0;
    for (float end : {params[i].min, params[i].max}) {
      if (end == 0.0f) continue;
      RigParams probe = neutral;
      probe.values[i] = end;
      moved = std::max(moved, (Points(probe) - rest).colwise().norm().maxCoeff());
    }
    if (moved > 1e-4 * rig.face_scale()) solved_.push_back(static_cast<int>(i));
  }
  // Each solved parameter's reach over the face (RMS mm at the end of its range that moves
  // most): the priors weigh a parameter by the face motion it makes, so that one the points
  // barely see cannot move the unmeasured face freely to fit their noise.
  const ShapeArea area = FaceShapeArea(rig.rest());
  Positions rest_positions, posed;
  rig.DeformGeometry(neutral, &rest_positions);
  for (int i : solved_) {
    double reach = 0.0;
    for (float end : {params[i].min, params[i].max}) {
      if (end == 0.0f) continue;
      RigParams probe = neutral;
      probe.values[i] = end;
      rig.DeformGeometry(probe, &posed);
      double sum = 0.0;
      for (int v : area.vertices) sum += (posed.row(v) - rest_positions.row(v)).squaredNorm();
      reach = std::max(reach, std::sqrt(sum / std::max<size_t>(area.vertices.size(), 1)));
    }
    reach_mm_.push_back(std::max(reach * mm_per_unit_, 1e-3));
  }
}

Eigen::Matrix3Xd PointSolver::Points(const RigParams& params) {
  Eigen::Matrix3Xd out;
  PointsInto(params, &out);
  return out;
}

void PointSolver::PointsInto(const RigParams& params, Eigen::Matrix3Xd* out) {
  restricted_.DeformGeometry(params, &scratch_);
  out->resize(3, static_cast<Eigen::Index>(points_.size()));  // no allocation once sized
  for (size_t i = 0; i < points_.size(); ++i) {
    const SolvePoint& p = points_[i];
    Eigen::Vector3d x = p.offset.cast<double>();
    for (size_t k = 0; k < p.vertices.size(); ++k)
      x += p.weights[k] * scratch_.row(p.vertices[k]).cast<double>().transpose();
    out->col(i) = x;
  }
}

FrameFit PointSolver::Solve3d(const Eigen::Matrix3Xd& targets, const std::vector<double>& weights,
                              RigParams* params, RigidPose* pose,
                              const std::vector<Eigen::Vector3d>& rigid_model,
                              const std::vector<Eigen::Vector3d>& rigid_seen) {
  FACIES_CHECK(targets.cols() == NumPoints() && weights.size() == points_.size());
  FACIES_CHECK(rigid_model.size() == rigid_seen.size());
  std::vector<int> used;
  std::vector<double> scale;  // sqrt(weight) / noise, per used point
  for (int i = 0; i < NumPoints(); ++i) {
    if (weights[i] > 0 && targets.col(i).allFinite()) {
      used.push_back(i);
      scale.push_back(std::sqrt(weights[i]) * mm_per_unit_ / options_.noise_mm);
    }
  }
  std::vector<int> rigid;
  if (pose != nullptr) {
    for (size_t k = 0; k < rigid_seen.size(); ++k) {
      if (rigid_seen[k].allFinite()) rigid.push_back(static_cast<int>(k));
    }
  }
  const double rigid_scale = mm_per_unit_ / options_.noise_mm;
  RigidPose identity;
  const RigidPose& at = pose != nullptr ? *pose : identity;
  Problem problem;
  problem.units_per_mm = 1.0 / options_.noise_mm;
  problem.residuals = 3 * static_cast<int>(used.size() + rigid.size());
  problem.pose = pose != nullptr;
  problem.eval = [&](const Eigen::Matrix3Xd& points, const RigidPose& head, double* r) {
    for (size_t j = 0; j < used.size(); ++j) {
      const Eigen::Vector3d d = scale[j] * (head.Apply(points.col(used[j])) - targets.col(used[j]));
      r[3 * j] = d.x(), r[3 * j + 1] = d.y(), r[3 * j + 2] = d.z();
    }
    double* rr = r + 3 * used.size();
    for (size_t j = 0; j < rigid.size(); ++j) {
      const Eigen::Vector3d d =
          rigid_scale * (head.Apply(rigid_model[rigid[j]]) - rigid_seen[rigid[j]]);
      rr[3 * j] = d.x(), rr[3 * j + 1] = d.y(), rr[3 * j + 2] = d.z();
    }
  };
  FrameFit fit = Solve(problem, params, pose);
  // The report, in mm.
  const Eigen::Matrix3Xd points = Points(*params);
  double sum = 0.0;
  for (int i : used) {
    const double e = (at.Apply(points.col(i)) - targets.col(i)).norm() * mm_per_unit_;
    sum += e * e;
    if (e > fit.worst_residual) fit.worst_residual = e, fit.worst = i;
  }
  fit.used = static_cast<int>(used.size());
  fit.rms = used.empty() ? 0.0 : std::sqrt(sum / used.size());
  return fit;
}

FrameFit PointSolver::Solve2d(const Camera& camera, const Eigen::Matrix2Xd& pixels,
                              const std::vector<double>& weights, RigidPose* pose,
                              RigParams* params) {
  FACIES_CHECK(pixels.cols() == NumPoints() && weights.size() == points_.size());
  std::vector<int> used;
  std::vector<double> scale;
  for (int i = 0; i < NumPoints(); ++i) {
    if (weights[i] > 0 && pixels.col(i).allFinite()) {
      used.push_back(i);
      scale.push_back(std::sqrt(weights[i]) / options_.noise_px);
    }
  }
  const Intrinsics& in = camera.intrinsics;
  const double k[4] = {in.fx, in.fy, in.cx, in.cy};
  const double distortion[2] = {camera.distortion.k1, camera.distortion.k2};
  auto project = [&](const Eigen::Vector3d& p, const RigidPose& head) {
    Eigen::Vector3d c = head.Apply(p);
    c.z() = std::max(c.z(), 1e-6);  // a point behind the camera: far off, never a NaN
    Eigen::Vector2d pixel;
    internal::PixelOf(c.data(), k, in.skew, distortion, pixel.data());
    return pixel;
  };
  Problem problem;
  problem.residuals = 2 * static_cast<int>(used.size());
  problem.pose = true;
  // A millimetre of skin at the head's depth, in pixels.
  problem.units_per_mm =
      in.fx / std::max(1e-6, pose->translation.z() * mm_per_unit_) / options_.noise_px;
  problem.eval = [&](const Eigen::Matrix3Xd& points, const RigidPose& head, double* r) {
    for (size_t j = 0; j < used.size(); ++j) {
      const Eigen::Vector2d d =
          scale[j] * (project(points.col(used[j]), head) - pixels.col(used[j]));
      r[2 * j] = d.x(), r[2 * j + 1] = d.y();
    }
  };
  FrameFit fit = Solve(problem, params, pose);
  const Eigen::Matrix3Xd points = Points(*params);
  double sum = 0.0;
  for (int i : used) {
    const double e = (project(points.col(i), *pose) - pixels.col(i)).norm();
    sum += e * e;
    if (e > fit.worst_residual) fit.worst_residual = e, fit.worst = i;
  }
  fit.used = static_cast<int>(used.size());
  fit.rms = used.empty() ? 0.0 : std::sqrt(sum / used.size());
  return fit;
}

FrameFit PointSolver::Solve(Problem& problem, RigParams* params, RigidPose* pose) {
  FrameFit fit;
  const std::vector<RigParam>& table = rig_.params();
  const int p = static_cast<int>(solved_.size());
  const int n = p + (problem.pose ? 6 : 0);
  const int m = problem.residuals;
  if (m == 0 || n == 0) return fit;  // nothing measured: the previous frame stands
  // unit[i]: a parameter's value in noise units of the face motion it makes.
  std::vector<double> range(p), unit(p), lo(p), hi(p), previous(p);
  for (int i = 0; i < p; ++i) {
    const RigParam& param = table[solved_[i]];
    lo[i] = param.min, hi[i] = param.max;
    range[i] = std::max(1e-6, double(param.max - param.min));
    unit[i] = reach_mm_[i] * problem.units_per_mm / range[i];
    previous[i] = params->values[solved_[i]];
  }
  RigidPose no_pose;
  RigidPose& head = pose != nullptr ? *pose : no_pose;
  const double smooth = options_.smoothness, sparse = options_.sparsity;
  // F = |r|^2 / 2 + smooth/2 sum (unit (x - previous))^2 + sparse sum |unit x|, with
  // |u| = u for parameters that cannot go negative and u^2 / 2 for the others (a smooth
  // stand-in where the L1 kink would sit inside the bounds).
  auto prior = [&](const RigParams& at) {
    double f = 0.0;
    for (int i = 0; i < p; ++i) {
      const double x = at.values[solved_[i]] * unit[i], d = x - previous[i] * unit[i];
      f += 0.5 * smooth * d * d;
      f += lo[i] >= 0 ? sparse * x : 0.5 * sparse * x * x;
    }
    return f;
  };
  Eigen::VectorXd r(m), r_step(m);
  auto objective = [&](const RigParams& at, const RigidPose& at_pose, Eigen::VectorXd* out) {
    PointsInto(at, &points_scratch_);
    problem.eval(points_scratch_, at_pose, out->data());
    return 0.5 * out->squaredNorm() + prior(at);
  };
  double f = objective(*params, head, &r);
  Eigen::MatrixXd jacobian(m, n);
  RigParams probe = *params;
  for (int it = 0; it < options_.iterations; ++it) {
    fit.iterations = it + 1;
    Eigen::Matrix3Xd& base = base_scratch_;
    PointsInto(*params, &base);
    // The Jacobian by forward differences of the restricted rig, stepping into the range.
    probe.values = params->values;
    for (int i = 0; i < p; ++i) {
      const int q = solved_[i];
      const double x = params->values[q];
      const double h = (x + 0.01 * range[i] <= hi[i] ? 1.0 : -1.0) * 0.01 * range[i];
      probe.values[q] = static_cast<float>(x + h);
      const double actual = double(probe.values[q]) - x;
      PointsInto(probe, &points_scratch_);
      problem.eval(points_scratch_, head, r_step.data());
      jacobian.col(i) = (r_step - r) / actual;
      probe.values[q] = params->values[q];
    }
    if (problem.pose) {
      for (int k = 0; k < 6; ++k) {
        RigidPose moved = head;
        const double h = k < 3 ? 1e-5 : 1e-5 * rig_.face_scale();
        Eigen::Vector3d step = Eigen::Vector3d::Zero();
        step(k % 3) = h;
        // The head turns about the rig's origin (inside the head), not the camera's.
        if (k < 3) {
          moved.rotation = Turned(head.rotation, step);
        } else {
          moved.translation += step;
        }
        problem.eval(base, moved, r_step.data());
        jacobian.col(p + k) = (r_step - r) / h;
      }
    }
    Eigen::VectorXd gradient = jacobian.transpose() * r;
    Eigen::MatrixXd hessian = jacobian.transpose() * jacobian;
    for (int i = 0; i < p; ++i) {
      const double x = params->values[solved_[i]], u2 = unit[i] * unit[i];
      gradient(i) += smooth * (x - previous[i]) * u2;
      hessian(i, i) += smooth * u2;
      if (lo[i] >= 0) {
        gradient(i) += sparse * unit[i];
      } else {
        gradient(i) += sparse * x * u2;
        hessian(i, i) += sparse * u2;
      }
    }
    // Levenberg-Marquardt damping (1e-3 of each curvature, and a floor of 1e-6 of the
    // largest) keeps the steps of the pose and of directions the points barely see bounded.
    const double floor = 1e-6 * std::max(hessian.diagonal().maxCoeff(), 1e-12);
    hessian.diagonal() *= 1.0 + 1e-3;
    hessian.diagonal().array() += floor;
    // The active set: parameters on a bound that the gradient pushes outward stay there.
    std::vector<int> free;
    for (int i = 0; i < n; ++i) {
      if (i < p) {
        const double x = params->values[solved_[i]];
        if ((x <= lo[i] && gradient(i) > 0) || (x >= hi[i] && gradient(i) < 0)) continue;
      }
      free.push_back(i);
    }
    if (free.empty()) break;
    Eigen::MatrixXd reduced(free.size(), free.size());
    Eigen::VectorXd rhs(free.size());
    for (size_t a = 0; a < free.size(); ++a) {
      rhs(a) = -gradient(free[a]);
      for (size_t b = 0; b < free.size(); ++b) reduced(a, b) = hessian(free[a], free[b]);
    }
    const Eigen::VectorXd step_free = reduced.ldlt().solve(rhs);
    Eigen::VectorXd step = Eigen::VectorXd::Zero(n);
    for (size_t a = 0; a < free.size(); ++a) step(free[a]) = step_free(a);
    // A projected line search.
    bool accepted = false;
    for (double alpha = 1.0; alpha > 1e-3; alpha *= 0.5) {
      for (int i = 0; i < p; ++i) {
        const int q = solved_[i];
        probe.values[q] =
            static_cast<float>(std::clamp(params->values[q] + alpha * step(i), lo[i], hi[i]));
      }
      RigidPose moved = head;
      if (problem.pose) {
        moved.rotation = Turned(head.rotation, alpha * step.segment<3>(p));
        moved.translation = head.translation + alpha * step.segment<3>(p + 3);
      }
      const double f_step = objective(probe, moved, &r_step);
      if (f_step < f) {
        const double gain = f - f_step;
        params->values = probe.values;
        head = moved;
        f = f_step;
        r = r_step;
        accepted = true;
        if (gain < 1e-7 * (1.0 + f)) it = options_.iterations;  // converged
        break;
      }
    }
    if (!accepted) break;
  }
  return fit;
}

}  // namespace facies
