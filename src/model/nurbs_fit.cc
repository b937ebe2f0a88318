#include "facies/model/nurbs_fit.h"

#include <Eigen/Dense>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "bspline_basis.h"
#include "facies/core/error.h"
#include "facies/model/surface_io.h"
#include "fit_terms.h"

namespace facies {
namespace {

std::vector<double> ClampedUniform(int count, int degree, double lo, double hi) {
  std::vector<double> knots;
  for (int i = 0; i <= degree; ++i) knots.push_back(lo);
  const int inner = count - degree - 1;
  for (int i = 1; i <= inner; ++i) knots.push_back(lo + (hi - lo) * i / (inner + 1));
  for (int i = 0; i <= degree; ++i) knots.push_back(hi);
  return knots;
}

}  // namespace

void NurbsFitOptions::Check() const {
  if (degree < 1 || degree > 5) throw Error("degree: expected 1..5");
  if (count_u <= degree || count_v <= degree || count_u > 64 || count_v > 64)
    throw Error("count: more than the degree and at most 64 control points each way");
  if (!(smoothness >= 0)) throw Error("smoothness: must not be negative");
}

std::string NurbsFitSummary::BriefReport() const {
  char text[160];
  std::snprintf(text, sizeof text,
                "fitted %d vertices: RMS distance %.4g, largest %.4g (mesh units)", vertices, rms,
                max);
  return text;
}

NurbsSurface FitNurbs(const Mesh& mesh, const std::string& part, const NurbsFitOptions& options,
                      NurbsFitSummary* summary) {
  options.Check();
  if (mesh.uv_layout() == UvLayout::kNone) throw Error("fitting a surface: the mesh has no UVs");
  const internal::UvSamples samples = internal::SamplesWithUvs(mesh, part);
  const std::vector<int32_t>& used = samples.vertices;
  const int m = options.count_u * options.count_v;
  if (static_cast<int>(used.size()) < m)
    throw Error("fitting a surface: " + std::to_string(used.size()) + " vertices for " +
                std::to_string(m) + " control points; use fewer control points");
  double u0 = 1e300, u1 = -1e300, v0 = 1e300, v1 = -1e300;
  for (const Vec2f& uv : samples.uvs) {
    u0 = std::min(u0, double(uv.x())), u1 = std::max(u1, double(uv.x()));
    v0 = std::min(v0, double(uv.y())), v1 = std::max(v1, double(uv.y()));
  }
  NurbsSurface s;
  s.degree_u = s.degree_v = options.degree;
  s.count_u = options.count_u;
  s.count_v = options.count_v;
  s.knots_u = ClampedUniform(s.count_u, s.degree_u, u0, u1);
  s.knots_v = ClampedUniform(s.count_v, s.degree_v, v0, v1);
  Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(m, m);
  Eigen::MatrixXd rhs = Eigen::MatrixXd::Zero(m, 3);
  for (size_t k = 0; k < used.size(); ++k) {
    const int32_t v = used[k];
    const Vec2f& uv = samples.uvs[k];
    // The (degree + 1)^2 control points whose basis functions are non-zero at the UV.
    const int su = internal::FindSpan(s.count_u, s.degree_u, uv.x(), s.knots_u);
    const int sv = internal::FindSpan(s.count_v, s.degree_v, uv.y(), s.knots_v);
    const auto bu = internal::BasisDerivatives(su, uv.x(), s.degree_u, 0, s.knots_u)[0];
    const auto bv = internal::BasisDerivatives(sv, uv.y(), s.degree_v, 0, s.knots_v)[0];
    std::vector<std::pair<int, double>> row;
    for (int i = 0; i <= s.degree_u; ++i) {
      for (int j = 0; j <= s.degree_v; ++j) {
        row.emplace_back((su - s.degree_u + i) * s.count_v + (sv - s.degree_v + j), bu[i] * bv[j]);
      }
    }
    const Eigen::Vector3d x = mesh.positions.row(v).cast<double>().transpose();
    for (const auto& [a, wa] : row) {
      rhs.row(a) += wa * x.transpose();
      for (const auto& [b, wb] : row) normal(a, b) += wa * wb;
    }
  }
  // Smoothness: the control net's second differences in u and in v, scaled by the data's
  // weight per control point so that the option means the same for any mesh size.
  const double lambda = options.smoothness * static_cast<double>(used.size()) / m;
  internal::AddSecondDifferences(s.count_u, s.count_v, lambda, &normal);
  normal += 1e-12 * normal.trace() / m *
            Eigen::MatrixXd::Identity(m, m);  // control points no vertex reaches
  const Eigen::MatrixXd p = normal.ldlt().solve(rhs);
  for (int k = 0; k < m; ++k) s.points.emplace_back(p(k, 0), p(k, 1), p(k, 2));
  if (summary != nullptr) {
    double sum = 0.0, worst = 0.0;
    for (size_t k = 0; k < used.size(); ++k) {
      const Vec2f& uv = samples.uvs[k];
      const double d =
          (s.Evaluate(uv.x(), uv.y()) - mesh.positions.row(used[k]).cast<double>().transpose())
              .norm();
      sum += d * d;
      worst = std::max(worst, d);
    }
    summary->vertices = static_cast<int>(used.size());
    summary->rms = std::sqrt(sum / used.size());
    summary->max = worst;
  }
  return s;
}

std::string NurbsToJson(const NurbsSurface& s, int segments_u, int segments_v) {
  nlohmann::ordered_json root = {{"facies_nurbs", kSurfaceVersion},
                                 {"degree", {s.degree_u, s.degree_v}},
                                 {"count", {s.count_u, s.count_v}},
                                 {"knots_u", s.knots_u},
                                 {"knots_v", s.knots_v}};
  nlohmann::ordered_json points = nlohmann::ordered_json::array();
  for (const Eigen::Vector3d& p : s.points) points.push_back({p.x(), p.y(), p.z()});
  root["points"] = points;
  if (!s.weights.empty()) root["weights"] = s.weights;
  root["tessellation"] = {segments_u, segments_v};
  return root.dump(1) + "\n";
}

}  // namespace facies
