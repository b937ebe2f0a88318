#include "facies/model/hierarchical_surface.h"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <nlohmann/json.hpp>

#include "facies/core/error.h"
#include "fit_terms.h"

namespace facies {
namespace {

// The uniform cubic B-spline on [0, 4), zero elsewhere.
double UniformCubic(double t) {
  if (t <= 0.0 || t >= 4.0) return 0.0;
  if (t < 1.0) return t * t * t / 6.0;
  if (t < 2.0) return ((-3.0 * t + 12.0) * t - 12.0) * t / 6.0 + 4.0 / 6.0;
  if (t < 3.0) return ((3.0 * t - 24.0) * t + 60.0) * t / 6.0 - 44.0 / 6.0;
  const double s = 4.0 - t;
  return s * s * s / 6.0;
}

// The (up to 4) basis functions of an overlay direction that are non-zero at x: the first
// index and the values.
int Basis(double x, double lo, double hi, int count, double values[4]) {
  const double h = (hi - lo) / (count + 3);
  const double t = (x - lo) / h;
  const int last = std::min(static_cast<int>(std::floor(t)), count - 1);
  const int first = std::max(last - 3, 0);
  for (int k = 0; k < 4; ++k) values[k] = first + k <= last ? UniformCubic(t - (first + k)) : 0.0;
  return first;
}

std::vector<double> Breaks(double lo, double hi, int count) {
  std::vector<double> out;
  for (int i = 0; i <= count + 3; ++i) out.push_back(lo + (hi - lo) * i / (count + 3));
  return out;
}

}  // namespace

void SurfaceOverlay::Validate() const {
  if (!(u1 > u0) || !(v1 > v0)) throw Error("overlay: rect: expected u0 < u1 and v0 < v1");
  if (count_u < 1 || count_v < 1 || count_u > 256 || count_v > 256)
    throw Error("overlay: count: expected 1..256 each way");
  if (offsets.size() != static_cast<size_t>(count_u) * count_v)
    throw Error("overlay: offsets: expected " + std::to_string(count_u * count_v));
  for (const Eigen::Vector3d& d : offsets) {
    if (!d.allFinite()) throw Error("overlay: offsets: not finite");
  }
}

Eigen::Vector3d SurfaceOverlay::Evaluate(double u, double v) const {
  if (!(u > u0 && u < u1 && v > v0 && v < v1)) return Eigen::Vector3d::Zero();
  double bu[4], bv[4];
  const int iu = Basis(u, u0, u1, count_u, bu), iv = Basis(v, v0, v1, count_v, bv);
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (int a = 0; a < 4 && iu + a < count_u; ++a) {
    for (int b = 0; b < 4 && iv + b < count_v; ++b)
      sum += bu[a] * bv[b] * offsets[(iu + a) * count_v + iv + b];
  }
  return sum;
}

std::vector<double> SurfaceOverlay::BreaksU() const { return Breaks(u0, u1, count_u); }
std::vector<double> SurfaceOverlay::BreaksV() const { return Breaks(v0, v1, count_v); }

Eigen::Vector3d HierarchicalSurface::Evaluate(double u, double v) const {
  Eigen::Vector3d p = base.Evaluate(u, v);
  for (const SurfaceOverlay& overlay : overlays) p += overlay.Evaluate(u, v);
  return p;
}

ParametricSurface ParametricOf(const HierarchicalSurface& surface) {
  ParametricSurface p = ParametricOf(surface.base);
  p.point = [surface](double u, double v) { return surface.Evaluate(u, v); };
  auto merge = [](std::vector<double>* breaks, const std::vector<double>& more) {
    const double lo = breaks->front(), hi = breaks->back();
    for (double b : more) {
      if (b > lo && b < hi) breaks->push_back(b);
    }
    std::sort(breaks->begin(), breaks->end());
    breaks->erase(std::unique(breaks->begin(), breaks->end()), breaks->end());
  };
  for (const SurfaceOverlay& overlay : surface.overlays) {
    merge(&p.breaks_u, overlay.BreaksU());
    merge(&p.breaks_v, overlay.BreaksV());
  }
  return p;
}

Mesh Tessellate(const HierarchicalSurface& surface, int segments_u, int segments_v) {
  Mesh mesh = Tessellate(surface.base, segments_u, segments_v);
  if (surface.overlays.empty()) return mesh;
  // The same grid, offset: the welded vertices keep their UVs' parameters.
  const NurbsSurface& b = surface.base;
  std::vector<bool> done(mesh.NumVertices(), false);
  for (int c = 0; c < mesh.NumCorners(); ++c) {
    const int v = mesh.corner_vertices[c];
    if (done[v]) continue;
    done[v] = true;
    const Vec2f uv = mesh.CornerUv(c);
    const double u = b.MinU() + (b.MaxU() - b.MinU()) * uv.x();
    const double w = b.MinV() + (b.MaxV() - b.MinV()) * (1.0 - uv.y());
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    for (const SurfaceOverlay& overlay : surface.overlays) offset += overlay.Evaluate(u, w);
    mesh.positions.row(v) += offset.cast<float>().transpose();
  }
  return mesh;
}

std::string HierarchicalToJson(const HierarchicalSurface& surface, int segments_u, int segments_v) {
  nlohmann::ordered_json root =
      nlohmann::ordered_json::parse(NurbsToJson(surface.base, segments_u, segments_v));
  nlohmann::ordered_json overlays = nlohmann::ordered_json::array();
  for (const SurfaceOverlay& o : surface.overlays) {
    nlohmann::ordered_json offsets = nlohmann::ordered_json::array();
    for (const Eigen::Vector3d& d : o.offsets) offsets.push_back({d.x(), d.y(), d.z()});
    overlays.push_back({{"rect", {o.u0, o.u1, o.v0, o.v1}},
                        {"count", {o.count_u, o.count_v}},
                        {"offsets", offsets}});
  }
  root["overlays"] = overlays;
  return root.dump(1) + "\n";
}

void RefineOptions::Check() const {
  if (!(tolerance > 0)) throw Error("tolerance: must be positive");
  if (tiles < 1 || tiles > 64) throw Error("tiles: expected 1..64");
  if (levels < 1 || levels > 6) throw Error("levels: expected 1..6");
  if (count < 1 || count > 32) throw Error("count: expected 1..32");
  if (!(smoothness >= 0)) throw Error("smoothness: must not be negative");
}

HierarchicalSurface RefineFit(const NurbsSurface& base, const Mesh& mesh, const std::string& part,
                              const RefineOptions& options, RefineSummary* summary) {
  options.Check();
  base.Validate();
  if (mesh.uv_layout() == UvLayout::kNone) throw Error("refining a fit: the mesh has no UVs");
  // The samples: parameters (the UVs, as FitNurbs uses them) and what the surface misses.
  const internal::UvSamples samples = internal::SamplesWithUvs(mesh, part);
  std::vector<Eigen::Vector2d> uv;
  std::vector<Eigen::Vector3d> residual;
  for (size_t k = 0; k < samples.vertices.size(); ++k) {
    const Eigen::Vector2d p = samples.uvs[k].cast<double>();
    uv.push_back(p);
    residual.push_back(mesh.positions.row(samples.vertices[k]).cast<double>().transpose() -
                       base.Evaluate(p.x(), p.y()));
  }
  if (uv.empty()) throw Error("refining a fit: no vertex has a UV");
  auto report = [&](NurbsFitSummary* s) {
    double sum = 0.0, worst = 0.0;
    for (const Eigen::Vector3d& r : residual)
      sum += r.squaredNorm(), worst = std::max(worst, r.norm());
    s->vertices = static_cast<int>(uv.size());
    s->rms = std::sqrt(sum / uv.size());
    s->max = worst;
  };
  RefineSummary local;
  report(&local.before);
  HierarchicalSurface out{base, {}};
  const double U0 = base.MinU(), U1 = base.MaxU(), V0 = base.MinV(), V1 = base.MaxV();
  int tiles = options.tiles;
  const int n = options.count, m = n * n;
  for (int level = 0; level < options.levels; ++level, tiles *= 2) {
    const double tu = (U1 - U0) / tiles, tv = (V1 - V0) / tiles;
    std::vector<double> worst(static_cast<size_t>(tiles) * tiles, 0.0);
    for (size_t k = 0; k < uv.size(); ++k) {
      const int i = std::clamp(static_cast<int>((uv[k].x() - U0) / tu), 0, tiles - 1);
      const int j = std::clamp(static_cast<int>((uv[k].y() - V0) / tv), 0, tiles - 1);
      double& w = worst[static_cast<size_t>(i) * tiles + j];
      w = std::max(w, residual[k].norm());
    }
    for (int i = 0; i < tiles; ++i) {
      for (int j = 0; j < tiles; ++j) {
        if (worst[static_cast<size_t>(i) * tiles + j] <= options.tolerance) continue;
        SurfaceOverlay overlay;
        overlay.u0 = std::max(U0, U0 + (i - 0.5) * tu),
        overlay.u1 = std::min(U1, U0 + (i + 1.5) * tu);
        overlay.v0 = std::max(V0, V0 + (j - 0.5) * tv),
        overlay.v1 = std::min(V1, V0 + (j + 1.5) * tv);
        overlay.count_u = overlay.count_v = n;
        // Least squares on the samples inside, plus the offsets' second differences.
        Eigen::MatrixXd normal = Eigen::MatrixXd::Zero(m, m), rhs = Eigen::MatrixXd::Zero(m, 3);
        std::vector<size_t> inside;
        for (size_t k = 0; k < uv.size(); ++k) {
          const double u = uv[k].x(), v = uv[k].y();
          if (!(u > overlay.u0 && u < overlay.u1 && v > overlay.v0 && v < overlay.v1)) continue;
          inside.push_back(k);
          double bu[4], bv[4];
          const int iu = Basis(u, overlay.u0, overlay.u1, n, bu);
          const int iv = Basis(v, overlay.v0, overlay.v1, n, bv);
          std::vector<std::pair<int, double>> row;
          for (int a = 0; a < 4 && iu + a < n; ++a) {
            for (int b = 0; b < 4 && iv + b < n; ++b)
              row.emplace_back((iu + a) * n + iv + b, bu[a] * bv[b]);
          }
          for (const auto& [p, wp] : row) {
            rhs.row(p) += wp * residual[k].transpose();
            for (const auto& [q, wq] : row) normal(p, q) += wp * wq;
          }
        }
        if (inside.empty()) continue;
        const double lambda = options.smoothness * static_cast<double>(inside.size()) / m;
        internal::AddSecondDifferences(n, n, lambda, &normal);
        // Offsets no sample reaches stay at zero.
        normal += 1e-9 * (normal.trace() / m + 1e-300) * Eigen::MatrixXd::Identity(m, m);
        const Eigen::MatrixXd d = normal.ldlt().solve(rhs);
        for (int k = 0; k < m; ++k) overlay.offsets.emplace_back(d(k, 0), d(k, 1), d(k, 2));
        for (size_t k : inside) residual[k] -= overlay.Evaluate(uv[k].x(), uv[k].y());
        out.overlays.push_back(std::move(overlay));
      }
    }
  }
  local.overlays = static_cast<int>(out.overlays.size());
  local.offsets = local.overlays * m;
  report(&local.after);
  if (summary != nullptr) *summary = local;
  return out;
}

}  // namespace facies
